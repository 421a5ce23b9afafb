#!/usr/bin/python3
"""Figures and inputs for `ryudo slip` (docs/slip.md).

  fig_slip.py OUT/<name>/slip [--png FILE]
      The section (layers, water table, sheet piles) with the critical circles of Fs(kh) and
      Fs(du), and the Fs contour of the searched centres (the minimum over radii at each centre).
      Writes OUT/<name>/slip/slip.png unless --png is given.
  fig_slip.py du-from-run RUN_DIR
      Writes RUN_DIR/slip_du_points.csv (x_m,y_m,u_ratio) from the last particle snapshot of a
      finished DEM run: each disc at its position at the start of shaking (position minus
      displacement_m) with its U/sigma_ini at the end; `ryudo slip --du RUN_DIR` reads it.
"""
import argparse
import csv
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np


def read_section(path):
    layers, water_table, barriers, water = {}, [], {}, []
    with open(path) as f:
        for row in csv.DictReader(f):
            p = (float(row["x_m"]), float(row["y_m"]))
            if row["kind"] == "layer":
                layers.setdefault((row["name"], int(row["loop"])), []).append(p)
            elif row["kind"] == "water_table":
                water_table.append(p)
            elif row["kind"] == "barrier":
                barriers.setdefault(row["name"], []).append(p)
            elif row["kind"] == "river_water":
                water.append(p)
    return layers, water_table, barriers, water


def read_centres(path):
    xs, ys, fs = [], [], []
    with open(path) as f:
        for row in csv.DictReader(f):
            xs.append(float(row["xc_m"]))
            ys.append(float(row["yc_m"]))
            fs.append(float(row["fs_min"]) if row["fs_min"] else math.nan)
    ux, uy = sorted(set(xs)), sorted(set(ys))
    grid = np.full((len(uy), len(ux)), np.nan)
    for x, y, v in zip(xs, ys, fs):
        grid[uy.index(y), ux.index(x)] = v
    return np.array(ux), np.array(uy), grid


def read_circle(path):
    with open(path) as f:
        head = f.readline()
        rows = list(csv.DictReader(f))
    vals = dict(kv.split("=") for kv in head[1:].split() if "=" in kv)
    x = np.array([float(r["x_m"]) for r in rows])
    b = np.array([float(r["b_m"]) for r in rows])
    return float(vals["xc_m"]), float(vals["yc_m"]), float(vals["R_m"]), float(vals["Fs"]), x, b


def figure(folder, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon

    layers, wt, barriers, water = read_section(os.path.join(folder, "section.csv"))
    meta = json.load(open(os.path.join(folder, "slip.json")))
    panels = [t for t in ("kh", "du") if os.path.exists(os.path.join(folder, f"slices_{t}.csv"))]
    # side by side: a dike section with its centre grid is about as tall as it is wide
    fig, axes = plt.subplots(1, len(panels), figsize=(7.2 * len(panels), 7.4), squeeze=False)
    cmap = plt.get_cmap("tab20")
    names = sorted({n for n, _ in layers})
    for ax, tag in zip(axes[0, :], panels):
        for (name, loop), pts in layers.items():
            ax.add_patch(Polygon(pts, closed=True, fc="white" if loop else cmap(names.index(name) % 20),
                                 ec="k", lw=0.5, alpha=0.6, label=name if loop == 0 else None))
        if water:
            ax.add_patch(Polygon(water, closed=True, fc="lightblue", ec="none", alpha=0.5))
        if wt:
            w = np.array(wt)
            ax.plot(w[:, 0], w[:, 1], "b--", lw=1, label="water table")
        for name, pts in barriers.items():
            b = np.array(pts)
            ax.plot(b[:, 0], b[:, 1], "k-", lw=2.5, label=name)
        cen = os.path.join(folder, f"centres_{tag}.csv")
        if os.path.exists(cen):
            ux, uy, g = read_centres(cen)
            fmin = np.nanmin(g)
            levels = np.linspace(fmin, min(np.nanmax(g), fmin + 1.5), 12)
            if np.isfinite(fmin) and levels[-1] > levels[0]:
                cs = ax.contour(ux, uy, np.clip(g, None, levels[-1]), levels=levels, cmap="viridis", linewidths=0.8)
                ax.clabel(cs, fmt="%.2f", fontsize=6)
        xc, yc, R, fs, x, b = read_circle(os.path.join(folder, f"slices_{tag}.csv"))
        xe = np.linspace(x.min() - 0.5 * b[0], x.max() + 0.5 * b[0], 200)
        ax.plot(xe, yc - np.sqrt(np.maximum(R * R - (xe - xc) ** 2, 0)), "r-", lw=2)
        ax.plot([xc], [yc], "r+", ms=10)
        label = "Fs(kh = %g)" % meta.get("kh", float("nan")) if tag == "kh" else "Fs(du)"
        ax.set_title(f"{meta.get('section', '')}: {label} = {fs:.3f} ({meta.get('method', '')})\n"
                     f"critical circle ({xc:.1f}, {yc:.1f}) m, R = {R:.1f} m; contours: min Fs per centre",
                     fontsize=10)
        ax.set_aspect("equal")
        ax.autoscale()
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.legend(fontsize=6, loc="lower right", ncol=3)
    fig.tight_layout()
    png = png or os.path.join(folder, "slip.png")
    tmp = png + ".tmp.png"
    fig.savefig(tmp, dpi=130)
    os.replace(tmp, png)
    print(png)


def last_vtu(run_dir):
    pvd = os.path.join(run_dir, "particles.pvd")
    if not os.path.exists(pvd):
        sys.exit(f"{pvd}: not found; expected the particles.pvd of a finished `ryudo run`")
    sets = ET.parse(pvd).getroot().iter("DataSet")
    last = max(sets, key=lambda e: float(e.get("timestep")))
    return os.path.join(run_dir, last.get("file"))


def du_from_run(run_dir):
    import meshio
    vtu = last_vtu(run_dir)
    m = meshio.read(vtu)
    pd = m.point_data
    for key in ("u_ratio", "displacement_m"):
        if key not in pd:
            sys.exit(f"{vtu}: point array '{key}' missing; expected the arrays of docs/outputs.md")
    x0 = m.points[:, :2] - pd["displacement_m"][:, :2]
    out = os.path.join(run_dir, "slip_du_points.csv")
    tmp = out + ".tmp"
    with open(tmp, "w") as f:
        f.write("x_m,y_m,u_ratio\n")
        for (x, y), r in zip(x0, pd["u_ratio"].ravel()):
            f.write(f"{x:.6f},{y:.6f},{r:.6f}\n")
    os.replace(tmp, out)
    print(out)


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "du-from-run":
        ap = argparse.ArgumentParser(prog="fig_slip.py du-from-run")
        ap.add_argument("run_dir")
        du_from_run(ap.parse_args(sys.argv[2:]).run_dir)
        return
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("folder", help="OUT/<name>/slip written by `ryudo slip`")
    ap.add_argument("--png", help="output file (default: FOLDER/slip.png)")
    a = ap.parse_args()
    figure(a.folder, a.png)


if __name__ == "__main__":
    main()
