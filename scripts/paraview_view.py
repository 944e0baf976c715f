"""Opens a mixsph run in ParaView and saves a picture or an animation of one phase's fraction.

Runs in ParaView's Python (pvpython or pvbatch; off-screen with xvfb-run on a machine without a
display). The run must have VTU frames (output.formats with "vtu", or mixsph run --format
ply,vtu): frames.pvd lists them with their times.

  pvpython scripts/paraview_view.py RUN [--phase NAME] [--time T | --frame N | --all]
                                        [--out FILE.png] [--size 1280x720] [--point-size PX]

--phase colours the particles by alpha_NAME (default: the first phase), from the colour of
the other phases (0) to the phase's own colour (1), both from the run's scene.json. --all saves
every frame as FILE_NNNNN.png (an animation, e.g. for ffmpeg). Without --time, --frame or --all:
the last frame. The camera looks at the whole domain from the front, slightly above, as
`mixsph render` does.
"""
import argparse
import json
import os
import sys

from paraview import simple as pv  # noqa: E402 (ParaView's Python only)


def parse_args(argv):
    p = argparse.ArgumentParser(prog="paraview_view.py", description=__doc__.split("\n\n")[0])
    p.add_argument("run", help="output folder of mixsph run (frames.pvd, scene.json)")
    p.add_argument("--phase", help="phase to colour by (default: the first)")
    which = p.add_mutually_exclusive_group()
    which.add_argument("--time", type=float, help="the frame at this simulated time (s)")
    which.add_argument("--frame", type=int, help="this frame (0 is the first)")
    which.add_argument("--all", action="store_true", help="every frame: OUT_NNNNN.png")
    p.add_argument("--out", help="PNG to write (default: RUN/paraview.png)")
    p.add_argument("--size", default="1280x720", help="WIDTHxHEIGHT in pixels")
    p.add_argument("--point-size", type=float, default=3.0, help="particle size in pixels")
    return p.parse_args(argv)


def fail(message):
    print(f"paraview_view.py: {message}", file=sys.stderr)
    sys.exit(2)


def main(argv):
    args = parse_args(argv)
    pvd = os.path.join(args.run, "frames.pvd")
    scene_file = os.path.join(args.run, "scene.json")
    if not os.path.isfile(scene_file):
        fail(f"{args.run}: no scene.json (not the folder of a mixsph run)")
    if not os.path.isfile(pvd):
        fail(f"{args.run}: no frames.pvd; the run wrote no VTU frames (run it with --format ply,vtu)")
    with open(scene_file) as f:
        scene = json.load(f)
    phases = scene["phases"]
    names = [ph["name"] for ph in phases]
    phase = args.phase or names[0]
    if phase not in names:
        fail(f"--phase {phase}: the run's phases are {', '.join(names)}")
    k = names.index(phase)
    own = phases[k].get("color", [0.85, 0.15, 0.12])
    others = [ph.get("color", [0.5, 0.5, 0.5]) for i, ph in enumerate(phases) if i != k]
    rest = [sum(c[d] for c in others) / len(others) for d in range(3)] if others else [1.0, 1.0, 1.0]
    try:
        width, height = (int(v) for v in args.size.lower().split("x"))
    except ValueError:
        fail(f"--size {args.size}: WIDTHxHEIGHT, e.g. 1280x720")

    reader = pv.PVDReader(FileName=pvd)
    times = list(reader.TimestepValues) if reader.TimestepValues else [0.0]
    if not isinstance(times, list):
        times = [times]
    array = f"alpha_{phase}"
    reader.UpdatePipeline(times[-1])
    if array not in reader.PointData.keys():
        fail(f"{pvd}: the frames have no point array {array}")

    view = pv.GetActiveViewOrCreate("RenderView")
    view.ViewSize = [width, height]
    view.Background = [0.93, 0.93, 0.91]
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.OrientationAxesVisibility = 0
    display = pv.Show(reader, view)
    display.SetRepresentationType("Points")
    display.PointSize = args.point_size
    display.RenderPointsAsSpheres = 1
    pv.ColorBy(display, ("POINTS", array))
    lut = pv.GetColorTransferFunction(array)
    lut.RGBPoints = [0.0, *rest, 1.0, *own]
    lut.ColorSpace = "RGB"  # a mixture shows the blend of the colours, as mixsph render draws it
    lut.RescaleTransferFunction(0.0, 1.0)
    lut.AutomaticRescaleRangeMode = "Never"
    display.SetScalarBarVisibility(view, True)
    bar = pv.GetScalarBar(lut, view)
    bar.Title = f"alpha {phase}"
    bar.ComponentTitle = ""

    # The whole domain from the front, slightly above (mixsph render's default camera).
    lo, hi = scene["domain"]["min"], scene["domain"]["max"]
    centre = [(lo[d] + hi[d]) / 2 for d in range(3)]
    extent = max(hi[d] - lo[d] for d in range(3))
    view.CameraFocalPoint = centre
    view.CameraPosition = [centre[0], centre[1] + 0.45 * extent, centre[2] + 2.2 * extent]
    view.CameraViewUp = [0, 1, 0]
    view.CameraViewAngle = 30

    out = args.out or os.path.join(args.run, "paraview.png")
    if args.all:
        stem, ext = os.path.splitext(out)
        for i, t in enumerate(times):
            view.ViewTime = t
            pv.SaveScreenshot(f"{stem}_{i:05d}{ext or '.png'}", view, ImageResolution=[width, height])
        print(f"paraview_view.py: {len(times)} frames of {array} to {stem}_NNNNN{ext or '.png'}")
        return
    if args.frame is not None:
        if not 0 <= args.frame < len(times):
            fail(f"--frame {args.frame}: the run has frames 0 to {len(times) - 1}")
        t = times[args.frame]
    elif args.time is not None:
        t = min(times, key=lambda v: abs(v - args.time))
    else:
        t = times[-1]
    view.ViewTime = t
    pv.SaveScreenshot(out, view, ImageResolution=[width, height])
    print(f"paraview_view.py: {array} at t = {t:g} s to {out}")


if __name__ == "__main__":
    main(sys.argv[1:])
