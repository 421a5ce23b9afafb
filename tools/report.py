#!/usr/bin/python3
"""ryudo report OUT_DIR: figures and report.md for one run folder (OUT/<name>/ of `ryudo run`).

Reads summary.json, history.csv, resolved.toml and particles.pvd (the last snapshot, and every snapshot for
the 2 m crest-centre settlement); writes OUT_DIR/png/*.png and OUT_DIR/report.md. Units are SI (m, s, Pa).
Exit codes: 0 ok, 2 the folder is not a run folder (a required file is missing or unreadable).

Definitions (docs/report.md):
  crest discs      discs whose settled centre lies in the crest window outputs.crest = [x_min, x_max] and whose
                   settled top (y + r) lies within 2 R_max of the highest settled disc top in that window
                   (the set `ryudo run` uses for crest_settlement_m);
  centre mean      mean settlement of the crest discs within 1 m of the window's centre (a 2 m window);
  toes             the river-side (left) and land-side (right) ends of the embankment material's settled discs
                   at the ground surface; toe dx = mean horizontal displacement of surface discs within 1 m;
  area fractions   disc area with U/σ_ini ≥ 0.8 over the disc area below the water table (of the iwan_sand
                   layers when the case has any), in the vertical strip under the crest window and in the
                   strip under the riverbed (where the settled ground surface lies more than 1 m below the
                   water table).
"""
import csv
import json
import math
import os
import pathlib
import re
import sys
import xml.etree.ElementTree as ET

import numpy as np

try:
    import tomllib
except ImportError:  # Python < 3.11
    tomllib = None

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
from matplotlib.colors import BoundaryNorm, ListedColormap  # noqa: E402

import meshio  # noqa: E402

U_CLASSES = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]  # the paper's classes (Figures 15-16)
U_COLOURS = ["#2b4c9b", "#3fa7d6", "#8cc63f", "#f6c500", "#e03c31"]
DPI = 150


class RunFolderError(Exception):
    pass


# ---------------------------------------------------------------------------------------------- reading
def read_summary(out):
    p = out / "summary.json"
    if not p.exists():
        raise RunFolderError(f"{p}: missing (expected the summary.json that `ryudo run` writes)")
    try:
        return json.loads(p.read_text())
    except json.JSONDecodeError as e:
        raise RunFolderError(f"{p}: line {e.lineno}: not valid JSON ({e.msg}); expected a flat JSON object")


def read_resolved(out):
    p = out / "resolved.toml"
    if not p.exists() or tomllib is None:
        return {}
    try:
        return tomllib.loads(p.read_text())
    except Exception as e:  # noqa: BLE001
        raise RunFolderError(f"{p}: not valid TOML ({e}); expected the resolved case `ryudo run` writes")


def read_history(out):
    p = out / "history.csv"
    if not p.exists():
        return {}
    with p.open(newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    cols = {}
    for k in rows[0].keys():
        if k == "stage":
            cols[k] = np.array([r[k] for r in rows])
            continue
        vals = []
        for r in rows:
            v = r.get(k, "")
            try:
                vals.append(float(v) if v not in ("", None) else math.nan)
            except ValueError:
                vals.append(math.nan)
        cols[k] = np.array(vals)
    return cols


def read_pvd(out):
    p = out / "particles.pvd"
    if not p.exists():
        raise RunFolderError(f"{p}: missing (expected the particle snapshots `ryudo run` writes)")
    try:
        tree = ET.parse(p)
    except ET.ParseError as e:
        raise RunFolderError(f"{p}: not valid XML ({e}); expected a VTK PVD collection")
    series = []
    for ds in tree.iter("DataSet"):
        f = out / ds.get("file", "")
        try:
            t = float(ds.get("timestep"))
        except (TypeError, ValueError):
            raise RunFolderError(f"{p}: DataSet file={ds.get('file')!r}: timestep {ds.get('timestep')!r}, "
                                 "expected a number")
        series.append((t, f))
    if not series:
        raise RunFolderError(f"{p}: no DataSet entries; expected at least one snapshot")
    return series


class Snapshot:
    def __init__(self, path):
        try:
            m = meshio.read(path)
        except Exception as e:  # noqa: BLE001
            raise RunFolderError(f"{path}: meshio cannot read it ({e}); expected a VTU disc snapshot")
        pd = m.point_data
        need = ["radius_m", "displacement_m"]
        for k in need:
            if k not in pd:
                raise RunFolderError(f"{path}: point array '{k}' missing; expected the arrays of docs/outputs.md")
        self.x = m.points[:, 0].astype(float)
        self.y = m.points[:, 1].astype(float)
        self.r = np.asarray(pd["radius_m"], float).reshape(-1)
        d = np.asarray(pd["displacement_m"], float).reshape(len(self.x), -1)
        self.dx, self.dy = d[:, 0], d[:, 1]
        self.x0, self.y0 = self.x - self.dx, self.y - self.dy  # settled positions
        n = len(self.x)
        self.u = np.asarray(pd.get("u_ratio", np.zeros(n)), float).reshape(-1)
        self.material = np.asarray(pd.get("material", np.zeros(n)), int).reshape(-1)
        self.id = np.asarray(pd.get("id", np.arange(n)), int).reshape(-1)
        self.n = n


# -------------------------------------------------------------------------------------- derived figures
def surface_profile(x, y_top, lo, hi, bin_w):
    """Highest disc top per x bin: the ground surface as a polyline."""
    nb = max(1, int(math.ceil((hi - lo) / bin_w)))
    edges = lo + bin_w * np.arange(nb + 1)
    k = np.clip(((x - lo) / bin_w).astype(int), 0, nb - 1)
    top = np.full(nb, -np.inf)
    np.maximum.at(top, k, y_top)
    xc = 0.5 * (edges[:-1] + edges[1:])
    ok = np.isfinite(top)
    return xc[ok], top[ok]


def crest_sets(s, window):
    """Crest discs (the set of `ryudo run`) and, within them, the 2 m centre window."""
    x_lo, x_hi = window
    inwin = (s.x0 >= x_lo) & (s.x0 <= x_hi)
    if not inwin.any():
        return None, None
    top = np.max(s.y0[inwin] + s.r[inwin])
    rmax = np.max(s.r[inwin])
    crest = inwin & (s.y0 + s.r >= top - 2 * rmax)
    c = 0.5 * (x_lo + x_hi)
    centre = crest & (np.abs(s.x0 - c) <= 1.0)
    return crest, centre


def water_level_fn(case):
    g = case.get("geometry", {})
    if "water_table" in g:
        pts = np.array(g["water_table"], float)
        return lambda x: np.interp(x, pts[:, 0], pts[:, 1])
    if "water_level_m" in g:
        wl = float(g["water_level_m"])
        return lambda x: np.full_like(np.asarray(x, float), wl)
    return None


def material_names(case):
    return list(case.get("materials", {}).keys())


def toes(s, case):
    """River-side and land-side toes: ends of the embankment material's settled discs at the surface."""
    names = material_names(case)
    emb = [i for i, n in enumerate(names) if "embank" in n.lower()]
    if not emb:
        return None
    e = np.isin(s.material, emb)
    if not e.any():
        return None
    rmax = float(np.max(s.r))
    xs, tops = surface_profile(s.x0, s.y0 + s.r, float(np.min(s.x0)), float(np.max(s.x0)) + 1e-9, 2 * rmax)
    surf_at = lambda xq: np.interp(xq, xs, tops)  # noqa: E731
    surface = s.y0 + s.r >= surf_at(s.x0) - 2 * rmax
    out = {}
    for side, xt in (("river", float(np.min(s.x0[e]))), ("land", float(np.max(s.x0[e])))):
        near = surface & (np.abs(s.x0 - xt) <= 1.0)
        if near.any():
            out[side] = (xt, float(np.mean(s.dx[near])), float(np.mean(-s.dy[near])), int(near.sum()))
    return out


def area_fractions(s, case, window, threshold=0.8):
    """Disc-area fraction with U/σ_ini ≥ threshold below the water table, under the crest and the riverbed."""
    wl = water_level_fn(case)
    if wl is None:
        return None
    rmax = float(np.max(s.r))
    lo, hi = float(np.min(s.x0)), float(np.max(s.x0)) + 1e-9
    xs, tops = surface_profile(s.x0, s.y0 + s.r, lo, hi, 2 * rmax)
    wet = s.y0 < wl(s.x0)
    # the liquefiable layers (law iwan_sand) when the case names any, as ru_ge_0p8_area of summary.json
    mats = case.get("materials", {})
    sand = [i for i, n in enumerate(mats) if isinstance(mats[n], dict) and mats[n].get("law") == "iwan_sand"]
    if sand:
        wet = wet & np.isin(s.material, sand)
    area = math.pi * s.r ** 2
    res = {}
    strips = {}
    if window is not None:
        strips["crest"] = (window[0], window[1])
    # riverbed: the settled surface more than 1 m below the water table, away from the side walls
    bed = tops < wl(xs) - 1.0
    if bed.any():
        # the longest run of consecutive bed bins (a stray low bin, e.g. at a side wall, is not the river)
        best, start = (0, 0, -1), None
        for k, flag in enumerate(list(bed) + [False]):
            if flag and start is None:
                start = k
            elif not flag and start is not None:
                if k - start > best[0]:
                    best = (k - start, start, k - 1)
                start = None
        strips["riverbed"] = (float(xs[best[1]]), float(xs[best[2]]))
    for name, (a, b) in strips.items():
        sel = wet & (s.x0 >= a) & (s.x0 <= b)
        tot = float(area[sel].sum())
        if tot <= 0:
            continue
        liq = float(area[sel & (s.u >= threshold)].sum())
        res[name] = (a, b, liq / tot, int(sel.sum()))
    return res


def psa_nigam_jennings(acc, dt, periods, zeta=0.05):
    """5 %-damped pseudo-spectral acceleration ω² max|x| of a piecewise-linear record (Nigam & Jennings 1969)."""
    w = 2 * np.pi / np.asarray(periods, float)
    wd = w * math.sqrt(1 - zeta ** 2)
    E = np.exp(-zeta * w * dt)
    S, C = np.sin(wd * dt), np.cos(wd * dt)
    q = zeta / math.sqrt(1 - zeta ** 2)
    a11 = E * (q * S + C)
    a12 = E * S / wd
    a21 = -w / math.sqrt(1 - zeta ** 2) * E * S
    a22 = E * (C - q * S)
    t1 = (2 * zeta ** 2 - 1) / (w ** 2 * dt)
    t2 = 2 * zeta / (w ** 3 * dt)
    b11 = E * ((t1 + zeta / w) * S / wd + (t2 + 1 / w ** 2) * C) - t2
    b12 = -E * (t1 * S / wd + t2 * C) - 1 / w ** 2 + t2
    b21 = E * ((t1 + zeta / w) * (C - q * S) - (t2 + 1 / w ** 2) * (wd * S + zeta * w * C)) + 1 / (w ** 2 * dt)
    b22 = -E * (t1 * (C - q * S) - t2 * (wd * S + zeta * w * C)) - 1 / (w ** 2 * dt)
    x = np.zeros_like(w)
    v = np.zeros_like(w)
    xmax = np.zeros_like(w)
    for i in range(len(acc) - 1):
        x, v = (a11 * x + a12 * v + b11 * acc[i] + b12 * acc[i + 1],
                a21 * x + a22 * v + b21 * acc[i] + b22 * acc[i + 1])
        np.maximum(xmax, np.abs(x), out=xmax)
    return w ** 2 * xmax


# ------------------------------------------------------------------------------------------------ figures
def disc_axes(s, title, figw=12.0):
    xmin = float(min(np.min(s.x - s.r), np.min(s.x0 - s.r)))
    xmax = float(max(np.max(s.x + s.r), np.max(s.x0 + s.r)))
    ymin = float(min(np.min(s.y - s.r), np.min(s.y0 - s.r)))
    ymax = float(max(np.max(s.y + s.r), np.max(s.y0 + s.r)))
    pad = 0.02 * (xmax - xmin)
    aspect = (ymax - ymin + 2 * pad) / (xmax - xmin + 2 * pad)
    fig, ax = plt.subplots(figsize=(figw, max(2.6, min(9.0, figw * aspect * 0.95 + 1.4))))
    ax.set_xlim(xmin - pad, xmax + pad)
    ax.set_ylim(ymin - pad, ymax + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)  (river side ← → land side)")
    ax.set_ylabel("y (m)")
    ax.set_title(title, loc="left", fontsize=10)
    return fig, ax


def draw_discs(ax, s, values, cmap, norm):
    coll = EllipseCollection(2 * s.r, 2 * s.r, np.zeros(s.n), units="xy", offsets=np.column_stack([s.x, s.y]),
                             offset_transform=ax.transData, cmap=cmap, norm=norm, linewidths=0)
    coll.set_array(np.asarray(values, float))
    ax.add_collection(coll)
    return coll


def draw_surfaces(ax, s, case):
    rmax = float(np.max(s.r))
    lo, hi = float(np.min(s.x0)), float(np.max(s.x0)) + 1e-9
    xs0, t0 = surface_profile(s.x0, s.y0 + s.r, lo, hi, 2 * rmax)
    ax.plot(xs0, t0, "k--", lw=0.9, label="surface after settling")
    wl = water_level_fn(case)
    if wl is not None:
        xx = np.array([lo, hi])
        ax.plot(xx, wl(xx), color="#1f77b4", lw=1.2, ls="-", alpha=0.8, label="water table")


def fig_u_ratio(s, case, time_s, path):
    fig, ax = disc_axes(s, f"U/σ_ini at t = {time_s:.2f} s of shaking (deformed section, true scale)")
    cmap = ListedColormap(U_COLOURS)
    cmap.set_over(U_COLOURS[-1])
    norm = BoundaryNorm(U_CLASSES, cmap.N)
    coll = draw_discs(ax, s, np.clip(s.u, 0.0, 1.0 - 1e-12), cmap, norm)
    draw_surfaces(ax, s, case)
    cb = fig.colorbar(coll, ax=ax, shrink=0.85, pad=0.02, ticks=U_CLASSES)
    cb.set_label("U/σ_ini (–)")
    ax.legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=2, fontsize=8, frameon=False)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI, bbox_inches="tight")
    plt.close(fig)


def fig_displacement(s, case, time_s, path):
    mag = np.hypot(s.dx, s.dy)
    fig, ax = disc_axes(s, f"Displacement magnitude since the end of settling, t = {time_s:.2f} s")
    vmax = float(np.max(mag)) if np.max(mag) > 0 else 1.0
    coll = draw_discs(ax, s, mag, plt.get_cmap("viridis"), plt.Normalize(0.0, vmax))
    draw_surfaces(ax, s, case)
    # arrows: mean displacement on a coarse grid (true length when the largest is ≥ 0.5 m, else scaled)
    if np.max(mag) > 0:
        cell = max(4.0 * float(np.max(s.r)), (np.max(s.x0) - np.min(s.x0)) / 40.0)
        ix = ((s.x0 - np.min(s.x0)) / cell).astype(int)
        iy = ((s.y0 - np.min(s.y0)) / cell).astype(int)
        key = ix * 100000 + iy
        uk, inv = np.unique(key, return_inverse=True)
        cnt = np.bincount(inv)
        gx, gy = np.bincount(inv, s.x0) / cnt, np.bincount(inv, s.y0) / cnt
        ux, uy = np.bincount(inv, s.dx) / cnt, np.bincount(inv, s.dy) / cnt
        umax = float(np.max(np.hypot(ux, uy)))
        if umax > 0:
            scale = 1.0 if umax >= 0.5 * cell else umax / (0.5 * cell)
            ax.quiver(gx, gy, ux, uy, angles="xy", scale_units="xy", scale=scale, width=0.0015, color="white",
                      edgecolor="k", linewidth=0.3)
            ax.set_title(ax.get_title(loc="left") + f"\narrows: mean displacement per {cell:.2g} m cell, "
                         f"{'true length' if scale == 1.0 else f'drawn ×{1 / scale:.3g}'}; largest {umax:.3g} m",
                         loc="left", fontsize=10)
    cb = fig.colorbar(coll, ax=ax, shrink=0.85, pad=0.02)
    cb.set_label("|u| (m)")
    ax.legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=2, fontsize=8, frameon=False)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI, bbox_inches="tight")
    plt.close(fig)


def shake_rows(h):
    if not h or "stage" not in h:
        return None
    m = h["stage"] == "shake"
    return m if m.any() else None


def fig_crest(h, centre_series, summary, path):
    m = shake_rows(h)
    fig, ax = plt.subplots(figsize=(9, 4.2))
    drawn = False
    if m is not None and np.isfinite(h["crest_settlement_max_m"][m]).any():
        t = h["time_s"][m]
        ax.plot(t, h["crest_settlement_max_m"][m], color="#c0392b", lw=1.4,
                label="maximum over the crest discs (Table 4)")
        ax.plot(t, h["crest_settlement_mean_m"][m], color="#2c3e50", lw=1.1, label="mean over the crest window")
        drawn = True
    if centre_series:
        tc, sc = zip(*centre_series)
        ax.plot(tc, sc, "o", ms=4, color="#16a085", label="mean over the 2 m crest-centre window (snapshots)")
        drawn = True
    if not drawn:
        ax.text(0.5, 0.5, "no crest window (outputs.crest) in this case", ha="center", va="center",
                transform=ax.transAxes)
    H = summary.get("H_m")
    if H and drawn:
        sec = ax.secondary_yaxis("right", functions=(lambda v: v / H, lambda v: v * H))
        sec.set_ylabel("settlement / H (–)")
    ax.set_xlabel("time of shaking t (s)")
    ax.set_ylabel("crest settlement (m, downward +)")
    ax.set_title("Crest settlement history")
    ax.grid(alpha=0.3)
    if drawn:
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI, bbox_inches="tight")
    plt.close(fig)


def fig_horizontal(h, toe_series, path):
    """Horizontal crest displacement (history.csv) and toe displacements (snapshots), +x toward the land."""
    m = shake_rows(h)
    fig, ax = plt.subplots(figsize=(9, 4.2))
    drawn = False
    if m is not None and "crest_dx_m" in h and np.isfinite(h["crest_dx_m"][m]).any():
        ax.plot(h["time_s"][m], h["crest_dx_m"][m], color="#2c3e50", lw=1.3, label="crest (mean dx of the crest discs)")
        drawn = True
    styles = {"river": ("#1f77b4", "s", "river-side toe"), "land": ("#d35400", "^", "land-side toe")}
    for side, pts in toe_series.items():
        if pts:
            t, dx = zip(*pts)
            c, mk, lab = styles[side]
            ax.plot(t, dx, marker=mk, ms=4, lw=0.9, color=c, label=f"{lab} (surface discs within 1 m, snapshots)")
            drawn = True
    if not drawn:
        ax.text(0.5, 0.5, "no crest window or embankment material in this case", ha="center", va="center",
                transform=ax.transAxes)
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xlabel("time of shaking t (s)")
    ax.set_ylabel("horizontal displacement dx (m)\n(+ toward the land, − toward the river)")
    ax.set_title("Horizontal displacement of the crest and the toes")
    ax.grid(alpha=0.3)
    if drawn:
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI, bbox_inches="tight")
    plt.close(fig)


def fig_base_motion(h, path):
    m = shake_rows(h)
    fig, axs = plt.subplots(3, 1, figsize=(9, 6.4), sharex=True)
    if m is None:
        axs[0].text(0.5, 0.5, "no shaking rows in history.csv", ha="center", va="center", transform=axs[0].transAxes)
    else:
        t = h["time_s"][m]
        for ax, col, lab, c in ((axs[0], "base_acc_x_m_per_s2", "acceleration (m/s²)", "#c0392b"),
                                (axs[1], "base_vel_x_m_per_s", "velocity (m/s)", "#2c3e50"),
                                (axs[2], "base_disp_x_m", "displacement (m)", "#16a085")):
            v = h[col][m]
            ax.plot(t, v, color=c, lw=0.9)
            ax.set_ylabel(lab)
            ax.grid(alpha=0.3)
            k = int(np.nanargmax(np.abs(v))) if np.isfinite(v).any() else None
            if k is not None:
                ax.plot([t[k]], [v[k]], "o", ms=3, color=c)
                ax.text(0.995, 0.95, f"peak {v[k]:+.3g} {lab.split('(')[1].rstrip(')')} at t = {t[k]:.2f} s",
                        transform=ax.transAxes, ha="right", va="top", fontsize=8,
                        bbox=dict(fc="white", alpha=0.8, lw=0))
    axs[0].set_title("Base motion (horizontal, +x toward the land side), from history.csv")
    axs[2].set_xlabel("time of shaking t (s)")
    fig.tight_layout()
    fig.savefig(path, dpi=DPI, bbox_inches="tight")
    plt.close(fig)


def base_spectrum(h):
    m = shake_rows(h)
    if m is None:
        return None
    t = h["time_s"][m]
    a = h["base_acc_x_m_per_s2"][m]
    ok = np.isfinite(t) & np.isfinite(a)
    t, a = t[ok], a[ok]
    if len(t) < 8:
        return None
    dts = np.diff(t)
    dt = float(np.median(dts))
    if dt <= 0:
        return None
    # resample on the median interval (rows are at outputs.history_interval_s, plus stage-end rows)
    tg = np.arange(t[0], t[-1] + 0.5 * dt, dt)
    ag = np.interp(tg, t, a)
    tmin = max(0.02, 4 * dt)
    tmax = 5.0
    periods = np.logspace(math.log10(tmin), math.log10(tmax), 150)
    # free vibration after the record (zeros for the longest period) so that long-period peaks are caught
    ag = np.concatenate([ag, np.zeros(int(math.ceil(tmax / dt)))])
    return dt, periods, psa_nigam_jennings(ag, dt, periods)


def fig_spectrum(spec, path):
    fig, ax = plt.subplots(figsize=(7, 4.2))
    if spec is None:
        ax.text(0.5, 0.5, "no base motion in history.csv", ha="center", va="center", transform=ax.transAxes)
    else:
        dt, T, psa = spec
        ax.semilogx(T, psa, color="#c0392b", lw=1.4)
        k = int(np.argmax(psa))
        ax.plot([T[k]], [psa[k]], "o", ms=4, color="#c0392b")
        ax.text(0.98, 0.95, f"max {psa[k]:.3g} m/s² at T = {T[k]:.3g} s", transform=ax.transAxes, ha="right",
                va="top", fontsize=8, bbox=dict(fc="white", alpha=0.8, lw=0))
        ax.set_title(f"Base motion: 5 %-damped PSA (history.csv samples, Δt = {dt:.3g} s)", fontsize=10)
        ax.set_xticks([0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5])
        ax.get_xaxis().set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
        ax.set_ylim(bottom=0)
    ax.set_xlabel("period T (s)")
    ax.set_ylabel("PSA (m/s²)")
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(path, dpi=DPI, bbox_inches="tight")
    plt.close(fig)


def fig_u_history(h, path):
    m = shake_rows(h)
    fig, ax = plt.subplots(figsize=(9, 3.6))
    if m is not None:
        t = h["time_s"][m]
        ax.plot(t, h["u_ratio_max"][m], color="#e03c31", lw=1.1, label="maximum over discs")
        ax.plot(t, h["u_ratio_mean"][m], color="#2b4c9b", lw=1.1, label="mean over discs")
        ax.legend(fontsize=8)
    ax.set_xlabel("time of shaking t (s)")
    ax.set_ylabel("U/σ_ini (–)")
    ax.set_ylim(bottom=0)
    ax.set_title("Excess pore-pressure ratio history")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI, bbox_inches="tight")
    plt.close(fig)


# ---------------------------------------------------------------------------------------------- report.md
KNOWN = {
    "version": "program version", "case": "case name", "schema": "case schema",
    "discs": "discs at the end", "contacts": "contacts at the end",
    "porosity_achieved": "packing porosity measured away from walls",
    "dt_s": "time step", "dt_crit_s": "critical time step √(m_min/k_max)", "dt_over_dt_crit": "time step ratio",
    "settle_unbalanced_ratio": "final unbalanced-force ratio of the settle stage",
    "settle_time_s": "simulated time of the settle stage", "K0": "σ'h/σ'v of the settled free field",
    "shake_duration_s": "shaking time", "base_pga_m_per_s2": "peak base acceleration",
    "motion": "the motion as processed (file, window, scale, polarity)",
    "motion_file": "motion file", "motion_window_start_s": "start of the motion window",
    "motion_scale": "scale factor applied", "motion_polarity": "polarity (+1 as recorded, +x = land side)",
    "motion_stand_in": "the record stands in for the paper's",
    "rough_base_discs": "discs of the lowest layer fixed to the base",
    "base_residual_disp_m": "base displacement at the end of the motion (baseline residual)",
    "base_residual_vel_m_per_s": "base velocity at the end of the motion (baseline residual)",
    "crest_settlement_m": "maximum settlement over the crest discs (Table 4 uses it)",
    "crest_settlement_mean_m": "mean settlement over the crest discs of the crest window",
    "crest_dx_m": "mean horizontal displacement of the crest discs (+x = land side)",
    "H_m": "embankment height", "crest_settlement_over_H": "crest settlement / H",
    "table4_fs_du_class": "the Fs(Δu) range the settlement implies (Table 4)", "table4_rule": "rule used",
    "table4_fs_kh_class": "the Fs(kh) range the settlement implies (Table 4)",
    "slip_method": "circular-slip method of the end-of-run slip search", "slip_kh": "seismic coefficient of Fs(kh)",
    "slip_fs_kh": "circular slip Fs with the seismic coefficient (critical circle through the crest)",
    "slip_fs_du": "circular slip Fs with Δu = U/σ_ini of this run × σ'v at the slice bases",
    "slip_fs_du_FL": "circular slip Fs with Δu from F_L (L_u = F_L^-7)",
    "table4_settlement_from_fs_kh_over_H": "settlement class Fs(kh) predicts (×H)",
    "table4_settlement_from_fs_du_over_H": "settlement class Fs(Δu) of this run predicts (×H)",
    "table4_settlement_from_fs_du_FL_over_H": "settlement class Fs(Δu) from F_L predicts (×H)",
    "slip_wall_time_s": "wall time of the end-of-run slip search",
    "pile_top_dx_m": "pile-head horizontal displacement", "pile_sigma_max_Pa": "largest pile bending stress",
    "u_ratio_max": "largest U/σ_ini of a disc", "ru_ge_0p8_area": "area with U/σ_ini ≥ 0.8",
    "liquefied_ge_0p95": "area or fraction with U/σ_ini ≥ 0.95",
    "kinetic_energy_J_per_m": "kinetic energy at the end",
    "ground_file": "the ground-calibration file the materials run on (null: none)",
    "ground_file_sha256": "SHA-256 of the ground-calibration file",
    "wall_time_s": "wall time of the run", "threads": "OpenMP threads", "threads_used": "threads that stepped the model", "peak_rss_bytes": "peak resident memory",
}
SUFFIX_UNITS = [
    ("_m_per_s2", "m/s²"), ("_m_per_s", "m/s"), ("_J_per_m", "J/m"), ("_N_per_m", "N/m"), ("_Pa", "Pa"),
    ("_bytes", "bytes"), ("_m2", "m²"), ("_s", "s"), ("_m", "m"), ("_deg", "deg"), ("_Hz", "Hz"),
]


def unit_of(key, value):
    for suf, u in SUFFIX_UNITS:
        if key.endswith(suf):
            return u
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        if key in ("discs", "contacts", "threads", "threads_used", "rough_base_discs"):
            return "count"
        return "–"
    return ""


def fmt_value(v):
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return f"{v:.9g}"
    return str(v).replace("|", "\\|")


def shared_root():
    """The shared data folder as ryudo finds it (io/paths.cpp): $RYUDO_SHARED, else the folder `shared` beside
    the checkout, else the checkout's own copy `shared/` (None when none exists)."""
    env = os.environ.get("RYUDO_SHARED")
    if env:
        return pathlib.Path(env)
    repo = pathlib.Path(__file__).resolve().parent.parent
    for cand in (repo.parent / "shared", repo / "shared"):
        if (cand / "data").is_dir():
            return cand
    return None


def resolve_shared(path):
    root = shared_root()
    if root is None:
        return pathlib.Path(path)
    for pre in ("${RYUDO_SHARED}/", "shared:"):
        if path.startswith(pre):
            return pathlib.Path(root) / path[len(pre):]
    return pathlib.Path(path)


def provenance_lines(summary, case, out):
    lines = []
    mo = case.get("motion", {})
    kind = mo.get("kind", "sine" if mo else None)
    for k in ("motion", "motion_file", "motion_window_start_s", "motion_scale", "motion_polarity",
              "motion_stand_in", "base_pga_m_per_s2", "shake_duration_s"):
        if k in summary:
            lines.append(f"- `{k}` = {fmt_value(summary[k])}")
    if kind == "file":
        for k in ("file", "format", "units", "window_s", "window_start_s", "scale_to_pga_m_per_s2", "scale",
                  "polarity", "baseline", "stand_in", "stand_in_for"):
            if k in mo:
                lines.append(f"- case `motion.{k}` = {fmt_value(mo[k])}")
        f = resolve_shared(str(mo.get("file", "")))
        prov = f.parent / "PROVENANCE.md"
        if prov.exists():
            text = prov.read_text().strip()
            para = [ln for ln in text.splitlines() if f.name in ln or ln.startswith("Source")]
            lines.append(f"- source record: `{f}`; from its PROVENANCE.md:")
            for ln in para[:3]:
                lines.append(f"  > {ln.strip()}")
        if mo.get("stand_in") or summary.get("motion_stand_in"):
            lines.append(f"- **stand-in record**: it stands in for {mo.get('stand_in_for') or 'the paper’s record'}; "
                         "the results are not a reproduction of the paper’s input.")
    elif kind == "sine":
        lines.append(f"- sine: amplitude {fmt_value(mo.get('amplitude_m_per_s2', 1.0))} m/s², "
                     f"frequency {fmt_value(mo.get('frequency_Hz', 1.0))} Hz, polarity {fmt_value(mo.get('polarity', 1))}")
    if not lines:
        lines.append("- no motion information in summary.json or resolved.toml")
    return lines


def slip_lines(summary, centre_mean):
    """The circular-slip safety factors of the run's summary beside its DEM crest settlement (Table 4)."""
    if "slip_fs_kh" not in summary and "slip_skipped" not in summary and "slip_error" not in summary:
        return []
    L = ["## Circular slip beside the DEM (Table 4)", ""]
    if "slip_skipped" in summary or "slip_error" in summary:
        L += [f"Not computed: {summary.get('slip_skipped') or summary.get('slip_error')}.", ""]
        return L
    H = summary.get("H_m")
    method = summary.get("slip_method", "?")
    L.append(f"`ryudo run` ran the circular-slip search on the case's section at the end of the run ({method}, "
             f"circles whose slip mass reaches under the crest centre x = {fmt_value(summary.get('slip_through_x_m'))} m, "
             f"minimum slip depth {fmt_value(summary.get('slip_min_depth_m'))} m; docs/slip.md).")
    if summary.get("slip_structures"):
        L += ["", f"Countermeasures in the slip search: {summary['slip_structures']}."]
    L += ["", "| quantity | value | critical circle (x_c, y_c, R) m, sliding | slip surface cuts | Table 4 |",
          "|---|---|---|---|---|"]

    def circle(p):
        if summary.get(p) is None:
            return "none (no circle slides)"
        side = "river" if "river" in str(summary.get(p + "_direction", "")) else "land"
        return (f"({summary.get(p + '_xc_m', math.nan):.1f}, {summary.get(p + '_yc_m', math.nan):.1f}, "
                f"{summary.get(p + '_R_m', math.nan):.1f}), toward the {side}")

    def expected(key):
        v = summary.get(key)
        if v is None:
            return "–"
        return f"expected settlement {v:g}H" + (f" = {v * H:.2f} m" if H else "")

    rows = [(f"Fs(k_h = {fmt_value(summary.get('slip_kh'))})", "slip_fs_kh", "table4_settlement_from_fs_kh_over_H"),
            ("Fs(Δu), Δu = U/σ_ini of this run × σ'_v", "slip_fs_du", "table4_settlement_from_fs_du_over_H"),
            ("Fs(Δu), Δu from F_L (L_u = F_L^−7, k_h = 0.18)", "slip_fs_du_FL", "table4_settlement_from_fs_du_FL_over_H")]
    for lab, key, cls in rows:
        if key not in summary:
            continue
        v = summary[key]
        cuts = summary.get(key + "_cuts") or "–"
        unc = summary.get(key + "_crosses_uncounted")
        if unc and unc != "none":
            cuts += f"; crosses, not counted: {unc}"
        L.append(f"| {lab} | {'inf' if v is None else f'{v:.3f}'} | {circle(key)} | {cuts} | {expected(cls)} |")
    sm = summary.get("crest_settlement_m")
    if sm is not None:
        sh = summary.get("crest_settlement_over_H")
        L.append(f"| DEM crest settlement, maximum over the crest discs | {sm:.3f} m"
                 + (f" = {sh:.3f}H" if sh is not None else "") + " | | | "
                 + f"implies Fs(Δu): {summary.get('table4_fs_du_class', '–')}; Fs(kh): {summary.get('table4_fs_kh_class', '–')} |")
    if centre_mean is not None:
        L.append(f"| DEM crest settlement, 2 m crest-centre mean | {centre_mean:.3f} m"
                 + (f" = {centre_mean / H:.3f}H" if H else "") + " | | | (information; Table 4 uses the maximum) |")
    if summary.get("table4_rule"):
        L += ["", f"Rule (settlement → Fs class): {summary['table4_rule']}"]
    L.append("")
    return L


def ground_lines(summary):
    """What ground the run stood on (summary.json ground_file, ground_file_sha256, ground_calibrated.<material>)."""
    cal = {k[len("ground_calibrated."):]: v for k, v in summary.items() if k.startswith("ground_calibrated.")}
    if not cal and "ground_file" not in summary:
        return ["**Ground: not recorded** (summary.json has no ground_* keys: a run of an earlier ryudo)."]
    un = [m for m, v in cal.items() if not v]
    f = summary.get("ground_file")
    if not f:
        return ["**Ground: uncalibrated.** The case names no ground-calibration file (`ground.file`): every material "
                f"runs on the case's contact parameters ({', '.join(cal)})."]
    line = (f"**Ground:** `{f}` (sha256 `{summary.get('ground_file_sha256', '?')}`): {len(cal) - len(un)} of {len(cal)} "
            "material(s) calibrated for the radius they run at")
    line += f"; **not calibrated: {', '.join(un)}** (run.log says why)." if un else "."
    return [line]


def write_report(out, summary, case, derived, figures, notes, centre_mean=None):
    L = [f"# Report: {summary.get('case', out.name)}", ""]
    L.append(f"Run folder `{out}`; ryudo {summary.get('version', '?')}. Generated by `tools/report.py`; "
             "every figure below is computed from the run's files (definitions: docs/report.md).")
    L.append("")
    L += ground_lines(summary) + [""]
    if notes:
        for n in notes:
            L.append(f"> {n}")
        L.append("")
    L += ["## Summary (summary.json)", "", "| key | value | unit | meaning |", "|---|---|---|---|"]
    for k, v in summary.items():
        L.append(f"| `{k}` | {fmt_value(v)} | {unit_of(k, v)} | {KNOWN.get(k, '')} |")
    L.append("")
    L += ["## Derived from the last snapshot", "", "| quantity | value | unit | definition |", "|---|---|---|---|"]
    for name, val, unit, defn in derived:
        L.append(f"| {name} | {fmt_value(val)} | {unit} | {defn} |")
    L.append("")
    L += slip_lines(summary, centre_mean)
    L += ["## Motion provenance", ""] + provenance_lines(summary, case, out) + [""]
    L += ["## Figures", ""]
    for f, cap in figures:
        L.append(f"- [{cap}](png/{f})")
    L.append("")
    for f, cap in figures:
        L += [f"![{cap}](png/{f})", ""]
    text = "\n".join(L)
    tmp = out / ".report.md.tmp"
    tmp.write_text(text)
    os.replace(tmp, out / "report.md")


def save_atomic(fig_fn, path, *args):
    tmp = path.with_name("." + path.stem + ".tmp.png")
    fig_fn(*args, tmp)
    os.replace(tmp, path)


# ---------------------------------------------------------------------------------------------------- main
def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print("usage: report.py OUT_DIR   (a run folder OUT/<name>/ of `ryudo run`)", file=sys.stderr)
        return 2 if len(argv) != 2 else 0
    out = pathlib.Path(argv[1])
    try:
        if not out.is_dir():
            raise RunFolderError(f"{out}: not a folder (expected a run folder OUT/<name>/ of `ryudo run`)")
        summary = read_summary(out)
        case = read_resolved(out)
        hist = read_history(out)
        series = read_pvd(out)
        t_last, f_last = series[-1]
        s = Snapshot(f_last)
    except RunFolderError as e:
        print(f"report: {e}", file=sys.stderr)
        return 2

    png = out / "png"
    png.mkdir(exist_ok=True)
    notes = []
    window = None
    if "outputs" in case and "crest" in case["outputs"]:
        window = [float(v) for v in case["outputs"]["crest"]]
    # shaking time of the last snapshot: the PVD stores physical time; history holds shaking time
    m = shake_rows(hist)
    t_shake_end = float(hist["time_s"][m][-1]) if m is not None else 0.0

    derived = []
    centre_series = []
    if window is not None:
        crest, centre = crest_sets(s, window)
        if crest is not None and crest.any():
            derived.append(("crest settlement, maximum", float(np.max(-s.dy[crest])), "m",
                            f"max over {int(crest.sum())} crest discs (top 2R of x ∈ [{window[0]:g}, {window[1]:g}] m)"))
            derived.append(("crest settlement, mean over the window", float(np.mean(-s.dy[crest])), "m",
                            "mean over the same discs"))
            if centre.any():
                derived.append(("crest settlement, 2 m centre mean", float(np.mean(-s.dy[centre])), "m",
                                f"mean over {int(centre.sum())} crest discs within 1 m of x = "
                                f"{0.5 * (window[0] + window[1]):g} m"))
            derived.append(("crest horizontal displacement", float(np.mean(s.dx[crest])), "m",
                            "mean dx of the crest discs (+x = land side)"))
            if "crest_settlement_m" in summary and summary["crest_settlement_m"] is not None:
                diff = abs(float(np.max(-s.dy[crest])) - float(summary["crest_settlement_m"]))
                if diff > 1e-6 * max(1.0, abs(float(summary["crest_settlement_m"]))):
                    notes.append(f"the crest maximum from the last snapshot differs from summary.json by {diff:.3g} m "
                                 "(the snapshot and the summary are not from the same instant)")
    # centre mean and toe dx at every shaking snapshot (displacements are zero before shaking)
    toe_series = {"river": [], "land": []}
    t0 = series[-1][0] - t_shake_end
    for t, f in series:
        if t < t0 - 1e-9:
            continue
        try:
            sn = s if f == f_last else Snapshot(f)
        except RunFolderError:
            continue
        if window is not None:
            cr, ce = crest_sets(sn, window)
            if ce is not None and ce.any():
                centre_series.append((t - t0, float(np.mean(-sn.dy[ce]))))
        for side, v in (toes(sn, case) or {}).items():
            toe_series[side].append((t - t0, v[1]))
    tz = toes(s, case)
    if tz:
        for side, (xt, dx, sv, n) in tz.items():
            derived.append((f"{side}-side toe horizontal displacement", dx, "m",
                            f"mean dx of {n} surface discs within 1 m of x = {xt:.2f} m (+x = land side)"))
            derived.append((f"{side}-side toe settlement", sv, "m", "mean downward displacement of the same discs"))
    af = area_fractions(s, case, window)
    if af:
        for name, (a, b, frac, n) in af.items():
            derived.append((f"area fraction U/σ_ini ≥ 0.8 under the {name}", frac, "–",
                            f"{n} discs below the water table with x ∈ [{a:.2f}, {b:.2f}] m"
                            + (" in the iwan_sand layers" if any(
                                isinstance(v, dict) and v.get("law") == "iwan_sand"
                                for v in case.get("materials", {}).values()) else "")))
    derived.append(("largest U/σ_ini of a disc", float(np.max(s.u)) if s.n else 0.0, "–", "last snapshot"))
    if s.n and float(np.max(np.abs(s.u))) == 0.0:
        notes.append("U/σ_ini is zero everywhere: the contact law of this run has no pore pressure (e.g. the "
                     "linear law), so the U/σ_ini map shows one class.")
    if summary.get("motion_stand_in") or case.get("motion", {}).get("stand_in"):
        notes.append("The input motion is a stand-in record (see Motion provenance).")

    figures = [("deformed_u_ratio.png", "Deformed section, U/σ_ini in the classes 0.2/0.4/0.6/0.8"),
               ("displacement.png", "Displacement magnitude since the end of settling"),
               ("crest_settlement.png", "Crest settlement history"),
               ("horizontal_displacement.png", "Horizontal displacement of the crest and the toes"),
               ("base_motion.png", "Base motion: acceleration, velocity, displacement"),
               ("base_spectrum.png", "Base motion: 5 % pseudo-acceleration spectrum"),
               ("u_ratio_history.png", "U/σ_ini history (maximum and mean over discs)")]
    save_atomic(fig_u_ratio, png / figures[0][0], s, case, t_shake_end)
    save_atomic(fig_displacement, png / figures[1][0], s, case, t_shake_end)
    save_atomic(fig_crest, png / figures[2][0], hist, centre_series, summary)
    save_atomic(fig_horizontal, png / figures[3][0], hist, toe_series)
    save_atomic(fig_base_motion, png / figures[4][0], hist)
    spec = base_spectrum(hist)
    if spec is not None:
        k = int(np.argmax(spec[2]))
        derived.append(("base PSA (5 %), maximum", float(spec[2][k]), "m/s²", f"at T = {spec[1][k]:.3g} s"))
    save_atomic(fig_spectrum, png / figures[5][0], spec)
    save_atomic(fig_u_history, png / figures[6][0], hist)
    centre_mean = next((v for n, v, _, _ in derived if n == "crest settlement, 2 m centre mean"), None)
    write_report(out, summary, case, derived, figures, notes, centre_mean)
    print(f"report: {out / 'report.md'} and {len(figures)} figures in {png}")
    print(ground_lines(summary)[0].replace("**", "").replace("`", ""))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
