#!/usr/bin/python3
"""Figures and inputs for `ryudo slip` (docs/slip.md).

  fig_slip.py OUT/<name>/slip [--png FILE]
      The section (one colour per material, improved ground hatched; the water table; walls that
      no circle may cross as solid black lines, piles that circles cross without resistance as
      dotted lines) with the critical circles of Fs(kh) and Fs(du), what their slip surfaces cut,
      their Table 4 classes, and the Fs contour of the searched centres (the lowest Fs over the
      radii at each centre).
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
import re
import sys
import xml.etree.ElementTree as ET

import numpy as np


def read_section(path):
    layers, water_table, lines, water = {}, [], {}, []
    with open(path) as f:
        for row in csv.DictReader(f):
            p = (float(row["x_m"]), float(row["y_m"]))
            if row["kind"] == "layer":
                layers.setdefault((row["name"], int(row["loop"])), []).append(p)
            elif row["kind"] == "water_table":
                water_table.append(p)
            elif row["kind"] in ("barrier", "structure"):   # one polyline per (name, loop)
                lines.setdefault((row["kind"], row["name"], int(row["loop"])), []).append(p)
            elif row["kind"] == "river_water":
                water.append(p)
    return layers, water_table, lines, water


def read_layers(path):
    """name -> (gamma, phi_deg, c_Pa, R_L20, improved) from layers.csv (absent in older outputs)."""
    out = {}
    if os.path.exists(path):
        with open(path) as f:
            for row in csv.DictReader(f):
                out[row["name"]] = (float(row["unit_weight_N_per_m3"]), float(row["phi_deg"]), float(row["c_Pa"]),
                                    float(row["R_L20"]), row["improved"] == "1")
    return out


def material_label(props):
    g, phi, c, rl, improved = props
    if improved:
        return f"improved ground, c = {c / 1e3:.1f} kPa"
    parts = [f"phi = {phi:.1f} deg" if phi > 0 else f"c = {c / 1e3:.1f} kPa"]
    if phi > 0 and c > 0:
        parts.append(f"c = {c / 1e3:.1f} kPa")
    if rl > 0:
        parts.append(f"R_L20 = {rl:g} (liquefiable)")
    return ", ".join(parts) + f", {g / 1e3:.1f} kN/m3"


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
    from matplotlib.patches import Patch, Polygon

    layers, wt, lines, water = read_section(os.path.join(folder, "section.csv"))
    props = read_layers(os.path.join(folder, "layers.csv"))
    meta = json.load(open(os.path.join(folder, "slip.json")))
    panels = [t for t in ("kh", "du") if os.path.exists(os.path.join(folder, f"slices_{t}.csv"))]
    # one colour per material (pieces of a layer with the same strength share it), improved ground hatched
    mats = []
    for name, _ in layers:
        key = props.get(name, (0, 0, 0, 0, False)) if props else (name,)
        if key not in mats:
            mats.append(key)
    allp = np.array([p for pts in layers.values() for p in pts])
    x0, x1 = allp[:, 0].min(), allp[:, 0].max()
    y0 = allp[:, 1].min()
    y1 = y0
    for tag in panels:
        cen = os.path.join(folder, f"centres_{tag}.csv")
        if os.path.exists(cen):
            _, uy, g = read_centres(cen)
            rows = np.where(np.isfinite(g).any(axis=1))[0]
            if len(rows):
                y1 = max(y1, uy[rows.max()])
    y1 = max(y1, allp[:, 1].max()) + 1.0
    nkeys = len(mats) + 1 + len(lines)
    rows = -(-nkeys // 3)
    ax_h = 6.4 * (y1 - y0) / (x1 - x0)          # inches of axes for a 7.4 in wide panel
    top_in, bottom_in = 0.75, 0.55 + 0.17 * rows + 0.1
    h = ax_h + top_in + bottom_in
    fig, axes = plt.subplots(1, len(panels), figsize=(7.4 * len(panels), h), squeeze=False)
    fig.subplots_adjust(left=0.06, right=0.99, wspace=0.12, top=1 - top_in / h, bottom=bottom_in / h)
    plain = [m for m in mats if not (props and m[4])]
    cmap = plt.get_cmap("tab10" if len(plain) <= 10 else "tab20")
    ncol = 10 if len(plain) <= 10 else 20
    handles = {}
    for ax, tag in zip(axes[0, :], panels):
        for (name, loop), pts in layers.items():
            key = props.get(name, (0, 0, 0, 0, False)) if props else (name,)
            k = mats.index(key)
            improved = props and key[4]
            shade = str(0.55 + 0.3 * min(1.0, 147.2e3 / max(key[2], 1.0))) if improved else None  # stronger: darker
            fc = "white" if loop else (shade if improved else cmap(plain.index(key) % ncol))
            ax.add_patch(Polygon(pts, closed=True, fc=fc, ec="k", lw=0.4, alpha=0.55, hatch="xx" if improved else None))
            if loop == 0 and key not in handles:
                handles[key] = Patch(fc=fc, ec="k", lw=0.4, alpha=0.55, hatch="xx" if improved else None,
                                     label=material_label(key) if props else name)
        if water:
            ax.add_patch(Polygon(water, closed=True, fc="lightblue", ec="none", alpha=0.5))
        if wt:
            w = np.array(wt)
            (hw,) = ax.plot(w[:, 0], w[:, 1], "b--", lw=1, label="water table")
            handles["wt"] = hw
        for (kind, name, _), pts in lines.items():
            b = np.array(pts)
            if kind == "barrier":
                (hl,) = ax.plot(b[:, 0], b[:, 1], "k-", lw=2.5, label=f"{name}: never crossed")
            else:
                (hl,) = ax.plot(b[:, 0], b[:, 1], color="0.3", ls=":", lw=2.0, label=f"{name}: crossed, NOT counted")
            handles[(kind, name)] = hl
        cen = os.path.join(folder, f"centres_{tag}.csv")
        if os.path.exists(cen):
            ux, uy, g = read_centres(cen)
            fmin = np.nanmin(g)
            levels = np.linspace(fmin, min(np.nanmax(g), fmin + 1.0), 9)
            if np.isfinite(fmin) and levels[-1] > levels[0]:
                cs = ax.contour(ux, uy, np.clip(g, None, levels[-1]), levels=levels, cmap="viridis_r", linewidths=0.8)
                ax.clabel(cs, cs.levels[::2], fmt="%.2f", fontsize=7)
        xc, yc, R, fs, x, b = read_circle(os.path.join(folder, f"slices_{tag}.csv"))
        xe = np.linspace(x.min() - 0.5 * b[0], x.max() + 0.5 * b[0], 300)
        ax.plot(xe, yc - np.sqrt(np.maximum(R * R - (xe - xc) ** 2, 0)), "r-", lw=2.2)
        ax.plot([xc], [yc], "r+", ms=12, mew=2)
        if "through_x_m" in meta:
            ax.axvline(meta["through_x_m"], color="r", lw=0.6, ls="-.", alpha=0.6)
        if tag == "kh":
            label = "Fs(kh = %g)" % meta.get("kh", float("nan"))
        else:
            src = meta.get("du_source", "")
            label = "Fs(du from the DEM run)" if src.startswith("DEM") else "Fs(du from F_L)"
        cls = meta.get(f"table4_settlement_from_fs_{tag}_over_H")
        cls_txt = "" if cls is None else f"; Table 4: {'0' if cls == 0 else '%gH' % cls}"
        ax.set_title(f"{meta.get('section', '')}: {label} = {fs:.3f} ({meta.get('method', '')}){cls_txt}\n"
                     f"critical circle (+) centre ({xc:.1f}, {yc:.1f}) m, R = {R:.1f} m"
                     + (f", through x = {meta['through_x_m']:g} m" if "through_x_m" in meta else "")
                     + "; contours: lowest Fs per centre", fontsize=8.5)
        for mx, my in re.findall(r"at \(([-0-9.]+), ([-0-9.]+)\)", meta.get(f"fs_{tag}_crosses_uncounted", "")):
            (hx,) = ax.plot([float(mx)], [float(my)], "mX", ms=9, label="slip surface crosses an uncounted pile")
            handles["cross"] = hx
        cuts = meta.get(f"fs_{tag}_cuts")
        if cuts:
            ax.text(0.01, 0.99, "slip surface: " + cuts.replace(", ", "\n"), transform=ax.transAxes, fontsize=6,
                    va="top", ha="left", bbox=dict(fc="white", ec="0.7", alpha=0.8))
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    names_of = {}
    for name, loop in layers:
        if loop == 0:
            key = props.get(name, (0, 0, 0, 0, False)) if props else (name,)
            names_of.setdefault(key, []).append(name)
    for key, hnd in handles.items():
        if key in names_of and props:
            n = names_of[key]
            who = ", ".join(n[:2]) + (f" +{len(n) - 2}" if len(n) > 2 else "")
            hnd.set_label(f"{who}: {material_label(key)}")
    fig.legend(handles=list(handles.values()), loc="lower center", ncol=3, fontsize=7, frameon=False)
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
