"""Reads a molsph run's ParaView output back through VTK's own readers (Debian's python3-vtk9)
and checks it against the run's final.csv and summary.json. Run with /usr/bin/python3:

    check_vtk.py RUN_DIR EXPECTED_OUTPUTS

Checks: the .pvd collection lists EXPECTED_OUTPUTS files with increasing times; each .vtp parses
without a VTK error, has one vertex per point, fluid + boundary points in the right numbers,
kind 0 for the fluid and 1 for the boundary, finite arrays, and its TimeValue matches the .pvd;
the last file's fluid positions, velocities (three components in 3-D, z = 0 in 2-D), densities
and pressures equal final.csv (written
with 17 significant digits, so exactly equal doubles), boundary velocity 0 and pressure 0.
Prints one line of counts; exits non-zero with a message on the first failure.
"""
import csv
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

import vtk
from vtk.util.numpy_support import vtk_to_numpy


class ErrorObserver:
    def __init__(self):
        self.messages = []

    def __call__(self, obj, event):
        self.messages.append(event)


def fail(msg):
    print("check_vtk: " + msg, file=sys.stderr)
    sys.exit(1)


def read_vtp(path):
    reader = vtk.vtkXMLPolyDataReader()
    obs = ErrorObserver()
    reader.AddObserver("ErrorEvent", obs)
    reader.GetExecutive().AddObserver("ErrorEvent", obs)
    reader.SetFileName(path)
    reader.Update()
    if obs.messages or reader.GetErrorCode() != 0:
        fail(f"{path}: VTK reported an error")
    return reader.GetOutput()


def main():
    run, expected = sys.argv[1], int(sys.argv[2])
    summary = json.load(open(os.path.join(run, "summary.json")))
    fluid = int(summary["particles"])
    boundary = int(summary.get("boundary_particles", 0))

    pvd = ET.parse(os.path.join(run, "particles.pvd")).getroot()
    if pvd.get("type") != "Collection":
        fail("particles.pvd is not a VTK Collection")
    sets = pvd.find("Collection").findall("DataSet")
    if len(sets) != expected:
        fail(f"particles.pvd lists {len(sets)} files, expected {expected}")
    times = [float(d.get("timestep")) for d in sets]
    if any(b <= a for a, b in zip(times, times[1:])):
        fail("particles.pvd times do not increase")

    for d, t in zip(sets, times):
        out = read_vtp(os.path.join(run, d.get("file")))
        n = out.GetNumberOfPoints()
        if n != fluid + boundary:
            fail(f"{d.get('file')}: {n} points, expected {fluid} fluid + {boundary} boundary")
        if out.GetNumberOfVerts() != n:
            fail(f"{d.get('file')}: {out.GetNumberOfVerts()} vertex cells for {n} points")
        tv = out.GetFieldData().GetArray("TimeValue").GetValue(0)
        if tv != t:
            fail(f"{d.get('file')}: TimeValue {tv} != pvd timestep {t}")
        pd = out.GetPointData()
        kind = vtk_to_numpy(pd.GetArray("kind"))
        if (kind[:fluid] != 0).any() or (kind[fluid:] != 1).any():
            fail(f"{d.get('file')}: kind is not 0 for the fluid and 1 for the boundary")
        for name, comps in (("velocity", 3), ("density", 1), ("pressure", 1)):
            arr = pd.GetArray(name)
            if arr is None or arr.GetNumberOfComponents() != comps or arr.GetNumberOfTuples() != n:
                fail(f"{d.get('file')}: array {name} missing or misshapen")
            if not all(math.isfinite(v) for v in vtk_to_numpy(arr).ravel()):
                fail(f"{d.get('file')}: array {name} is not finite")

    # The last file against final.csv, value by value.
    last = read_vtp(os.path.join(run, sets[-1].get("file")))
    pts = vtk_to_numpy(last.GetPoints().GetData())
    pd = last.GetPointData()
    vel = vtk_to_numpy(pd.GetArray("velocity"))
    rho = vtk_to_numpy(pd.GetArray("density"))
    p = vtk_to_numpy(pd.GetArray("pressure"))
    ids = vtk_to_numpy(pd.GetArray("id"))
    rows = list(csv.DictReader(open(os.path.join(run, "final.csv"))))
    if len(rows) != fluid:
        fail(f"final.csv has {len(rows)} rows, expected {fluid}")
    three_d = "z" in rows[0]  # a 3-D run's final.csv has z and vz; a 2-D run's points lie in z = 0
    for r in rows:
        i = int(r["id"])
        got = (pts[i, 0], pts[i, 1], vel[i, 0], vel[i, 1], rho[i], p[i], ids[i])
        want = (float(r["x"]), float(r["y"]), float(r["vx"]), float(r["vy"]), float(r["rho"]), float(r["p"]), i)
        if got != want:
            fail(f"fluid particle {i}: vtp {got} != final.csv {want}")
        if three_d:
            if (pts[i, 2], vel[i, 2]) != (float(r["z"]), float(r["vz"])):
                fail(f"fluid particle {i}: vtp z, vz {(pts[i, 2], vel[i, 2])} != final.csv {(r['z'], r['vz'])}")
        elif pts[i, 2] != 0.0 or vel[i, 2] != 0.0:
            fail(f"fluid particle {i}: non-zero z")
    if boundary and ((vel[fluid:] != 0.0).any() or (p[fluid:] != 0.0).any()):
        fail("boundary particles must have zero velocity and pressure")
    print(f"check_vtk: {len(sets)} files, {fluid} fluid + {boundary} boundary points, last t = {times[-1]}")


if __name__ == "__main__":
    main()
