#!/usr/bin/env python3
"""Lateral soil reaction on the single pile summed over depth windows, per seed (docs/piles.md, "Over five
packing seeds"): for each run of the last `ryudo verify pile-dem` (OUT_ROOT/runs.csv), the load's response
(last minus first rows of pile_0_py.csv) of p (N/m per m) times the node spacing, summed over the nodes whose
depth lies in [0, 1), [1, 2), ... [4, 5) m and [5 m, tip), in kN/m; and the window's p / (B y) (N/m^3, B = 0.30 m,
y the window's mean deflection) over the seeds. Node by node p alternates in sign between neighbours (a grain
bonded to two proxies), so only sums over a metre or more are shown.

usage: tools/pile_py_windows.py OUT_ROOT [CASE ...]   (OUT_ROOT: out/verification/pile_dem; default cases 1-5)
"""
import csv, os, sys

B = 0.30
EDGES = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, float("inf")]


def response(path):
    rows = list(csv.DictReader(open(path)))
    t0, t1 = rows[0]["time_s"], rows[-1]["time_s"]
    r0 = [r for r in rows if r["time_s"] == t0]
    r1 = [r for r in rows if r["time_s"] == t1]
    z = [float(r["depth_m"]) for r in r1]
    p = [float(a["p_N_per_m_per_m"]) - float(b["p_N_per_m_per_m"]) for a, b in zip(r1, r0)]
    y = [float(a["y_m"]) - float(b["y_m"]) for a, b in zip(r1, r0)]
    return z, p, y


def main():
    root = sys.argv[1]
    cases = sys.argv[2:] or ["1", "2", "3", "4", "5"]
    runs = list(csv.DictReader(open(os.path.join(root, "runs.csv"))))
    names = [f"{EDGES[i]:g}-{EDGES[i + 1]:g} m" if EDGES[i + 1] < float("inf") else f"{EDGES[i]:g} m-tip" for i in range(len(EDGES) - 1)]
    for c in cases:
        sums, ks = [[] for _ in names], [[] for _ in names]
        above = []
        for r in (r for r in runs if r["case"] == c):
            z, p, y = response(os.path.join(root, r["folder"], "pile_0_py.csv"))
            dz = z[1] - z[0]
            above.append(sum(pi for zi, pi in zip(z, p) if zi < 0) * dz / 1e3)
            for w in range(len(names)):
                idx = [i for i, zi in enumerate(z) if EDGES[w] <= zi < EDGES[w + 1]]
                R = sum(p[i] for i in idx) * dz
                ym = sum(y[i] for i in idx) / len(idx) if idx else 0.0
                sums[w].append(R / 1e3)
                ks[w].append(R / (B * ym * len(idx) * dz) if idx and ym else 0.0)
        if not above:
            print(f"case {c}: no run in runs.csv")
            continue
        n = len(above)
        print(f"case {c} ({n} seeds): lateral reaction per window, kN/m (per seed; mean; mean p/(B y) in N/m^3)")
        for w, name in enumerate(names):
            print(f"  {name:>9}: {', '.join(f'{x:.0f}' for x in sums[w])}  (mean {sum(sums[w]) / n:.0f}; k {sum(ks[w]) / n:.3g})")
        print(f"  above the measured ground (nodes at depth < 0): {', '.join(f'{x:.0f}' for x in above)}")


if __name__ == "__main__":
    main()
