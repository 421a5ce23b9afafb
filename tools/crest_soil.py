#!/usr/bin/python3
"""Crest settlement of a finished run, on the soil discs only.

usage: tools/crest_soil.py RUN_DIR [--window X0 X1] [--exclude MATERIAL ...]

The run's own rule (coupling/pipeline.cpp, Crest): the discs that start in the crest window within 2 r_max of the
top; here the top of the discs that are not excluded, so a structure on the crest (a parapet block) is neither the
crest nor its top. Start: the second snapshot (vtu/particles_00001.vtu, written at the end of the settle); end: the
last snapshot. The excluded materials' own settlement and drift are printed too. Material names come from run.log's
"packed region K (NAME)" lines. Needs meshio (Debian: python3-meshio)."""
import argparse, glob, re, sys
import meshio
import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("run")
ap.add_argument("--window", nargs=2, type=float, default=[48.4, 54.4])
ap.add_argument("--exclude", nargs="*", default=[])
a = ap.parse_args()
names = {}
for line in open(a.run + "/run.log", encoding="utf-8"):
    m = re.search(r"packed region (\d+) \(([^)]+)\)", line)
    if m: names[m.group(2)] = int(m.group(1))
for n in a.exclude:
    if n not in names: sys.exit(f"crest_soil: {a.run}/run.log packs no material '{n}' (it packs: {', '.join(names)})")
skip = {names[n] for n in a.exclude}
files = sorted(glob.glob(a.run + "/vtu/particles_*.vtu"))
if len(files) < 2: sys.exit(f"crest_soil: {a.run}/vtu holds {len(files)} snapshot(s); the settled one and a later one are needed")

def table(path):
    m = meshio.read(path)
    d = m.point_data
    return {int(i): (float(p[0]), float(p[1]), float(np.ravel(r)[0]), int(np.ravel(k)[0]))
            for i, p, r, k in zip(d["id"], m.points, d["radius_m"], d["material"])}

A, B = table(files[1]), table(files[-1])
x0, x1 = a.window
win = {i: v for i, v in A.items() if v[3] not in skip and x0 <= v[0] <= x1}
rmax = max(v[2] for v in win.values())
top = max(v[1] + v[2] for v in win.values())
crest = [i for i, v in win.items() if v[1] + v[2] >= top - 2 * rmax]
s = np.array([A[i][1] - B[i][1] for i in crest])
dx = np.array([B[i][0] - A[i][0] for i in crest])
print(f"{a.run}: {len(crest)} crest discs (x {x0}-{x1} m, top {top:.3f} m): settlement max {s.max():.3f} m, "
      f"mean {s.mean():.3f} m; dx mean {dx.mean():.3f} m ({files[1]} -> {files[-1]})")
for n in a.exclude:
    ids = [i for i, v in A.items() if v[3] == names[n]]
    ps = np.array([A[i][1] - B[i][1] for i in ids])
    pdx = np.array([B[i][0] - A[i][0] for i in ids])
    print(f"  {n}: {len(ids)} discs: settlement mean {ps.mean():.3f} m, dx mean {pdx.mean():.3f} m")
