#!/usr/bin/env python3
"""Response-spectrum figure from `ryudo spectrum` CSVs (PSA = omega^2 S_d against period, log axis).

Usage:
  fig_spectra.py --out fig.png A.csv [B.csv ...] [--labels "A,B"] [--title TEXT] [--sa-abs] [--gal]
  fig_spectra.py --fig22 --ryudo build/ryudo --out out/spectra/fig22_inputs.png
      processes the two dike-case inputs (Yodo-gawa stand-in: eqsig test motion, 25 s window of
      maximum Arias intensity, scaled to 138 gal; Kobe stand-in: NIS090, 25 s, scaled to 717 gal),
      writes their motion, provenance and spectrum files beside the PNG, and overlays the spectra
      (cf. the paper's Figure 22).

Each CSV has '#' comment lines (a '# label = ...' line names the curve) and the columns
period_s,psa_m_per_s2,psa_g,sd_m,sv_m_per_s,sa_abs_m_per_s2. --sa-abs adds the peak absolute
acceleration dashed (it is not PSA). --gal plots in gal (cm/s^2) instead of g.
"""
import argparse
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_spectrum(path):
    meta, header, rows = {}, None, []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            if line.startswith("#"):
                if "=" in line:
                    k, v = line[1:].split("=", 1)
                    meta[k.strip()] = v.strip()
                continue
            if header is None:
                header = line.split(",")
                continue
            rows.append([float(x) for x in line.split(",")])
    if header is None or not rows:
        sys.exit(f"fig_spectra: {path}: no spectrum rows")
    need = ["period_s", "psa_m_per_s2", "sa_abs_m_per_s2"]
    for n in need:
        if n not in header:
            sys.exit(f"fig_spectra: {path}: header has no column {n}; expected {','.join(need)}")
    a = np.array(rows)
    col = {n: a[:, header.index(n)] for n in header}
    return meta, col


def shared_root():
    """The shared data folder, found as ryudo finds it (io/paths.cpp): $RYUDO_SHARED, else the folder `shared`
    beside the checkout, else the checkout's own copy `shared/`."""
    env = os.environ.get("RYUDO_SHARED")
    if env:
        if not os.path.isdir(env):
            sys.exit(f"fig_spectra: RYUDO_SHARED = {env!r} is not a folder; expected the shared data folder")
        return env
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    for cand in (os.path.join(repo, "..", "shared"), os.path.join(repo, "shared")):
        if os.path.isdir(os.path.join(cand, "data")):
            return os.path.normpath(cand)
    sys.exit("fig_spectra: the shared data folder was not found (RYUDO_SHARED is unset, no 'shared' folder beside "
             f"the checkout {repo} and no copy in its shared/); set RYUDO_SHARED=/path/to/shared")


def fig22(ryudo, out_png):
    shared = shared_root()
    gm = os.path.join(shared, "data", "ground_motions")
    outdir = os.path.dirname(os.path.abspath(out_png))
    os.makedirs(outdir, exist_ok=True)
    inputs = [
        ("yodo", os.path.join(gm, "eqsig_test_motion", "test_motion_dt0p01.txt"), ["--units", "m/s2"], "138",
         "Yodo-gawa GL-30 m input (paper: 25 s, max -138 gal)", "Yodo-gawa stand-in: eqsig test motion, 138 gal"),
        ("kobe", os.path.join(gm, "kobe_1995", "NIS090.AT2"), [], "717",
         "Kobe Port Island GL-83 m (paper: about 717 gal)", "Kobe stand-in: NIS090, 717 gal"),
    ]
    csvs, labels = [], []
    for key, path, extra, gal, stand_in, label in inputs:
        motion = os.path.join(outdir, f"{key}_input.csv")
        spec = os.path.join(outdir, f"{key}_spectrum.csv")
        subprocess.run([ryudo, "motion", "process", path, *extra, "--scale-to-pga-gal", gal, "--stand-in-for", stand_in,
                        "-o", motion, "--json", os.path.join(outdir, f"{key}_input.json")], check=True)
        subprocess.run([ryudo, "spectrum", motion, "--label", label, "-o", spec], check=True)
        csvs.append(spec)
        labels.append(label)
    return csvs, labels


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv", nargs="*")
    ap.add_argument("--fig22", action="store_true")
    ap.add_argument("--ryudo", default="ryudo")
    ap.add_argument("--out", required=True)
    ap.add_argument("--labels", default="")
    ap.add_argument("--title", default="")
    ap.add_argument("--sa-abs", action="store_true")
    ap.add_argument("--gal", action="store_true")
    args = ap.parse_args()
    labels = [s for s in args.labels.split(",")] if args.labels else []
    if args.fig22:
        args.csv, labels = fig22(args.ryudo, args.out)
        args.gal = True
        args.title = args.title or "Dike-case inputs (stand-ins; cf. paper Fig. 22), 5 % damping"
    if not args.csv:
        ap.error("no spectrum CSV given (or use --fig22)")
    g = 9.80665
    factor, unit = (100.0, "gal (cm/s$^2$)") if args.gal else (1.0 / g, "g")
    fig, ax = plt.subplots(figsize=(7, 4.5))
    damping = set()
    for i, path in enumerate(args.csv):
        meta, c = read_spectrum(path)
        label = labels[i] if i < len(labels) and labels[i] else meta.get("label", path)
        damping.add(meta.get("damping", "?"))
        (line,) = ax.semilogx(c["period_s"], c["psa_m_per_s2"] * factor, lw=1.6, label=f"{label} PSA")
        if args.sa_abs:
            ax.semilogx(c["period_s"], c["sa_abs_m_per_s2"] * factor, "--", lw=1.0, color=line.get_color(),
                        label=f"{label} max|a_abs|")
    ax.set_xlabel("period T (s)")
    ax.set_ylabel(f"pseudo-spectral acceleration ({unit})")
    d = ", ".join(f"{float(x) * 100:g} %" if x != "?" else x for x in sorted(damping))
    ax.set_title(args.title or f"response spectra, damping {d}", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=130)


if __name__ == "__main__":
    main()
