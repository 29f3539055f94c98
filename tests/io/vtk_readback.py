#!/usr/bin/env python3
"""Read the sample ParaView series of VtkWriter.SampleForReadback back with VTK's own XML reader.

Usage: vtk_readback.py DIR   (DIR holds sample2d.pvd, sample3d.pvd and their .vtu files)

Fails (exit 1) when VTK's Python module is missing: CI installs python3-vtk9, so a missing module is an
error of the test set-up, not a reason to skip.
"""
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

try:
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
except ImportError as e:  # pragma: no cover
    print(f"FAIL: VTK's Python module is not available ({e}); install python3-vtk9", file=sys.stderr)
    sys.exit(1)

VTK_VERTEX, VTK_LINE, VTK_TRIANGLE, VTK_QUAD = 1, 3, 5, 9
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what, file=sys.stderr)


def read(path):
    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(str(path))
    r.Update()
    check(r.GetErrorCode() == 0, f"{path.name}: reader error {r.GetErrorCode()}")
    g = r.GetOutput()
    check(g is not None, f"{path.name}: no output")
    return g


class Values(list):
    """An array's values: numbers (one component) or tuples; .shape as (tuples, components)."""

    shape = (0, 0)


def array(data, name):
    a = data.GetArray(name)
    check(a is not None, f"array {name} missing")
    if a is None:
        return Values()
    n, c = a.GetNumberOfTuples(), a.GetNumberOfComponents()
    v = Values(a.GetComponent(k, 0) if c == 1 else list(a.GetTuple(k)) for k in range(n))
    v.shape = (n, c)
    return v


def cell_types(g):
    return [g.GetCellType(c) for c in range(g.GetNumberOfCells())]


def collection(pvd):
    """[(time, part, file)] of a .pvd, the files resolved beside it."""
    root = ET.parse(pvd).getroot()
    check(root.get("type") == "Collection", f"{pvd.name}: not a Collection")
    return [(float(d.get("timestep")), int(d.get("part")), pvd.parent / d.get("file")) for d in root.iter("DataSet")]


def main(directory):
    d = Path(directory)

    # ---- 2D: two frames ------------------------------------------------------------------------------
    sets = collection(d / "sample2d.pvd")
    check(len(sets) == 6, f"sample2d.pvd lists {len(sets)} datasets, expected 6")
    times = sorted({t for t, _, _ in sets})
    check(len(times) == 2 and times[0] == 0.0 and times[1] > 0.0, f"sample2d.pvd times {times}")
    for _, _, f in sets:
        check(f.exists(), f"{f.name} listed in the .pvd does not exist")
    frame0 = {part: f for t, part, f in sets if t == 0.0}

    p = read(frame0[0])
    check(p.GetNumberOfPoints() == 5 and p.GetNumberOfCells() == 5, "2D particles: 5 points, 5 cells")
    check(set(cell_types(p)) == {VTK_VERTEX}, "2D particles are vertices")
    pd = p.GetPointData()
    radius = array(pd, "radius")
    check(abs(radius[0] - 0.01) < 1e-15 and abs(radius[4] - 0.007) < 1e-15, f"radius {radius}")
    check(abs(p.GetPoint(3)[0] - 0.061) < 1e-12 and p.GetPoint(3)[2] == 0.0, f"point 3 {p.GetPoint(3)}")
    vel = array(pd, "velocity")
    check(vel.shape == (5, 3) and vel[3] == [1.0, 2.0, 0.0], f"velocity {vel}")
    disp = array(pd, "displacement")
    check(abs(disp[3][0] - 0.001) < 1e-12 and disp[0] == [0, 0, 0], f"displacement {disp}")
    spin = array(pd, "angular_velocity")
    check(spin[3] == [0.0, 0.0, 5.0], f"angular_velocity {spin}")
    check(array(pd, "intact_bonds") == [1, 1, 1, 1, 0], "intact_bonds")
    check(array(pd, "fragment") == [0, 0, 1, 1, 2], "fragment ids")
    check(pd.GetArray("fragment").GetDataTypeAsString() == "int", "fragment is Int32")

    b = read(frame0[1])
    check(b.GetNumberOfPoints() == 5 and b.GetNumberOfCells() == 3, "2D bonds: 5 points, 3 cells")
    check(set(cell_types(b)) == {VTK_LINE}, "bonds are lines")
    cd = b.GetCellData()
    intact = array(cd, "intact")
    check(intact == [1, 0, 1], f"intact flags {intact}")
    check(sum(intact) == 2, "two intact bonds")
    check(cd.GetArray("intact").GetDataTypeAsString() == "unsigned char", "intact is UInt8")
    check(array(cd, "normal_force")[0] == 123.0, "normal_force of bond 0-1")
    check(abs(array(cd, "force_magnitude")[0] - 5.0) < 1e-12, "force_magnitude of bond 0-1")
    ids = b.GetCell(1).GetPointIds()
    check((ids.GetId(0), ids.GetId(1)) == (1, 2), "the broken bond joins 1 and 2")

    w = read(frame0[2])
    check(w.GetNumberOfCells() == 5 and w.GetNumberOfPoints() == 10, "2D walls: 5 lines over 10 points")
    check(array(w.GetCellData(), "wall") == [0, 1, 1, 1, 1], "wall indices")

    frame1 = {part: f for t, part, f in sets if t > 0.0}
    p1 = read(frame1[0])
    check(p1.GetNumberOfPoints() == 5, "2D frame 1: 5 particles")
    tv = p1.GetFieldData().GetArray("TimeValue")
    check(tv is not None and abs(tv.GetValue(0) - times[1]) <= 1e-11 * times[1], "TimeValue of frame 1 = its .pvd time")
    check(read(frame1[1]).GetNumberOfCells() == 3, "2D frame 1: 3 bonds")

    # ---- 3D ------------------------------------------------------------------------------------------
    sets = collection(d / "sample3d.pvd")
    check(len(sets) == 3, "sample3d.pvd lists 3 datasets")
    f3 = {part: f for _, part, f in sets}
    p = read(f3[0])
    check(p.GetNumberOfPoints() == 3, "3D particles: 3 points")
    check(array(p.GetPointData(), "fragment") == [0, 0, 1], "3D fragment ids")
    b = read(f3[1])
    check(array(b.GetCellData(), "intact") == [1, 0], "3D intact flags")
    w = read(f3[2])
    check(cell_types(w) == [VTK_QUAD, VTK_TRIANGLE, VTK_TRIANGLE, VTK_LINE], f"3D wall cells {cell_types(w)}")
    check(array(w.GetCellData(), "wall") == [0, 1, 1, 2], "3D wall indices")
    # The floor's patch lies in its plane z = -0.05 and covers the particles.
    zs = {round(w.GetPoint(k)[2], 12) for k in range(4)}
    check(zs == {-0.05}, f"plane patch z {zs}")
    xs = [w.GetPoint(k)[0] for k in range(4)]
    check(min(xs) < -0.01 and max(xs) > 0.05, f"plane patch x {xs}")

    if failures:
        print(f"{len(failures)} check(s) failed", file=sys.stderr)
        return 1
    print("vtk_readback: all checks passed")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
