"""Checks, in ParaView's Python, the pictures scripts/paraview_view.py saved of a run.

  pvpython tests/viewers/paraview_check.py RUN PNG WIDTH HEIGHT FRAMES_STEM FRAME_WIDTH FRAME_HEIGHT

PNG: one picture of WIDTH x HEIGHT with the particles in it (a share of its pixels not of the
background's colour); FRAMES_STEM_NNNNN.png: one picture per frame of RUN/frames.pvd, each of
FRAME_WIDTH x FRAME_HEIGHT.
"""
import glob
import os
import sys
import xml.etree.ElementTree as ET

from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.util.numpy_support import vtk_to_numpy

run, png, stem = sys.argv[1], sys.argv[2], sys.argv[5]
width, height, frame_width, frame_height = (int(v) for v in sys.argv[3:5] + sys.argv[6:8])


def pixels(path):
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    w, h, _ = image.GetDimensions()
    return w, h, vtk_to_numpy(image.GetPointData().GetScalars())[:, :3].astype(int)


w, h, rgb = pixels(png)
assert (w, h) == (width, height), (w, h)
background = (rgb == rgb[0]).all(axis=1)  # the corner's colour
drawn = (~background).sum()
assert drawn > 0.01 * w * h, f"only {drawn} pixels differ from the background"
frames = sum(1 for _ in ET.parse(os.path.join(run, "frames.pvd")).getroot().iter("DataSet"))
saved = sorted(glob.glob(stem + "_*.png"))
assert len(saved) == frames > 1, (len(saved), frames)
for path in saved:
    assert pixels(path)[:2] == (frame_width, frame_height), path
print(f"paraview_check.py: {w}x{h}, {drawn} pixels of particles; {len(saved)} frame pictures")
