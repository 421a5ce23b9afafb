#!/usr/bin/env python3
"""Figures of a `ryudo element --dem` run (the DEM cyclic simple shear test, cases/cyclic_simple_shear).

    /usr/bin/python3 tools/fig_element_dem.py out/element/dem_cyclic_simple_shear [--out DIR]

Reads dem_monotonic_R*.csv and dem_cyclic_R*_csr*.csv from the run folder (columns t_s, gamma,
tau_Pa, sigma_v_Pa, ru, height_m, half_cycle) and writes PNGs (default: <run>/png/):
  monotonic.png            τ against γ of the drained monotonic tests, one line per radius (Figure 8)
  loops_R<R>_csr<X>.png    τ against γ of a cyclic test (the stress path)
  ru_vs_N.png              U/σ_ini against the number of cycles N, every radius and CSR (Figure 10)
  sigma_eff_vs_N.png       σ'/σ_ini = 1 − U/σ_ini against N
"""
import argparse
import csv
import glob
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path}: no data rows; expected the CSV written by ryudo element --dem")
    for key in ("gamma", "tau_Pa", "ru", "half_cycle"):
        if key not in rows[0]:
            raise SystemExit(f"{path}: column {key} missing; expected t_s,gamma,tau_Pa,sigma_v_Pa,ru,height_m,half_cycle")
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def cycles(h):
    """Cycles for every row: completed half cycles/2 plus the fraction of the current half cycle (by row)."""
    half = h["half_cycle"].astype(int)
    n = np.zeros(len(half))
    start = 0
    for i in range(1, len(half) + 1):
        if i == len(half) or half[i] != half[start]:
            k = i - start
            n[start:i] = (half[start] + np.arange(k) / max(k, 1)) / 2.0
            start = i
    return n


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", help="the run folder (out/element/<run>)")
    ap.add_argument("--out", help="folder for the PNGs (default <run>/png)")
    a = ap.parse_args()
    if not os.path.isdir(a.run):
        sys.exit(f"{a.run}: not a folder; expected out/element/<run> of ryudo element --dem")
    out = a.out or os.path.join(a.run, "png")
    os.makedirs(out, exist_ok=True)
    mono = sorted(glob.glob(os.path.join(a.run, "dem_monotonic_R*.csv")))
    cyc = sorted(glob.glob(os.path.join(a.run, "dem_cyclic_R*_csr*.csv")))
    if not mono and not cyc:
        sys.exit(f"{a.run}: no dem_monotonic_R*.csv or dem_cyclic_R*_csr*.csv")
    written = []
    if mono:
        fig, ax = plt.subplots(figsize=(6, 4))
        for p in mono:
            d = read_csv(p)
            r = re.search(r"R([0-9.]+)\.csv$", p).group(1)
            ax.plot(100 * d["gamma"], d["tau_Pa"] / 1e3, label=f"R = {float(r) * 100:g} cm")
        ax.set_xlabel("γ [%]")
        ax.set_ylabel("τ [kPa]")
        ax.set_title("drained monotonic simple shear")
        ax.grid(alpha=0.3)
        ax.legend()
        fig.tight_layout()
        written.append(os.path.join(out, "monotonic.png"))
        fig.savefig(written[-1], dpi=120)
        plt.close(fig)
    if cyc:
        f1, a1 = plt.subplots(figsize=(6, 4))
        f2, a2 = plt.subplots(figsize=(6, 4))
        for p in cyc:
            d = read_csv(p)
            m = re.search(r"R([0-9.]+)_csr([0-9.]+)\.csv$", p)
            lab = f"R = {float(m.group(1)) * 100:g} cm, CSR {float(m.group(2)):g}"
            fig, ax = plt.subplots(figsize=(6, 4))
            ax.plot(100 * d["gamma"], d["tau_Pa"] / 1e3, lw=0.8)
            ax.set_xlabel("γ [%]")
            ax.set_ylabel("τ [kPa]")
            ax.set_title(lab)
            ax.grid(alpha=0.3)
            fig.tight_layout()
            written.append(os.path.join(out, f"loops_R{m.group(1)}_csr{m.group(2)}.png"))
            fig.savefig(written[-1], dpi=120)
            plt.close(fig)
            n = cycles(d)
            a1.plot(n, d["ru"], label=lab)
            a2.plot(n, 1.0 - d["ru"], label=lab)
        for ax, yl, name in ((a1, "U/σ_ini", "ru_vs_N.png"), (a2, "σ'/σ_ini", "sigma_eff_vs_N.png")):
            ax.set_xlabel("N [cycles]")
            ax.set_ylabel(yl)
            ax.set_ylim(0, 1.05)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
        for fig, name in ((f1, "ru_vs_N.png"), (f2, "sigma_eff_vs_N.png")):
            fig.tight_layout()
            written.append(os.path.join(out, name))
            fig.savefig(written[-1], dpi=120)
            plt.close(fig)
    for w in written:
        print(w)


if __name__ == "__main__":
    main()
