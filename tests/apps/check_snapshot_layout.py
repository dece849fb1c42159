"""Checks a snapshot file written by 'silosense import' the way an outside reader sees it.

Layout (docs/formats.md), values against this script's own reading of the dumps, the XDMF
sidecar and the JSON of 'silosense inspect --json'. Exits 1 with the failed checks listed.
Run with Debian's /usr/bin/python3 (python3-h5py, python3-numpy).
"""
import argparse
import gzip
import json
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
    return ok


def read_dump(path):
    """Frames of a LAMMPS text dump as {timestep: {column: float array}}."""
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt") as f:
        lines = f.read().splitlines()
    frames, i = {}, 0
    while i < len(lines):
        item = lines[i].strip()
        if item == "ITEM: TIMESTEP":
            step = int(lines[i + 1])
            i += 2
        elif item == "ITEM: NUMBER OF ATOMS":
            n = int(lines[i + 1])
            i += 2
        elif item.startswith("ITEM: BOX BOUNDS"):
            i += 4
        elif item.startswith("ITEM: ATOMS"):
            cols = item.split()[2:]
            rows = np.array([[float(v) for v in l.split()] for l in lines[i + 1:i + 1 + n]])
            # The first column of a name wins, as in silosense ("type type" in LIGGGHTS).
            frames[step] = {c: rows[:, cols.index(c)] for c in set(cols)}
            i += 1 + n
        else:
            i += 1
    return frames


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--h5", required=True)
    ap.add_argument("--json", required=True)
    ap.add_argument("--shift", required=True)
    ap.add_argument("--timestep-s", type=float, required=True)
    ap.add_argument("dumps", nargs="+")
    a = ap.parse_args()
    shift = np.array([float(v) for v in a.shift.split(",")])
    dump = {}
    for p in a.dumps:
        dump.update(read_dump(p))
    steps = sorted(dump)

    f = h5py.File(a.h5, "r")
    # Strings are fixed-length (version 2): h5py returns them as bytes.
    text = {k: f.attrs.get(k) for k in ("format", "scenario", "scenario_name", "tool_version")}
    for key, value in text.items():
        check(isinstance(value, bytes), f"root attr {key} is a fixed-length string")
    text = {k: v.decode() if isinstance(v, bytes) else "" for k, v in text.items()}
    check(text["format"] == "silosense-snapshots", "root attr format")
    check(int(f.attrs.get("version", -1)) == 3, "root attr version == 3")
    check(text["tool_version"].startswith("silosense "), "tool_version")
    silo = f.get("silo")
    if check(silo is not None, "/silo exists"):
        check(np.isclose(silo.attrs["radius_m"], 0.5), "/silo radius_m")
        check(np.isclose(silo.attrs["height_m"], 1.5), "/silo height_m")
        check(silo.attrs["floor_z_m"] == 0.0, "/silo floor_z_m")
        check("gates" in silo, "/silo/gates")
    check("material" in f, "/material exists")
    hist = f.get("history")
    if check(hist is not None, "/history exists"):
        for name in ("time_s", "step", "mass_inside_kg", "particles_inside", "kinetic_energy_j",
                     "mechanical_ratio"):
            if check(name in hist, f"/history/{name}"):
                check(hist[name].shape == (len(steps),), f"/history/{name} has one per frame")
        if "particles_inside" in hist:
            check(list(hist["particles_inside"][:]) == [len(dump[s]["id"]) for s in steps],
                  "/history/particles_inside")

    frames = f["frames"]
    check(sorted(frames.keys()) == [f"{k:06d}" for k in range(len(steps))], "frame names")
    for k, step in enumerate(steps):
        name = f"{k:06d}"
        g = frames[name]
        d = dump[step]
        n = len(d["id"])
        check(g.attrs["step"] == step, f"{name} step")
        check(np.isclose(g.attrs["time_s"], step * a.timestep_s, rtol=1e-12), f"{name} time_s")
        check("discharged_mass_kg" in g.attrs, f"{name} discharged_mass_kg")
        shapes = {"id": (n,), "position": (n, 3), "radius": (n,), "velocity": (n, 3),
                  "angular_velocity": (n, 3)}
        for ds, shape in shapes.items():
            if check(ds in g, f"{name}/{ds} exists"):
                check(g[ds].shape == shape, f"{name}/{ds} shape {g[ds].shape} != {shape}")
        check(g["id"].dtype == np.int64 and g["position"].dtype == np.float64, f"{name} dtypes")
        pos = np.stack([d["x"], d["y"], d["z"]], axis=1) + shift
        check(np.array_equal(g["id"][:], d["id"].astype(np.int64)), f"{name} ids")
        check(np.allclose(g["position"][:], pos, rtol=0, atol=1e-12), f"{name} positions")
        check(np.array_equal(g["radius"][:], d["radius"]), f"{name} radii")
        check(np.array_equal(g["velocity"][:], np.stack([d["vx"], d["vy"], d["vz"]], axis=1)),
              f"{name} velocities")
        check(np.array_equal(g["angular_velocity"][:],
                             np.stack([d["omegax"], d["omegay"], d["omegaz"]], axis=1)),
              f"{name} angular velocities")
    # The mass of the grains gone since the peak (17 of 40 remain in the last frame).
    last = frames[f"{len(steps) - 1:06d}"]
    lost = dump[steps[0]]["mass"].sum() - dump[steps[-1]]["mass"].sum()
    check(np.isclose(last.attrs["discharged_mass_kg"], lost, rtol=1e-9), "discharged mass")

    # XDMF sidecar: well-formed, a temporal collection, every DataItem an existing dataset.
    xmf = os.path.splitext(a.h5)[0] + ".xmf"
    root = ET.parse(xmf).getroot()
    check(root.tag == "Xdmf" and root.get("Version") == "3.0", "Xdmf root, version 3.0")
    coll = root.find("Domain/Grid")
    check(coll is not None and coll.get("CollectionType") == "Temporal", "temporal collection")
    grids = coll.findall("Grid") if coll is not None else []
    check(len(grids) == len(steps), f"{len(grids)} XDMF grids for {len(steps)} frames")
    for k, grid in enumerate(grids):
        check(grid.get("CollectionType") == "Spatial", f"XDMF grid {k}: a spatial collection")
        check(np.isclose(float(grid.find("Time").get("Value")), steps[k] * a.timestep_s,
                         rtol=1e-8), f"XDMF time of grid {k}")
        particles = grid.find("Grid[@Name='particles']")
        if not check(particles is not None, f"XDMF grid {k}: a particles grid"):
            continue
        n = int(particles.find("Topology").get("NumberOfElements"))
        check(n == len(dump[steps[k]]["id"]), f"XDMF grid {k} element count")
        items = particles.findall(".//DataItem")
        check(len(items) == 5, f"XDMF grid {k}: 5 DataItems")
        for item in items:
            file_name, _, path = item.text.strip().partition(":")
            target = os.path.join(os.path.dirname(xmf), file_name)
            if not check(os.path.exists(target), f"XDMF references missing file {file_name}"):
                continue
            if not check(path in f, f"XDMF references missing dataset {path}"):
                continue
            dims = tuple(int(v) for v in item.get("Dimensions").split())
            check(dims == f[path].shape, f"XDMF dims {dims} of {path} != {f[path].shape}")
            check(item.get("Format") == "HDF", f"XDMF format of {path}")
        walls = [g for g in grid.findall("Grid") if g.get("Name") != "particles"]
        names = [g.get("Name") for g in walls]
        check(names[:2] == ["wall", "floor"] and all(x.startswith("gate_") for x in names[2:]),
              f"XDMF grid {k}: the wall meshes {names}")
        for wall in walls:
            for item in wall.iter("DataItem"):
                rows = [ln for ln in (item.text or "").split("\n") if ln.strip()]
                check(item.get("Format") == "XML" and
                      len(rows) == int(item.get("Dimensions").split()[0]),
                      f"XDMF {wall.get('Name')}: inline rows match Dimensions")

    # inspect --json: one valid object with the same numbers.
    with open(a.json) as js:
        info = json.load(js)
    check(info["format"] == "silosense-snapshots" and info["version"] == 3, "json format")
    check(info["frame_count"] == len(steps) and len(info["frames"]) == len(steps), "json count")
    check(info["history_length"] == len(steps), "json history_length")
    check(info["silo"]["radius_m"] == 0.5, "json silo radius")
    for k, fr in enumerate(info["frames"]):
        g = frames[fr["name"]]
        check(fr["particle_count"] == g["id"].shape[0], f"json frame {k} particle_count")
        check(fr["step"] == steps[k], f"json frame {k} step")
        check(fr["time_s"] == float(g.attrs["time_s"]), f"json frame {k} time_s")
        p, r = g["position"][:], g["radius"][:][:, None]
        check(np.allclose(fr["bounding_box_m"]["min"], (p - r).min(axis=0), rtol=0, atol=1e-15)
              and np.allclose(fr["bounding_box_m"]["max"], (p + r).max(axis=0), rtol=0,
                              atol=1e-15), f"json frame {k} bounding box")

    if failures:
        print("layout check failed:\n  " + "\n  ".join(failures))
        return 1
    print(f"layout ok: {len(steps)} frames, {sum(len(dump[s]['id']) for s in steps)} particles")
    return 0


if __name__ == "__main__":
    sys.exit(main())
