#!/usr/bin/python3
"""Runs a small scenario with output.vtk_interval and reads the ParaView
files back with VTK (Debian's python3-vtk9): the .pvd's times, each .vtu's
point count, ids, radii and time, the last .vtu against particles_final.csv,
and the bodies' .vtp at the plate's prescribed position.

usage: test_vtk_output.py DEMIX_BINARY SCENARIO WORK_DIR
"""
import csv
import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import vtk
from vtk.util.numpy_support import vtk_to_numpy


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def read(path):
    reader = vtk.vtkXMLUnstructuredGridReader() if path.endswith(".vtu") else vtk.vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    if reader.GetErrorCode() != 0:
        fail(f"VTK could not read {path}")
    return reader.GetOutput()


def particles_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return sorted(rows, key=lambda r: int(r["id"]))


def main():
    demix, scenario, work = sys.argv[1:4]
    out = os.path.join(work, "vtk_run")
    subprocess.run([demix, "run", scenario, "--out", out, "--overwrite", "--quiet"], check=True)

    # The collection: one time per moment, 0 to 0.02 s every 0.005 s.
    pvd = ET.parse(os.path.join(out, "paraview.pvd")).getroot()
    if pvd.get("type") != "Collection":
        fail("paraview.pvd is not a VTK collection")
    sets = pvd.find("Collection").findall("DataSet")
    parts = {}
    for ds in sets:
        parts.setdefault(ds.get("part"), []).append((float(ds.get("timestep")), ds.get("file")))
    expected_times = [0.005 * k for k in range(5)]
    for part in ("0", "1"):
        times = [t for t, _ in parts.get(part, [])]
        if len(times) != len(expected_times) or any(abs(a - b) > 1e-12 for a, b in zip(times, expected_times)):
            fail(f"part {part}: times {times}, expected {expected_times}")

    initial = particles_csv(os.path.join(out, "particles_initial.csv"))
    final = particles_csv(os.path.join(out, "particles_final.csv"))
    radii = [float(r["radius"]) for r in initial]
    for t, name in parts["0"]:
        grid = read(os.path.join(out, name))
        n = grid.GetNumberOfPoints()
        if n != 30 or grid.GetNumberOfCells() != 30:
            fail(f"{name}: {n} points, {grid.GetNumberOfCells()} cells, expected 30")
        pd = grid.GetPointData()
        r = vtk_to_numpy(pd.GetArray("radius"))
        ids = vtk_to_numpy(pd.GetArray("id"))
        if list(ids) != [int(row["id"]) for row in initial]:
            fail(f"{name}: ids {list(ids)}")
        if max(abs(a - b) for a, b in zip(r, radii)) > 0.0:
            fail(f"{name}: radii differ from particles_initial.csv")
        for arr in ("velocity", "angular_velocity", "force"):
            a = pd.GetArray(arr)
            if a is None or a.GetNumberOfComponents() != 3 or a.GetNumberOfTuples() != 30:
                fail(f"{name}: array {arr} missing or malformed")
        tv = grid.GetFieldData().GetArray("TimeValue")
        if tv is None or abs(tv.GetValue(0) - t) > 1e-12:
            fail(f"{name}: TimeValue {tv.GetValue(0) if tv else None}, expected {t}")

    # The last moment is the final state, bit for bit.
    last = read(os.path.join(out, parts["0"][-1][1]))
    pts = vtk_to_numpy(last.GetPoints().GetData())
    vel = vtk_to_numpy(last.GetPointData().GetArray("velocity"))
    for k, row in enumerate(final):
        for c, key in enumerate("xyz"):
            if pts[k][c] != float(row[key]) or vel[k][c] != float(row["v" + key]):
                fail(f"last .vtu differs from particles_final.csv at id {row['id']}")

    # The plate: one quad, moved +x by speed * t (1 m/s) with the body's velocity.
    for t, name in parts["1"]:
        poly = read(os.path.join(out, name))
        if poly.GetNumberOfPolys() != 1 or poly.GetNumberOfPoints() != 4:
            fail(f"{name}: {poly.GetNumberOfPolys()} polygons, {poly.GetNumberOfPoints()} points")
        p = vtk_to_numpy(poly.GetPoints().GetData())
        xmin = min(p[:, 0])
        if abs(xmin - 1.0 * t) > 1e-9 or abs(max(p[:, 0]) - xmin - 0.05) > 1e-12:
            fail(f"{name}: plate at x = {xmin}, expected {t}")
        v = vtk_to_numpy(poly.GetCellData().GetArray("velocity"))
        if t > 0 and abs(v[0][0] - 1.0) > 1e-12:
            fail(f"{name}: plate velocity {v[0]}")
    print(f"ok: {len(parts['0'])} moments, 30 particles each, bodies at their positions")


if __name__ == "__main__":
    main()
