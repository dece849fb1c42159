#!/usr/bin/env python3
"""Loads a silosense report in headless Chromium and checks that it renders cleanly.

    browser_test.py DIR/index.html [--screenshot OUT.png] [--chromium PATH]

Fails (exit 1) on any console message or failed resource load, on an image the browser could
not decode (the page marks itself data-images="ok" once every figure has loaded), or when no
screenshot is written. Exits 77 (ctest's SKIP_RETURN_CODE, GTEST_SKIP in the C++ test) when
Chromium is not installed: `apt-get install chromium`.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

SKIP = 77


def find_chromium(explicit):
    for c in [explicit, os.environ.get("CHROMIUM"), "/usr/bin/chromium", shutil.which("chromium"),
              shutil.which("chromium-browser")]:
        if c and os.path.isfile(c) and os.access(c, os.X_OK):
            return c
    return None


def run_chromium(chromium, url, extra, profile):
    # Every flag that would reach the network or a user profile is off: the page must stand alone.
    cmd = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
           "--disable-background-networking", "--disable-component-update", "--disable-sync",
           "--disable-dev-shm-usage", "--hide-scrollbars", "--enable-logging=stderr", "--v=0",
           "--virtual-time-budget=15000", f"--user-data-dir={profile}"] + extra + [url]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=180)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("html")
    ap.add_argument("--screenshot", default=None)
    ap.add_argument("--chromium", default=None)
    ap.add_argument("--window-size", default="1200,3000")
    a = ap.parse_args()

    chromium = find_chromium(a.chromium)
    if not chromium:
        print("SKIP: chromium is not installed (Debian package chromium)")
        return SKIP
    html = os.path.abspath(a.html)
    if not os.path.isfile(html):
        print(f"FAIL: {html} does not exist")
        return 1
    url = "file://" + html
    shot = os.path.abspath(a.screenshot or os.path.join(os.path.dirname(html), "screenshot.png"))
    problems = []
    with tempfile.TemporaryDirectory() as profile:
        dom = run_chromium(chromium, url, ["--dump-dom"], profile)
    with tempfile.TemporaryDirectory() as profile:
        if os.path.exists(shot):
            os.remove(shot)
        pic = run_chromium(chromium, url, [f"--screenshot={shot}", f"--window-size={a.window_size}"], profile)

    for name, r in (("dump-dom", dom), ("screenshot", pic)):
        if r.returncode != 0:
            problems.append(f"chromium ({name}) exited {r.returncode}: {r.stderr[-2000:]}")
        for line in r.stderr.splitlines():
            if "CONSOLE" in line or "Uncaught" in line or "net::ERR" in line or "Failed to load" in line:
                problems.append(f"console ({name}): {line.strip()}")

    m = re.search(r'<html[^>]*data-images="([^"]*)"', dom.stdout)
    images = len(re.findall(r"<img\b", dom.stdout))
    if images == 0:
        problems.append("the page has no images")
    if not m:
        problems.append("the page did not finish loading (no data-images mark on <html>)")
    elif m.group(1) != "ok":
        problems.append(f"images failed to load: {m.group(1)}")
    for src in re.findall(r'<img[^>]*\ssrc="([^"]{0,40})', dom.stdout):
        if not src.startswith("data:image/"):
            problems.append(f"image not embedded: {src}")
    if not os.path.isfile(shot) or os.path.getsize(shot) == 0:
        problems.append(f"no screenshot written to {shot}")

    if problems:
        print("FAIL:\n  " + "\n  ".join(problems))
        return 1
    print(f"OK: {images} images loaded, no console messages; screenshot {shot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
