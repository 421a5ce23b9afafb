#!/usr/bin/env python3
"""Figures of a `ryudo element` run (0-D cyclic simple shear, theory.md §2.6).

    /usr/bin/python3 tools/fig_element.py out/element/table2 [--out DIR]

Reads summary.csv, history_csr*.csv (every accepted step) and/or strain.csv from the run folder and
writes PNGs (default: <run>/png/):
  loops_csr<X>.png     r·T (specimen shear stress) against γ, the cyclic loops
  ru_vs_N.png          u/σ_ini against the number of cycles N, all CSRs
  sigma_eff_vs_N.png   σ'/σ_ini = 1 − u/σ_ini against N
  strain_path.png      T against γ for a strain-controlled run
"""
import argparse
import csv
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path}: no data rows; expected the CSV written by ryudo element")
    return {k: np.array([float(r[k]) if r[k] != "" else np.nan for r in rows]) for k in rows[0]}


def cycles(h):
    """Number of cycles for every row: (completed half cycles + fraction of the current one)/2."""
    half = h["half_cycle"].astype(int)
    n = np.zeros(len(half))
    start = 0
    for i in range(1, len(half) + 1):
        if i == len(half) or half[i] != half[start]:
            m = i - start
            n[start:i] = (half[start] + (np.arange(m) + 1) / max(m, 1)) / 2.0
            start = i
    return n


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", help="folder written by ryudo element (out/element/<run>)")
    ap.add_argument("--out", help="folder for the PNGs (default <run>/png)")
    a = ap.parse_args()
    if not os.path.isdir(a.run):
        sys.exit(f"{a.run}: not a folder; expected out/element/<run> from ryudo element")
    out = a.out or os.path.join(a.run, "png")
    os.makedirs(out, exist_ok=True)
    written = []

    hist = sorted(glob.glob(os.path.join(a.run, "history_csr*.csv")))
    if hist:
        fig_ru, ax_ru = plt.subplots(figsize=(6, 4))
        fig_se, ax_se = plt.subplots(figsize=(6, 4))
        for path in hist:
            csr = os.path.basename(path)[len("history_csr"):-len(".csv")]
            h = read_csv(path)
            n = cycles(h)
            ax_ru.plot(n, h["ru"], lw=1, label=f"CSR {csr}")
            ax_se.plot(n, 1.0 - h["ru"], lw=1, label=f"CSR {csr}")
            fig, ax = plt.subplots(figsize=(5, 4))
            ax.plot(h["gamma"] * 100, h["rT_Pa"] / 1e3, lw=0.6)
            ax.set_xlabel("shear strain γ (%)")
            ax.set_ylabel("shear stress r·T (kPa)")
            ax.set_title(f"0-D element, CSR {csr}")
            ax.grid(alpha=0.3)
            p = os.path.join(out, f"loops_csr{csr}.png")
            fig.tight_layout()
            fig.savefig(p, dpi=120)
            plt.close(fig)
            written.append(p)
        for ax, name, lab in ((ax_ru, "ru_vs_N.png", "u/σ_ini"), (ax_se, "sigma_eff_vs_N.png", "σ'/σ_ini")):
            ax.set_xlabel("number of cycles N")
            ax.set_ylabel(lab)
            ax.set_ylim(0, 1.02)
            ax.grid(alpha=0.3)
            ax.legend()
        ax_ru.axhline(0.95, color="k", lw=0.5, ls="--")
        for fig, name in ((fig_ru, "ru_vs_N.png"), (fig_se, "sigma_eff_vs_N.png")):
            p = os.path.join(out, name)
            fig.tight_layout()
            fig.savefig(p, dpi=120)
            plt.close(fig)
            written.append(p)

    strain = os.path.join(a.run, "strain.csv")
    if os.path.exists(strain):
        s = read_csv(strain)
        fig, ax = plt.subplots(figsize=(5, 4))
        ax.plot(s["gamma"] * 100, s["T_Pa"] / 1e3, lw=0.8)
        ax.set_xlabel("shear strain γ (%)")
        ax.set_ylabel("Iwan stress T (kPa)")
        ax.grid(alpha=0.3)
        p = os.path.join(out, "strain_path.png")
        fig.tight_layout()
        fig.savefig(p, dpi=120)
        plt.close(fig)
        written.append(p)

    if not written:
        sys.exit(f"{a.run}: no history_csr*.csv or strain.csv; run ryudo element without --no-history")
    summary = os.path.join(a.run, "summary.csv")
    if os.path.exists(summary):
        with open(summary, newline="") as f:
            for r in csv.DictReader(f):
                print(f"CSR {float(r['csr']):.3f}: N_L = {r['N_L'] or '-'} ({r['criterion'] or 'not liquefied'})")
    for p in written:
        print(p)


if __name__ == "__main__":
    main()
