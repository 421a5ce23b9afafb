#!/usr/bin/env python3
"""Single-pile comparison with Chang (Figure-17-like): the five cases' moment and deflection profiles
(pile_0.csv, last output time) against Chang's long free-headed pile with (a) k_h from the Japan Road
Association formula (E0 = 100 MN/m^2, alpha = 1, B = D = 0.30 m) and (b) the k_h that fits the DEM head
deflection. Prints the table of M_max, its depth and the head deflection with relative differences.

usage: tools/fig_pile.py OUT_ROOT [figure.png]   (OUT_ROOT holds single_pile_case1..5/)
"""
import csv, math, sys, os

EI = 2.06e11 * 1.49e-4   # N m^2 per m (Table 5)
H = 1.0e5                # N per m
B = 0.30                 # m (2R of the pile discs)


def jra_kh(E0=1.0e8, alpha=1.0, D=0.30):
    kh0 = alpha * E0 / 0.3
    kh = kh0
    for _ in range(200):
        beta = (kh * B / (4 * EI)) ** 0.25
        BH = math.sqrt(D / beta)
        new = kh0 * (BH / 0.3) ** -0.75
        if abs(new - kh) < 1e-12 * kh:
            break
        kh = new
    return kh


def chang(kh):
    beta = (kh * B / (4 * EI)) ** 0.25
    y0 = H / (2 * EI * beta ** 3)
    xm = math.pi / (4 * beta)
    Mm = H / beta * math.exp(-beta * xm) * math.sin(beta * xm)
    return beta, y0, Mm, xm


def kh_from_y0(y0):
    beta = (H / (2 * EI * y0)) ** (1 / 3)
    return 4 * EI * beta ** 4 / B


def read_last(path):
    rows = list(csv.DictReader(open(path)))
    t = rows[-1]["time_s"]
    rows = [r for r in rows if r["time_s"] == t]
    return [float(r["depth_m"]) for r in rows], [float(r["w_m"]) for r in rows], [float(r["M_Nm_per_m"]) for r in rows]


def main():
    root = sys.argv[1]
    fig = sys.argv[2] if len(sys.argv) > 2 else None
    kh_a = jra_kh()
    ba, y0a, Ma, xa = chang(kh_a)
    print(f"Chang (a) JRA: k_h = {kh_a:.4g} N/m^3, beta = {ba:.4g} 1/m, y0 = {y0a:.4g} m, M_max = {Ma:.4g} N m/m at {xa:.3f} m")
    print("case | y0 DEM (m) | M_max DEM (N m/m) | depth (m) | y0 vs (a) | M_max vs (a) | depth vs (a) | k_h fit (N/m^3) | M_max vs (b) | depth vs (b)")
    data = {}
    for c in range(1, 6):
        p = os.path.join(root, f"single_pile_case{c}", "pile_0.csv")
        if not os.path.exists(p):
            print(f"case{c} | (no run)")
            continue
        d, w, M = read_last(p)
        k = max(range(len(M)), key=lambda i: abs(M[i]))
        y0, Mm, xm = w[0], M[k], d[k]
        khb = kh_from_y0(y0)
        bb, _, Mb, xb = chang(khb)
        rel = lambda a, b: (a - b) / b
        print(f"case{c} | {y0:.4g} | {Mm:.4g} | {xm:.3f} | {rel(y0, y0a):+.3f} | {rel(Mm, Ma):+.3f} | {rel(xm, xa):+.3f} | "
              f"{khb:.4g} | {rel(Mm, Mb):+.3f} | {rel(xm, xb):+.3f}")
        data[c] = (d, w, M, khb)
    if fig and data:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import numpy as np
        f, ax = plt.subplots(1, 2, figsize=(9, 6), sharey=True)
        x = np.linspace(0, 10, 400)
        for c, (d, w, M, khb) in data.items():
            ax[0].plot(M, d, marker=".", label=f"Case {c}")
            ax[1].plot(w, d, marker=".", label=f"Case {c}")
        for kh, ls, lab in ((kh_a, "k--", "Chang, JRA k_h"),):
            be = (kh * B / (4 * EI)) ** 0.25
            ax[0].plot(H / be * np.exp(-be * x) * np.sin(be * x), x, ls, label=lab)
            ax[1].plot(H / (2 * EI * be ** 3) * np.exp(-be * x) * np.cos(be * x), x, ls, label=lab)
        ax[0].set_xlabel("M (N m/m)"); ax[1].set_xlabel("y (m)"); ax[0].set_ylabel("depth (m)")
        ax[0].invert_yaxis(); ax[0].legend(fontsize=8); ax[0].grid(True); ax[1].grid(True)
        f.suptitle("Single pile, F = 1e5 N/m: DEM-beam (ryudo) and Chang")
        f.savefig(fig, dpi=120)
        print("figure:", fig)


if __name__ == "__main__":
    main()
