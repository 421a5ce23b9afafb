#!/usr/bin/env python3
"""The model check of calibrate --case's α stage (docs/effective-stress.md §10.19), apart from the C++.

    python3 tools/ppcc_lognormal.py LOG [--samples 4000] [--seed 20261224]

LOG is a calibrate --case α-stage output; for every "N_L per seed" line (one α) it prints the probability-plot correlation
(PPCC) of the liquefied seeds' sorted ln N against the normal quantiles of their ranks among all n seeds (Blom's positions
(i - 3/8)/(n + 1/4); a censored seed "> cap" holds the top ranks), as verification/element/censored_lognormal's seed_figures
computes it, the same with the seeds at N_L <= 1 and <= 3 left out (their ranks kept), and the PPCC's distribution over
log-normal samples of the same n, censored at the same cap, at (μ, σ) = the mean and sd of ln N of the liquefied seeds' fit
printed on the α's run line (μ̂, σ̂ of the log-normal fit).
"""
import argparse
import math
import random
from statistics import NormalDist, correlation

ND = NormalDist()


def ppcc(x_sorted, n, skip=0):
    q = [ND.inv_cdf((i + 1 - 0.375) / (n + 0.25)) for i in range(skip, skip + len(x_sorted))]
    return correlation(x_sorted, q)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("log")
    ap.add_argument("--samples", type=int, default=4000)
    ap.add_argument("--seed", type=int, default=20261224)
    a = ap.parse_args()
    lines = open(a.log, encoding="utf-8").read().splitlines()
    for k, line in enumerate(lines):
        if "N_L per seed" not in line:
            continue
        run = lines[k - 1].split()  # run, α, N_L est, se, σ̂, cens, μ̂, ...
        alpha, sigma, mu = float(run[1]), float(run[4]), float(run[6])
        tok = line.split("[")[1].split("]")[0].split()
        cap = max([float(t[1:]) for t in tok if t.startswith(">")] or [math.inf])
        n = len(tok)
        x = sorted(math.log(float(t)) for t in tok if not t.startswith(">"))
        out = [f"α {alpha:g}: n {n}, liquefied {len(x)}, PPCC {ppcc(x, n):.4f}"]
        for lim in (1.0, 3.0):
            s = sum(1 for v in x if v <= math.log(lim))
            out.append(f"without the {s} at N_L <= {lim:g}: {ppcc(x[s:], n, s):.4f}")
        rng = random.Random(a.seed)  # no seed censored: the samples are not censored either (cap ∞)
        sims = []
        for _ in range(a.samples):
            xs = sorted(v for v in (rng.gauss(mu, sigma) for _ in range(n)) if v < math.log(cap))
            sims.append(ppcc(xs, n))
        sims.sort()
        m = len(sims)
        out.append(f"log-normal samples (μ {mu:g}, σ {sigma:g}, cap {cap:g}, {m}): median {sims[m // 2]:.4f}, "
                   f"1 % {sims[m // 100]:.4f}, min {sims[0]:.4f}")
        print("; ".join(out))


if __name__ == "__main__":
    main()
