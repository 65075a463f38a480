"""Open a millsense mill run in ParaView: the balls coloured by speed, the
drum (ring and back cover) coloured by the mean force on each triangle.

    pvpython scripts/paraview-mill.py RUN_DIR                      # writes RUN_DIR/vtk/mill.pvsm
    paraview --state=RUN_DIR/vtk/mill.pvsm                         # ... and opens it in ParaView
    pvpython scripts/paraview-mill.py RUN_DIR --screenshot mill.png [--time T] [--size 1200x1000]

Without a display (a server, CI) run pvpython under `xvfb-run -a`. The
state file holds the whole pipeline (readers of vtk/particles.pvd and
vtk/drum.pvd, the speed and face-force calculators, sphere glyphs, the
camera on the drum axis from the front cover, two colour bars), so the
animation controls of ParaView play the run's frames: 24 per revolution over
the analysis window's first revolution (docs/paraview.md).

Arrays used (docs/case-format.md, VTK files): point data `velocity` and
`radius` of the balls; cell data `force_time_avg` (N, the mean over the
interval since the previous frame) and `wall` of the drum, whose FieldData
`wall_names` says which id is the ring and which the covers.
"""
import argparse
import os
import sys

from paraview import simple as pv


def wall_ids(drum_reader):
    """Ids of the drum's walls by name, from the file's FieldData (wall_names)."""
    pv.UpdatePipeline(proxy=drum_reader)
    data = pv.servermanager.Fetch(drum_reader)
    block = data
    if block.IsA("vtkMultiBlockDataSet"):  # a .pvd reader may hand a composite
        block = data.GetBlock(0)
    names = block.GetFieldData().GetAbstractArray("wall_names")
    if names is None:
        raise SystemExit("vtk/drum.pvd has no wall_names: written by an older millsense")
    return {names.GetValue(i): i for i in range(names.GetNumberOfValues())}


def walls_between(source, name, lo, hi):
    """The cells of walls lo..hi (cell data `wall`)."""
    t = pv.Threshold(registrationName=name, Input=source, Scalars=["CELLS", "wall"])
    try:
        t.LowerThreshold, t.UpperThreshold = lo, hi
        t.ThresholdMethod = "Between"
    except AttributeError:  # ParaView < 5.10
        t.ThresholdRange = [lo, hi]
    return t


def build(run_dir, size):
    vtk_dir = os.path.join(run_dir, "vtk")
    paths = [os.path.join(vtk_dir, f) for f in ("particles.pvd", "drum.pvd")]
    for p in paths:
        if not os.path.isfile(p):
            raise SystemExit(f"{p}: not found (a mill run writes it; output.vtk_meshes and vtk_particles on)")
    balls = pv.PVDReader(registrationName="balls", FileName=paths[0])
    drum = pv.PVDReader(registrationName="drum", FileName=paths[1])
    ids = wall_ids(drum)
    for name in ("ring", "cover1"):
        if name not in ids:
            raise SystemExit(f"vtk/drum.pvd: no wall '{name}' in wall_names {sorted(ids)}")

    view = pv.GetActiveViewOrCreate("RenderView")
    view.ViewSize = list(size)
    view.Background = [1, 1, 1]
    view.OrientationAxesVisibility = 0
    try:  # ParaView >= 5.10 keeps the background in a palette unless told otherwise
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass

    # the balls: spheres of their own radius, coloured by speed
    speed = pv.Calculator(registrationName="speed", Input=balls, ResultArrayName="speed_m_s",
                          Function="mag(velocity)")
    spheres = pv.Glyph(registrationName="spheres", Input=speed, GlyphType="Sphere")
    spheres.ScaleArray = ["POINTS", "radius"]
    spheres.ScaleFactor = 2.0  # the sphere source has radius 0.5
    spheres.GlyphMode = "All Points"
    spheres.GlyphType.ThetaResolution = 16
    spheres.GlyphType.PhiResolution = 12
    ball_display = pv.Show(spheres, view)
    pv.ColorBy(ball_display, ("POINTS", "speed_m_s"))
    speed_lut = pv.GetColorTransferFunction("speed_m_s")
    speed_lut.ApplyPreset("Viridis (matplotlib)", True)
    ball_display.SetScalarBarVisibility(view, True)
    bar = pv.GetScalarBar(speed_lut, view)
    bar.Title, bar.ComponentTitle = "ball speed", "(m/s)"
    bar.TitleColor = bar.LabelColor = [0, 0, 0]
    bar.WindowLocation = "Any Location"
    bar.Position = [0.89, 0.55]

    # the drum: the ring and the back cover (cover1, z = 0; the front one, cover2, would hide the charge),
    # coloured by the mean force on each triangle since the previous frame
    force = pv.Calculator(registrationName="face force", Input=drum, AttributeType="Cell Data",
                          ResultArrayName="face_force_N", Function="mag(force_time_avg)")
    lo, hi = sorted((ids["ring"], ids["cover1"]))
    if hi - lo != 1:
        raise SystemExit(f"vtk/drum.pvd: expected the ring and cover1 to have adjacent ids, got {ids}")
    shown = walls_between(force, "ring and back cover", lo, hi)
    drum_display = pv.Show(shown, view)
    pv.ColorBy(drum_display, ("CELLS", "face_force_N"))
    force_lut = pv.GetColorTransferFunction("face_force_N")
    force_lut.ApplyPreset("Reds", True)
    force_lut.InvertTransferFunction()  # ParaView's "Reds" runs dark to light: an unloaded cover stays light
    # the lifters' outline: the ring's feature edges (front and back coincide in the front view)
    ring = walls_between(drum, "ring", ids["ring"], ids["ring"])
    outline = pv.FeatureEdges(registrationName="lifter outline", Input=pv.ExtractSurface(Input=ring))
    outline.BoundaryEdges, outline.FeatureEdges, outline.NonManifoldEdges = 1, 1, 0
    outline.FeatureAngle = 20.0
    outline_display = pv.Show(outline, view)
    outline_display.ColorArrayName = [None, ""]
    outline_display.AmbientColor = outline_display.DiffuseColor = [0.15, 0.15, 0.15]
    outline_display.LineWidth = 1.5
    drum_display.SetScalarBarVisibility(view, True)
    fbar = pv.GetScalarBar(force_lut, view)
    fbar.Title, fbar.ComponentTitle = "force per triangle", "(N)"
    fbar.TitleColor = fbar.LabelColor = [0, 0, 0]
    fbar.WindowLocation = "Any Location"
    fbar.Position = [0.89, 0.05]

    # the front view: along the axis from the front cover (z = L), y up, the drum turning counter-clockwise
    # as in the report's figures
    view.CameraFocalPoint = [0, 0, 0]
    view.CameraPosition = [0, 0, 10]
    view.CameraViewUp = [0, 1, 0]
    view.CameraParallelProjection = 1
    view.ResetCamera()
    view.CameraParallelScale *= 0.95
    scene = pv.GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    return view, scene, {"speed_m_s": (speed, speed_lut, "POINTS"), "face_force_N": (shown, force_lut, "CELLS")}


def percentile_range(proxy, array, association, t, q):
    """[0, the q-th percentile of |array| at time t]: a colour range that a few extreme values do not wash out."""
    import numpy as np
    from vtk.numpy_interface import dataset_adapter as dsa

    proxy.UpdatePipeline(t)
    data = dsa.WrapDataObject(pv.servermanager.Fetch(proxy))
    values = data.PointData[array] if association == "POINTS" else data.CellData[array]
    if isinstance(values, dsa.VTKCompositeDataArray):
        values = np.concatenate([np.asarray(a) for a in values.Arrays]) if values.Arrays else np.zeros(0)
    values = np.asarray(values)
    top = float(np.percentile(values, q)) if values.size else 0.0
    return 0.0, top if top > 0 else 1.0


def main():
    ap = argparse.ArgumentParser(prog="paraview-mill.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir", help="a mill run folder (millsense simulate --out)")
    ap.add_argument("--state", help="state file to write (default RUN_DIR/vtk/mill.pvsm)")
    ap.add_argument("--screenshot", help="PNG to write of one frame")
    ap.add_argument("--time", type=float, help="simulated time of that frame, s (default: the last frame)")
    ap.add_argument("--size", default="1200x1000", help="image size WIDTHxHEIGHT in pixels")
    a = ap.parse_args()
    try:
        size = tuple(int(x) for x in a.size.lower().split("x"))
        if len(size) != 2 or min(size) <= 0:
            raise ValueError
    except ValueError:
        raise SystemExit(f"--size {a.size}: give WIDTHxHEIGHT in pixels, for example 1200x1000")
    view, scene, colours = build(a.run_dir, size)
    times = list(scene.TimeKeeper.TimestepValues) if scene.TimeKeeper.TimestepValues else [0.0]
    t = times[-1] if a.time is None else min(times, key=lambda x: abs(x - a.time))
    scene.AnimationTime = t
    view.ViewTime = t
    # colour ranges from that frame: speeds up to their 99th percentile, triangle forces to their 95th
    # (a triangle under a lifter's toe carries far more than the rest); fixed for the whole animation
    for array, (proxy, lut, assoc) in colours.items():
        lut.RescaleTransferFunction(*percentile_range(proxy, array, assoc, t, 99 if assoc == "POINTS" else 95))
        lut.AutomaticRescaleRangeMode = "Never"
    state = a.state or os.path.join(a.run_dir, "vtk", "mill.pvsm")
    pv.SaveState(state)
    print(f"wrote {state} ({len(times)} frames; open it with: paraview --state={state})")
    if a.screenshot:
        pv.Render(view)
        pv.SaveScreenshot(a.screenshot, view, ImageResolution=list(size))
        print(f"wrote {a.screenshot} (t = {t:.3f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
