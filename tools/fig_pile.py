#!/usr/bin/env python3
"""Single-pile comparison with Chang (Figure-17-like): the five cases' moment and deflection profiles
(pile_0.csv, last output time) against Chang's long free-headed pile with (a) k_h from the Japan Road
Association formula (E0 = 100 MN/m^2, alpha = 1, B = D = 0.30 m) and (b) the k_h that fits the DEM head
deflection. Prints the table of M_max, its depth and the head deflection with relative differences.
As `ryudo verify pile-dem`: the load's response (last profile minus the seated first rows of
pile_0.csv) and Chang's pile with the head h = pile_ground_below_head_m (summary.json) above the
ground; here Chang is the long pile (closed forms of theory.md 4.2), the verifier uses the finite one.

With the packing seeds of the last `ryudo verify pile-dem` (OUT_ROOT/runs.csv lists its folders), each
seed's profile is drawn thin and the seed mean thick, and the table gets a "mean" row per case (the mean
over seeds of each seed's ratio to its own Chang; here at the nodes and with the long pile, so it differs
a little from the verifier's rows),
and each case gets its Chang (b) curve, dotted, for the seed means of the fitted k_h and h.

usage: tools/fig_pile.py OUT_ROOT [figure.png]   (OUT_ROOT holds single_pile_case1..5/)
"""
import csv, json, math, sys, os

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


def chang(kh, h=0.0):
    """long free-head pile, load H at height h: beta, head deflection, M_max, its depth"""
    beta = (kh * B / (4 * EI)) ** 0.25
    bh = beta * h
    y_head = H * ((1 + bh) ** 3 + 0.5) / (3 * EI * beta ** 3)
    a = math.atan(1 / (1 + 2 * bh))
    xm = a / beta
    Mm = H / (2 * beta) * math.sqrt((1 + 2 * bh) ** 2 + 1) * math.exp(-a)
    return beta, y_head, Mm, xm


def kh_from_y0(y0, h=0.0):
    lo, hi = math.log(1e3), math.log(1e11)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if chang(math.exp(mid), h)[1] > y0:
            lo = mid
        else:
            hi = mid
    return math.exp(0.5 * (lo + hi))


def read_last(path):
    """depth, w, M of the load's response: last profile minus the first (seated) one"""
    rows = list(csv.DictReader(open(path)))
    t0, t1 = rows[0]["time_s"], rows[-1]["time_s"]
    r0 = [r for r in rows if r["time_s"] == t0]
    r1 = [r for r in rows if r["time_s"] == t1]
    d = [float(r["depth_m"]) for r in r1]
    w = [float(a["w_m"]) - float(b["w_m"]) for a, b in zip(r1, r0)]
    M = [float(a["M_Nm_per_m"]) - float(b["M_Nm_per_m"]) for a, b in zip(r1, r0)]
    return d, w, M


def main():
    root = sys.argv[1]
    fig = sys.argv[2] if len(sys.argv) > 2 else None
    kh_a = jra_kh()
    ba, y0a, Ma, xa = chang(kh_a)
    print(f"Chang (a) JRA: k_h = {kh_a:.4g} N/m^3, beta = {ba:.4g} 1/m, y0 = {y0a:.4g} m, M_max = {Ma:.4g} N m/m at {xa:.3f} m (h = 0; "
          "each case's row uses its own h)")
    print("case | y0 DEM (m) | M_max DEM (N m/m) | depth (m) | y0 vs (a) | M_max vs (a) | depth vs (a) | k_h fit (N/m^3) | M_max vs (b) | depth vs (b)")
    data = {}
    rel = lambda a, b: (a - b) / b
    for c in range(1, 6):
        # the seeds of the last `ryudo verify pile-dem` (runs.csv: case,seed,folder), else the case's own run
        dirs = [os.path.join(root, f"single_pile_case{c}")]
        manifest = os.path.join(root, "runs.csv")
        if os.path.exists(manifest):
            listed = [os.path.join(root, r["folder"]) for r in csv.DictReader(open(manifest)) if r["case"] == str(c)]
            dirs = listed or dirs
        runs, ratios = [], []
        for i, dd in enumerate(dirs):
            p = os.path.join(dd, "pile_0.csv")
            if not os.path.exists(p):
                if i == 0:
                    print(f"case{c} | (no run)")
                continue
            d, w, M = read_last(p)
            sj = os.path.join(dd, "summary.json")
            h = json.load(open(sj)).get("pile_ground_below_head_m", 0.0) if os.path.exists(sj) else 0.0
            k = max(range(len(M)), key=lambda i: abs(M[i]))
            y0, Mm, xm = w[0], M[k], d[k]
            ba, y0a, Ma, xa = chang(kh_a, h)  # (a) with the case's head height too, as the verifier
            khb = kh_from_y0(y0, h)
            bb, _, Mb, xb = chang(khb, h)
            tag = "" if i == 0 else "/" + os.path.basename(dd).rsplit("_", 1)[-1]
            print(f"case{c}{tag} | {y0:.4g} | {Mm:.4g} | {xm:.3f} | {rel(y0, y0a):+.3f} | {rel(Mm, Ma):+.3f} | {rel(xm, xa):+.3f} | "
                  f"{khb:.4g} | {rel(Mm, Mb):+.3f} | {rel(xm, xb):+.3f}")
            runs.append((d, w, M, khb, h))
            ratios.append((rel(Mm, Mb), rel(xm, xb)))
        if not runs:
            continue
        if len(runs) > 1:
            n = len(ratios)
            print(f"case{c}/mean of {n} seeds (node values, long pile) | | | | | | | | {sum(r[0] for r in ratios) / n:+.3f} | {sum(r[1] for r in ratios) / n:+.3f}")
        data[c] = runs
    if fig and data:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import numpy as np
        f, ax = plt.subplots(1, 2, figsize=(9, 6), sharey=True)
        x = np.linspace(0, 10, 400)
        for c, runs in data.items():
            col = f"C{c - 1}"
            if len(runs) > 1:
                for d, w, M, _, _ in runs:
                    ax[0].plot(M, d, color=col, lw=0.5, alpha=0.35)
                    ax[1].plot(w, d, color=col, lw=0.5, alpha=0.35)
            m = min(len(r[0]) for r in runs)
            mean = lambda j: [sum(r[j][i] for r in runs) / len(runs) for i in range(m)]
            lab = f"Case {c}" + (f" (mean of {len(runs)} seeds)" if len(runs) > 1 else "")
            ax[0].plot(mean(2), mean(0), color=col, marker=".", label=lab)
            ax[1].plot(mean(1), mean(0), color=col, marker=".", label=lab)
            # Chang (b) for the mean of the seeds' fitted k_h and h (long pile, load at h above ground)
            kb = sum(r[3] for r in runs) / len(runs)
            hb = sum(r[4] for r in runs) / len(runs)
            be = (kb * B / (4 * EI)) ** 0.25
            bh = be * hb
            # long free-head pile with H at height h: y = H/(2 EI be^3) e^{-bx}[(1 + bh) cos bx - bh sin bx]
            yb = H / (2 * EI * be ** 3) * np.exp(-be * x) * ((1 + bh) * np.cos(be * x) - bh * np.sin(be * x))
            Mb = H / be * np.exp(-be * x) * (bh * np.cos(be * x) + (1 + bh) * np.sin(be * x))
            ax[0].plot(Mb, x, color=col, ls=":", lw=1.2)
            ax[1].plot(yb, x, color=col, ls=":", lw=1.2)
        for kh, ls, lab in ((kh_a, "k--", "Chang, JRA k_h"),):
            be = (kh * B / (4 * EI)) ** 0.25
            ax[0].plot(H / be * np.exp(-be * x) * np.sin(be * x), x, ls, label=lab)
            ax[1].plot(H / (2 * EI * be ** 3) * np.exp(-be * x) * np.cos(be * x), x, ls, label=lab)
        ax[0].set_xlabel("M (N m/m)"); ax[1].set_xlabel("y (m)"); ax[0].set_ylabel("depth (m)")
        ax[0].invert_yaxis(); ax[0].legend(fontsize=8); ax[0].grid(True); ax[1].grid(True)
        ax[1].plot([], [], "k:", label="Chang, k_h fitted to each case's head deflection")
        ax[1].legend(fontsize=8, loc="lower right")
        f.suptitle("Single pile, F = 1e5 N/m: DEM-beam (ryudo) and Chang")
        f.savefig(fig, dpi=120)
        print("figure:", fig)


if __name__ == "__main__":
    main()
