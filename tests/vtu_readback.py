#!/usr/bin/env python3
"""Reads mixsph's VTK XML frames with VTK's own readers and compares them with a reference.

    vtu_readback.py vtu FRAME.vtu REFERENCE.json
    vtu_readback.py pvd FRAMES.pvd REFERENCE.json

REFERENCE.json of a frame: {"points": n, "time": t, "coordinates": [x0, y0, z0, ...],
"arrays": {name: {"type": "Float32" | "UInt32", "components": c, "values": [...]}}}, the values
as the float32 (or uint32) the file should hold; every array of the file must be listed, and
equal exactly. REFERENCE.json of a collection: {"datasets": [{"timestep": t, "file": f,
"points": n}, ...]}, each file relative to the .pvd and read with the .vtu reader.
Exit status 0 when everything matches, 1 with the differences printed otherwise, 3 without VTK.
"""

import json
import os
import sys
import xml.etree.ElementTree as ET

try:
    from vtkmodules.vtkCommonCore import VTK_FLOAT, VTK_UNSIGNED_INT, vtkOutputWindow, vtkStringOutputWindow
    from vtkmodules.vtkCommonDataModel import VTK_VERTEX
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
except ImportError:
    print("vtu_readback.py: needs VTK's Python modules: apt-get install python3-vtk9 (scripts/setup.sh)")
    sys.exit(3)

VTK_TYPES = {"Float32": VTK_FLOAT, "UInt32": VTK_UNSIGNED_INT}


class Checker:
    def __init__(self):
        self.problems = []

    def expect(self, ok, message):
        if not ok:
            self.problems.append(message)
        return ok

    def values(self, name, array, components, expected):
        """Compares a vtkDataArray value by value; reports the first few differences."""
        if not self.expect(array.GetNumberOfComponents() == components,
                           f"{name}: {array.GetNumberOfComponents()} components, expected {components}"):
            return
        count = array.GetNumberOfTuples() * components
        if not self.expect(count == len(expected), f"{name}: {count} values, expected {len(expected)}"):
            return
        wrong = [j for j in range(count) if array.GetValue(j) != expected[j]]
        for j in wrong[:5]:
            self.problems.append(f"{name}[{j // components}][{j % components}] = {array.GetValue(j)!r}, "
                                 f"expected {expected[j]!r}")
        self.expect(len(wrong) <= 5, f"{name}: {len(wrong)} values differ in all")


def read_grid(path, checker):
    """Reads a .vtu; anything VTK complains about while reading counts as a problem."""
    log = vtkStringOutputWindow()
    vtkOutputWindow.SetInstance(log)
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    checker.expect(log.GetOutput() == "", f"{path}: VTK reported: {log.GetOutput().strip()}")
    return reader.GetOutput()


def check_frame(path, ref, checker):
    grid = read_grid(path, checker)
    n = ref["points"]
    if not checker.expect(grid.GetNumberOfPoints() == n, f"{grid.GetNumberOfPoints()} points, expected {n}"):
        return
    checker.expect(grid.GetPoints().GetDataType() == VTK_FLOAT, "points are not Float32")
    checker.values("points", grid.GetPoints().GetData(), 3, ref["coordinates"])

    checker.expect(grid.GetNumberOfCells() == n, f"{grid.GetNumberOfCells()} cells, expected {n}")
    bad = [i for i in range(grid.GetNumberOfCells())
           if grid.GetCellType(i) != VTK_VERTEX or grid.GetCell(i).GetPointIds().GetNumberOfIds() != 1
           or grid.GetCell(i).GetPointId(0) != i]
    checker.expect(not bad, f"cells {bad[:5]}... are not the vertex of their own point")

    time = grid.GetFieldData().GetArray("TimeValue")
    if checker.expect(time is not None, "no TimeValue field data"):
        checker.expect(time.GetValue(0) == ref["time"], f"TimeValue {time.GetValue(0)!r}, expected {ref['time']!r}")

    pd = grid.GetPointData()
    names = [pd.GetArrayName(a) for a in range(pd.GetNumberOfArrays())]
    checker.expect(sorted(names) == sorted(ref["arrays"]), f"point arrays {names}, expected {list(ref['arrays'])}")
    for name, spec in ref["arrays"].items():
        array = pd.GetArray(name)
        if not checker.expect(array is not None, f"no point array {name!r}"):
            continue
        checker.expect(array.GetDataType() == VTK_TYPES[spec["type"]],
                       f"{name}: type {array.GetDataTypeAsString()}, expected {spec['type']}")
        checker.values(name, array, spec["components"], spec["values"])


def check_collection(path, ref, checker):
    root = ET.parse(path).getroot()
    checker.expect(root.tag == "VTKFile" and root.get("type") == "Collection", "not a VTK Collection file")
    datasets = root.findall("./Collection/DataSet")
    found = [(float(d.get("timestep")), d.get("file")) for d in datasets]
    expected = [(d["timestep"], d["file"]) for d in ref["datasets"]]
    if not checker.expect(found == expected, f"datasets {found}, expected {expected}"):
        return
    for d in ref["datasets"]:
        grid = read_grid(os.path.join(os.path.dirname(path), d["file"]), checker)
        checker.expect(grid.GetNumberOfPoints() == d["points"],
                       f"{d['file']}: {grid.GetNumberOfPoints()} points, expected {d['points']}")


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("vtu", "pvd"):
        print(__doc__)
        return 2
    mode, path, reference = sys.argv[1:]
    with open(reference) as f:
        ref = json.load(f)
    checker = Checker()
    (check_frame if mode == "vtu" else check_collection)(path, ref, checker)
    for p in checker.problems:
        print(f"{path}: {p}")
    return 1 if checker.problems else 0


if __name__ == "__main__":
    sys.exit(main())
