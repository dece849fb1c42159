"""Loads silosense's XDMF sidecars with ParaView's XDMF 3 reader (run with pvpython) and checks
what a user sees: per time step the grains, the wall meshes in place, the gate covers until the
gates open; for a surface file the height as a point array. Prints "paraview ok: ..." and exits
0, or lists the problems and exits 1. With --png, renders the last time step offscreen.

  pvpython check_paraview.py --run RUN.xmf --grains 500,480 --times 0,0.5 \
      --radius 0.15 --height 0.3 --floor 0 --gates centre@0 [--png out.png]
  pvpython check_paraview.py --surface SURF.xmf --times 0,0.5 --radius 0.15 --floor 0
"""
import argparse
import sys

from paraview import simple
from vtkmodules.vtkCommonDataModel import vtkCompositeDataSet
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as SDDP
from vtkmodules.vtkIOXdmf3 import vtkXdmf3Reader

problems = []


def check(ok, what):
    if not ok:
        problems.append(what)
    return ok


def blocks(data):
    """name -> dataset of every leaf of a multiblock, by the block names XDMF gives."""
    out = {}

    def walk(obj):
        if obj is None:
            return
        if obj.IsA("vtkMultiBlockDataSet"):
            for i in range(obj.GetNumberOfBlocks()):
                child = obj.GetBlock(i)
                meta = obj.GetMetaData(i) if obj.HasMetaData(i) else None
                name = meta.Get(vtkCompositeDataSet.NAME()) if meta else None
                if name and name.endswith("]") and "[" in name:
                    name = name[:name.rindex("[")]  # the reader numbers the grids: "wall[1]"
                if child is not None and not child.IsA("vtkMultiBlockDataSet"):
                    out[name] = child
                walk(child)

    walk(data)
    return out


def near(a, b, tol):
    return abs(a - b) <= tol


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--run")
    p.add_argument("--surface")
    p.add_argument("--grains", default="")
    p.add_argument("--times", required=True)
    p.add_argument("--radius", type=float, required=True)
    p.add_argument("--height", type=float, default=0.0)
    p.add_argument("--floor", type=float, default=0.0)
    p.add_argument("--gates", default="", help="NAME@OPEN_TIME,...")
    p.add_argument("--png")
    a = p.parse_args()
    path = a.run or a.surface
    times = [float(t) for t in a.times.split(",")]
    grains = [int(n) for n in a.grains.split(",")] if a.grains else []
    gates = [(g.split("@")[0], float(g.split("@")[1])) for g in a.gates.split(",") if g]

    # The checks read with the reader class itself (pvpython's Fetch merges the blocks).
    vreader = vtkXdmf3Reader()
    vreader.SetFileName(path)
    vreader.UpdateInformation()
    steps = list(vreader.GetOutputInformation(0).Get(SDDP.TIME_STEPS()) or [])
    check(len(steps) == len(times), f"{len(steps)} time steps, expected {len(times)}")
    for s, t in zip(steps, times):
        check(near(s, t, 1e-6 * max(1.0, abs(t))), f"time step {s}, expected {t}")
    R, H, z0 = a.radius, a.height, a.floor
    tol = 1e-6 * R
    for k, t in enumerate(times):
        vreader.UpdateTimeStep(t)
        b = blocks(vreader.GetOutputDataObject(0))
        at = f"t = {t:g}"
        if a.run:
            if not check("particles" in b, f"{at}: no particles block (blocks: {sorted(b)})"):
                continue
            if k < len(grains):
                n = b["particles"].GetNumberOfPoints()
                check(n == grains[k], f"{at}: {n} grains, expected {grains[k]}")
            for name in ("wall", "floor"):
                if not check(name in b, f"{at}: no {name} mesh (blocks: {sorted(b)})"):
                    continue
                m = b[name]
                check(m.GetNumberOfCells() > 0, f"{at}: {name} has no triangles")
                bx = m.GetBounds()
                check(near(bx[0], -R, tol) and near(bx[1], R, tol) and near(bx[2], -R, 0.01 * R)
                      and near(bx[3], R, 0.01 * R), f"{at}: {name} x/y bounds {bx[:4]}, radius {R}")
                ztop = z0 + H if name == "wall" else z0
                check(near(bx[4], z0, tol) and near(bx[5], ztop, tol),
                      f"{at}: {name} z bounds {bx[4:]}, expected [{z0}, {ztop}]")
            for name, opens in gates:
                key = "gate_" + name
                if not check(key in b, f"{at}: no block {key} (blocks: {sorted(b)})"):
                    continue
                cells = b[key].GetNumberOfCells()
                if t < opens:
                    check(cells > 0, f"{at}: gate {name} (opens at {opens:g} s) shown open")
                else:
                    check(cells == 0, f"{at}: gate {name} (open since {opens:g} s) still covered")
        else:
            if not check("surface" in b, f"{at}: no surface block (blocks: {sorted(b)})"):
                continue
            s = b["surface"]
            arr = s.GetPointData().GetArray("height_m")
            if not check(arr is not None, f"{at}: no point array height_m"):
                continue
            bx = s.GetBounds()
            check(bx[0] <= -R + 1e-9 and bx[1] >= R - 1e-9 and bx[2] <= -R + 1e-9
                  and bx[3] >= R - 1e-9, f"{at}: surface grid {bx[:4]} does not cover radius {R}")
            check(near(bx[4], z0, tol), f"{at}: surface grid at z = {bx[4]}, floor {z0}")
            lo, hi = arr.GetRange()
            check(hi > lo and lo >= 0.0, f"{at}: height_m range [{lo}, {hi}]")
            check("wall" in b and "floor" in b, f"{at}: walls missing (blocks: {sorted(b)})")

    if a.png:
        reader = simple.Xdmf3ReaderS(FileName=[path])
        t = times[-1]
        view = simple.CreateView("RenderView")
        view.ViewSize = [900, 700]
        view.ViewTime = t
        view.Background = [1, 1, 1]
        try:
            view.UseColorPaletteForBackground = 0
        except AttributeError:
            pass
        if a.run:
            glyph = simple.Glyph(Input=simple.ExtractBlock(Input=reader, Selectors=["/Root/particles"]),
                                 GlyphType="Sphere")
            glyph.ScaleArray = ["POINTS", "radius"]
            glyph.ScaleFactor = 2.0
            glyph.GlyphMode = "All Points"
            gd = simple.Show(glyph, view)
            simple.ColorBy(gd, ("POINTS", "velocity", "Magnitude"))
        else:
            surf = simple.ExtractBlock(Input=reader, Selectors=["/Root/surface"])
            thr = simple.Threshold(Input=surf, Scalars=["POINTS", "height_m"],
                                   LowerThreshold=-1e9, UpperThreshold=1e9)
            warp = simple.WarpByScalar(Input=thr, Scalars=["POINTS", "height_m"])
            warp.Normal = [0, 0, 1]
            sd = simple.Show(warp, view)
            simple.ColorBy(sd, ("POINTS", "height_m"))
        walls = simple.ExtractBlock(Input=reader, Selectors=["/Root/wall"])
        wd = simple.Show(walls, view)
        wd.Opacity = 0.25
        wd.DiffuseColor = [0.5, 0.5, 0.6]
        floor = simple.ExtractBlock(Input=reader,
                                    Selectors=["/Root/floor"] + ["/Root/gate_" + g for g, _ in gates])
        fd = simple.Show(floor, view)
        fd.DiffuseColor = [0.35, 0.35, 0.35]
        view.CameraPosition = [2.2 * R, -3.2 * R, z0 + 2.2 * max(H, R)]
        view.CameraFocalPoint = [0, 0, z0 + 0.3 * max(H, R)]
        view.CameraViewUp = [0, 0, 1]
        simple.Render(view)
        view.ResetCamera()
        simple.SaveScreenshot(a.png, view, ImageResolution=[900, 700])

    if problems:
        print("\n".join(problems))
        return 1
    print(f"paraview ok: {len(times)} time steps, {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
