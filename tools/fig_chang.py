#!/usr/bin/env python3
"""Figure like the paper's Figure 17: bending moment and deflection along depth, beam FE vs Chang.

Reads the depth profiles that `ryudo verify chang` writes to
<out>/verification/chang/profile_*.csv (columns depth_m, w_fe_m, w_chang_m, M_fe_Nm, M_chang_Nm, ...)
and writes <out>/verification/chang/fig_chang.png (or the path given with --png).

    ryudo verify chang && /usr/bin/python3 tools/fig_chang.py [--out out] [--png fig.png]
"""
import argparse
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: data[:, i] for i, name in enumerate(header)}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.environ.get("RYUDO_OUT", "out"), help="ryudo output root")
    ap.add_argument("--png", default=None, help="figure path")
    a = ap.parse_args()
    folder = os.path.join(a.out, "verification", "chang")
    files = sorted(glob.glob(os.path.join(folder, "profile_*.csv")))
    if not files:
        sys.exit(f"fig_chang.py: no profile_*.csv in {folder}; run `ryudo verify chang` first")
    fig, (ax_m, ax_w) = plt.subplots(1, 2, figsize=(10, 6), sharey=True)
    for k, path in enumerate(files):
        p = load(path)
        label = os.path.basename(path)[len("profile_"):-4]
        c = f"C{k}"
        x = p["depth_m"]
        ax_m.plot(p["M_chang_Nm"] / 1e3, x, "-", color=c, lw=1.5, label=f"Chang {label}")
        ax_m.plot(p["M_fe_Nm"] / 1e3, x, "o", color=c, ms=2.5, mfc="none", label=f"FE {label}")
        ax_w.plot(p["w_chang_m"] * 1e3, x, "-", color=c, lw=1.5, label=f"Chang {label}")
        ax_w.plot(p["w_fe_m"] * 1e3, x, "o", color=c, ms=2.5, mfc="none", label=f"FE {label}")
    for ax in (ax_m, ax_w):
        ax.axvline(0, color="0.6", lw=0.8)
        ax.grid(True, lw=0.3)
    ax_m.invert_yaxis()
    ax_m.set_ylabel("depth x (m)")
    ax_m.set_xlabel("bending moment M = EI y'' (kN·m)")
    ax_w.set_xlabel("deflection y (mm)")
    ax_m.legend(fontsize=7)
    fig.suptitle("Table 5 pile, H = 100 kN at the head, k_h = 3.0e7 N/m³: beam FE vs Chang (GSL)")
    fig.tight_layout()
    png = a.png or os.path.join(folder, "fig_chang.png")
    tmp = png + ".tmp.png"
    fig.savefig(tmp, dpi=150)
    os.replace(tmp, png)
    print(f"fig_chang.py: wrote {png} from {len(files)} profile(s)")


if __name__ == "__main__":
    main()
