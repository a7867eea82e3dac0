#!/usr/bin/python3
"""Reads granum's ParaView output back with VTK's own XML readers and checks it against the CSV
files that tests/io/vtk_frames.cpp wrote beside it. Usage: read_vtk.py OUT_DIR"""
import csv
import math
import os
import sys
import xml.etree.ElementTree as ET

import vtk
from vtk.util.numpy_support import vtk_to_numpy

SEGMENTS = 48
CELLS_PER_KIND = {"plane": 1, "disk": SEGMENTS, "cylinder": SEGMENTS}
POINT_ARRAYS = {"id": 1, "radius": 1, "material": 1, "velocity": 3, "angular_velocity": 3, "force": 3,
                "torque": 3, "contacts": 1, "orientation": 4}

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


def read(reader_cls, path):
    r = reader_cls()
    r.SetFileName(path)
    r.Update()
    check(r.GetErrorCode() == 0, f"{path}: reader error code {r.GetErrorCode()}")
    return r.GetOutput()


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def pvd_entries(path):
    root = ET.parse(path).getroot()
    check(root.get("type") == "Collection", f"{path}: not a Collection")
    return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]


def main(out):
    frames = rows(os.path.join(out, "frames.csv"))
    walls = rows(os.path.join(out, "walls.csv"))
    check(len(frames) >= 2, "frames.csv lists fewer than two frames")
    for flavour in ("ascii", "binary"):
        d = os.path.join(out, flavour)
        for stem, ext in (("particles", "vtu"), ("walls", "vtp"), ("contacts", "vtp")):
            entries = pvd_entries(os.path.join(d, f"{stem}.pvd"))
            check(len(entries) == len(frames), f"{flavour}/{stem}.pvd: {len(entries)} entries, {len(frames)} frames")
            for (t, name), fr in zip(entries, frames):
                check(t == float(fr["time"]), f"{flavour}/{stem}.pvd: time {t} != {fr['time']}")
                check(name == f"{stem}_{int(fr['frame']):06d}.{ext}", f"{flavour}/{stem}.pvd: file {name}")
                check(os.path.isfile(os.path.join(d, name)), f"{flavour}/{name} listed but missing")

        for fr in frames:
            k = int(fr["frame"])
            ref = rows(os.path.join(out, f"particles_{k:06d}.csv"))
            # grains
            g = read(vtk.vtkXMLUnstructuredGridReader, os.path.join(d, f"particles_{k:06d}.vtu"))
            tag = f"{flavour} frame {k}"
            check(g.GetNumberOfPoints() == len(ref), f"{tag}: {g.GetNumberOfPoints()} points, CSV has {len(ref)}")
            check(g.GetNumberOfCells() == len(ref), f"{tag}: {g.GetNumberOfCells()} cells")
            check(all(g.GetCellType(c) == vtk.VTK_VERTEX for c in range(g.GetNumberOfCells())), f"{tag}: cell types")
            pd = g.GetPointData()
            for name, ncomp in POINT_ARRAYS.items():
                a = pd.GetArray(name)
                check(a is not None, f"{tag}: no point array {name}")
                if a is not None:
                    check(a.GetNumberOfComponents() == ncomp, f"{tag}: {name} has {a.GetNumberOfComponents()} components")
                    check(a.GetNumberOfTuples() == len(ref), f"{tag}: {name} has {a.GetNumberOfTuples()} tuples")
            ids = vtk_to_numpy(pd.GetArray("id"))
            radii = vtk_to_numpy(pd.GetArray("radius"))
            vel = vtk_to_numpy(pd.GetArray("velocity"))
            pts = vtk_to_numpy(g.GetPoints().GetData())
            q = vtk_to_numpy(pd.GetArray("orientation"))
            for n, row in enumerate(ref):
                check(int(ids[n]) == int(row["id"]), f"{tag}: grain {n} id {ids[n]} != {row['id']}")
                # both are the shortest round-trip text or the raw bits: exact equality
                check(float(radii[n]) == float(row["radius"]), f"{tag}: grain {row['id']} radius {radii[n]} != {row['radius']}")
                for a, key in enumerate("xyz"):
                    check(float(pts[n][a]) == float(row[key]), f"{tag}: grain {row['id']} {key}")
                    check(float(vel[n][a]) == float(row["v" + key]), f"{tag}: grain {row['id']} v{key}")
                check(abs(math.sqrt(sum(float(c) ** 2 for c in q[n])) - 1) < 1e-12, f"{tag}: orientation not unit")
            tv = g.GetFieldData().GetArray("TimeValue")
            check(tv is not None and tv.GetValue(0) == float(fr["time"]), f"{tag}: TimeValue")

            # walls: one surface per wall, cells per kind, cell array 'wall' naming the wall index
            w = read(vtk.vtkXMLPolyDataReader, os.path.join(d, f"walls_{k:06d}.vtp"))
            want = sum(CELLS_PER_KIND[r["kind"]] for r in walls)
            check(w.GetNumberOfPolys() == want, f"{tag}: {w.GetNumberOfPolys()} wall polygons, expected {want}")
            widx = vtk_to_numpy(w.GetCellData().GetArray("wall"))
            for r in walls:
                n = int((widx == int(r["index"])).sum())
                check(n == CELLS_PER_KIND[r["kind"]], f"{tag}: wall {r['name']} has {n} cells")
            for name in ("force", "velocity", "displacement"):
                check(w.GetCellData().GetArray(name) is not None, f"{tag}: no wall cell array {name}")
            # a plane patch covers the grains: the bottom plane's square spans the box of the grains
            b = w.GetBounds()
            xs = [float(r["x"]) for r in ref]
            check(b[0] <= min(xs) and b[1] >= max(xs), f"{tag}: wall patches do not cover the grains")

            # contacts: one line per touching pair
            c = read(vtk.vtkXMLPolyDataReader, os.path.join(d, f"contacts_{k:06d}.vtp"))
            check(c.GetNumberOfLines() == int(fr["contacts"]), f"{tag}: {c.GetNumberOfLines()} contact lines, {fr['contacts']} contacts")
            for name in ("normal_force", "overlap"):
                a = c.GetCellData().GetArray(name)
                check(a is not None and a.GetNumberOfTuples() == c.GetNumberOfLines(), f"{tag}: contact array {name}")
            if c.GetNumberOfLines() > 0:
                ov = vtk_to_numpy(c.GetCellData().GetArray("overlap"))
                fn = vtk_to_numpy(c.GetCellData().GetArray("normal_force"))
                check((ov > 0).all(), f"{tag}: a contact with overlap <= 0")
                check((fn >= 0).all() and fn.max() > 0, f"{tag}: normal forces")

    # the two encodings hold the same numbers
    for fr in frames:
        k = int(fr["frame"])
        a = read(vtk.vtkXMLUnstructuredGridReader, os.path.join(out, "ascii", f"particles_{k:06d}.vtu"))
        b = read(vtk.vtkXMLUnstructuredGridReader, os.path.join(out, "binary", f"particles_{k:06d}.vtu"))
        for name in POINT_ARRAYS:
            check((vtk_to_numpy(a.GetPointData().GetArray(name)) == vtk_to_numpy(b.GetPointData().GetArray(name))).all(),
                  f"frame {k}: ascii and binary differ in {name}")

    # a frame without grains or walls is still readable
    for flavour in ("empty", "empty_binary"):
        d = os.path.join(out, flavour)
        g = read(vtk.vtkXMLUnstructuredGridReader, os.path.join(d, "particles_000000.vtu"))
        check(g.GetNumberOfPoints() == 0, f"{flavour}: {g.GetNumberOfPoints()} points")
        w = read(vtk.vtkXMLPolyDataReader, os.path.join(d, "walls_000000.vtp"))
        check(w.GetNumberOfPolys() == 0, f"{flavour}: {w.GetNumberOfPolys()} wall polygons")
        c = read(vtk.vtkXMLPolyDataReader, os.path.join(d, "contacts_000000.vtp"))
        check(c.GetNumberOfLines() == 0, f"{flavour}: {c.GetNumberOfLines()} contact lines")
        check(len(pvd_entries(os.path.join(d, "particles.pvd"))) == 1, f"{flavour}: particles.pvd")

    if failures:
        for f in failures[:30]:
            print("FAIL:", f)
        print(f"{len(failures)} failure(s)")
        return 1
    print(f"read_vtk: {len(frames)} frames x 2 encodings read back and match the CSV files")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
