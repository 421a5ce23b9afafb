#!/usr/bin/env python3
"""First-cycle failures of calibrate --case's α stage: a property of the seed, or a draw? (docs/effective-stress.md §10.23)

    python3 tools/first_cycle.py [--max-seed N] [--band LO HI] [--halves ALPHA PREFIX [--cap 150]] CACHE [CACHE ...]

Reads what the α stage leaves in its seed caches, runs nothing:
  - CACHE/*.json, one per (seed, α): N_L, liquefied, criterion (app/calibrate_seeds.cpp result_json);
  - CACHE/columns/*.column, one per seed: the settled column (an io checkpoint; its "key" section names the seed, its "dem"
    section is dem::Model::write_state, whose first arrays are the discs' x, y, vx, vy, ω, r).
A first-cycle failure (FCF) is a seed liquefied at N_L <= 1. Several caches (e.g. two builds whose columns are the same
packings) are read together; a (seed, α) found twice keeps the first. --max-seed N keeps seeds 1..N only (an interim look).

Prints, per α, the FCF share; per pair of αs, the 2 x 2 table on their common seeds with the count expected if the two were
independent draws and Fisher's exact p; the nesting count (of the seeds failing at a lower α, how many fail again at each
higher α, against the count a draw at the higher α's share gives); Spearman's ρ of N_L between αs with and without the FCF
seeds; and the cut element's state from the settled column: the solid fraction of its interior (the column's lowest 6 m,
as coupling/simple_shear.cpp cut_column takes it, from LO R̄ above the lowest disc's bottom to HI R̄ below the cut; default
4 and 2), its mean disc radius, the whole column's porosity, the column settle's steps (from the seed's log), the
element's discs, FCF against the rest and by quartile, and ρ of N_L with it. p values of ranks by permutation
(fixed generator seed), so a rerun prints the same figures.

--fabric ALPHA: the seeds at ALPHA summarised for a comparison of two fabrics (e.g. calibrate --case --pack-placement random
against stratified, each cache read alone): the FCF share; mean, sd and se over seeds of the element's solid fraction, of the
column's porosity (the packing's) and of the settle's steps; the element's density fluctuation, the sd of the solid fraction
over the 8 windows of W/8 = 3 m across its interior band (each seed's, then mean over seeds) and its loosest window; these
for the FCF seeds against the rest. --log ALPHA FILE writes the seeds at ALPHA as an α-stage log for `ryudo calibrate
--from-log` (the log-normal and Weibull fits, no runs). --solid-range LO HI keeps only the seeds whose element's solid fraction
lies in [LO, HI] (e.g. one fabric's seeds in the other's range).
"""
import argparse
import collections
import glob
import json
import math
import os
import random
import re
import struct

W_ELEMENT, H_ELEMENT, R_MEAN = 24.0, 6.0, 0.3  # calibrate --case's cut element (24 m x 6 m) and the layer's R̄
NPERM = 5000


def read_sections(path):
    """io/checkpoint.cpp write_checkpoint: RYUDOCKP, u32 format, two strings, u32 count, (string, u64 size, bytes, u32 crc)."""
    b = open(path, "rb").read()
    if b[:8] != b"RYUDOCKP":
        raise ValueError(path + ": not a ryudo checkpoint")
    o = 12

    def string():
        nonlocal o
        (n,) = struct.unpack_from("<I", b, o)
        o += 4 + n
        return b[o - n:o]

    string(), string()
    (count,) = struct.unpack_from("<I", b, o)
    o += 4
    out = {}
    for _ in range(count):
        name = string().decode()
        (n,) = struct.unpack_from("<Q", b, o)
        o += 8
        out[name] = b[o:o + n]
        o += n + 4
    return out


def disc_arrays(state):
    """dem/model_state.cpp write_state: magic, u32 version, u32 + signature, tag "discs", then x, y, vx, vy, w, r as u64 + doubles."""
    if state[:8] != b"RYDEMSTA":
        raise ValueError("not a DEM state")
    o = 12
    (n,) = struct.unpack_from("<I", state, o)
    o += 4 + n
    (n,) = struct.unpack_from("<I", state, o)
    if state[o + 4:o + 4 + n] != b"discs":
        raise ValueError("no discs tag")
    o += 4 + n
    arrays = []
    for _ in range(6):
        (n,) = struct.unpack_from("<Q", state, o)
        o += 8
        arrays.append(struct.unpack_from("<%dd" % n, state, o))
        o += 8 * n
    return arrays[0], arrays[1], arrays[5]


def element_state(x, y, r, lo_R, hi_R):
    ymin = min(yy - rr for yy, rr in zip(y, r))
    y_cut = ymin + H_ELEMENT
    lo, hi = ymin + lo_R * R_MEAN, y_cut - hi_R * R_MEAN

    def below(yc, rr, h):  # area of the disc (centre height yc) below height h
        t = max(-rr, min(rr, h - yc))
        return rr * rr * math.acos(-t / rr) + t * math.sqrt(rr * rr - t * t)

    solid = sum(below(yy, rr, hi) - below(yy, rr, lo) for yy, rr in zip(y, r) if yy + rr > lo and yy - rr < hi)
    inside = [rr for yy, rr in zip(y, r) if yy <= y_cut]
    # the same band in 8 windows of W/8 across (periodic in x): each disc's area in the band by 64 vertical slices
    nw, slices = 8, 64
    win = [0.0] * nw
    wx = W_ELEMENT / nw
    for xx, yy, rr in zip(x, y, r):
        if yy + rr <= lo or yy - rr >= hi:
            continue
        d = 2 * rr / slices
        for k in range(slices):
            u = -rr + (k + 0.5) * d
            h = math.sqrt(max(0.0, rr * rr - u * u))
            a = max(0.0, min(hi, yy + h) - max(lo, yy - h)) * d
            if a > 0:
                win[int(((xx + u) % W_ELEMENT) // wx) % nw] += a
    frac = [w / (wx * (hi - lo)) for w in win]
    mw = sum(frac) / nw
    return {"solid": solid / (W_ELEMENT * (hi - lo)), "rmean": sum(inside) / len(inside),
            "window_sd": math.sqrt(sum((f - mw) ** 2 for f in frac) / (nw - 1)), "window_min": min(frac)}


def ranks(v):
    order = sorted(range(len(v)), key=lambda i: v[i])
    out = [0.0] * len(v)
    i = 0
    while i < len(v):
        k = i
        while k + 1 < len(v) and v[order[k + 1]] == v[order[i]]:
            k += 1
        for m in range(i, k + 1):
            out[order[m]] = (i + k) / 2 + 1
        i = k + 1
    return out


def pearson(x, y):
    n = len(x)
    mx, my = sum(x) / n, sum(y) / n
    sxy = sum((a - mx) * (b - my) for a, b in zip(x, y))
    sx, sy = math.sqrt(sum((a - mx) ** 2 for a in x)), math.sqrt(sum((b - my) ** 2 for b in y))
    return sxy / (sx * sy) if sx > 0 and sy > 0 else float("nan")


def spearman(x, y, rng):
    rx, ry = ranks(x), ranks(y)
    rho = pearson(rx, ry)
    if math.isnan(rho):
        return rho, float("nan")
    shuffled, ge = ry[:], 0
    for _ in range(NPERM):
        rng.shuffle(shuffled)
        ge += abs(pearson(rx, shuffled)) >= abs(rho) - 1e-12
    return rho, (ge + 1) / (NPERM + 1)


def auc(a, b):
    return sum((u > v) + 0.5 * (u == v) for u in a for v in b) / (len(a) * len(b))


def auc_perm(a, b, rng):
    A = auc(a, b)
    pool, ge = list(a) + list(b), 0
    for _ in range(NPERM):
        rng.shuffle(pool)
        ge += abs(auc(pool[:len(a)], pool[len(a):]) - 0.5) >= abs(A - 0.5) - 1e-12
    return A, (ge + 1) / (NPERM + 1)


def fisher(a, b, c, d):
    """Two-sided Fisher exact p of [[a, b], [c, d]]: the tables with the same margins no more probable than this one."""
    r1, r2, c1, n = a + b, c + d, a + c, a + b + c + d

    def p(k):
        return math.comb(r1, k) * math.comb(r2, c1 - k) / math.comb(n, c1)

    p0 = p(a)
    return min(1.0, sum(p(k) for k in range(max(0, c1 - r2), min(r1, c1) + 1) if p(k) <= p0 * (1 + 1e-9)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("caches", nargs="+")
    ap.add_argument("--max-seed", type=int, default=None)
    ap.add_argument("--band", type=float, nargs=2, default=(4.0, 2.0), metavar=("LO", "HI"))
    ap.add_argument("--halves", nargs=2, metavar=("ALPHA", "PREFIX"),
                    help="write PREFIX_loose.log and PREFIX_dense.log: the seeds at ALPHA split at the median solid fraction, each "
                         "as an α-stage log for `ryudo calibrate --from-log` (the log-normal and Weibull fits per half, no runs)")
    ap.add_argument("--cap", type=int, default=150, help="the stage's cycle cap, for --halves and --log (default 150)")
    ap.add_argument("--fabric", metavar="ALPHA", help="summarise the seeds at ALPHA: FCF share, the element's density and its "
                    "fluctuation (mean, sd, se over seeds), the failing seeds against the rest")
    ap.add_argument("--solid-range", type=float, nargs=2, metavar=("LO", "HI"),
                    help="keep only the seeds whose element's solid fraction lies in [LO, HI] (every figure, --log too)")
    ap.add_argument("--log", nargs=2, metavar=("ALPHA", "FILE"), help="write the seeds at ALPHA as an α-stage log for --from-log")
    o = ap.parse_args()
    keep = (lambda s: s <= o.max_seed) if o.max_seed else (lambda s: True)
    rows = collections.defaultdict(dict)
    cols, settle_steps = {}, {}
    for cache in o.caches:
        for f in sorted(glob.glob(os.path.join(cache, "*.json"))):
            try:
                j = json.load(open(f))
            except (OSError, ValueError):
                continue  # a seed being written
            s = int(j["seed"])
            if keep(s) and s not in rows[j["alpha"]]:
                rows[j["alpha"]][s] = j
            # the seed's log from the run that prepared its column: the column settle's steps (its CPU is load-dependent)
            try:
                m = re.search(r"dem: settled in [0-9.e+-]+ s \((\d+) steps\)", open(f[:-5] + ".log").read())
            except OSError:
                m = None
            if m and keep(s):
                settle_steps.setdefault(s, int(m.group(1)))
        for f in sorted(glob.glob(os.path.join(cache, "columns", "*.column"))):
            try:
                sec = read_sections(f)
            except (OSError, ValueError, struct.error):
                continue
            s = int(re.search(rb"\nseed (\d+)\n", sec["key"]).group(1))
            if keep(s) and s not in cols:
                cols[s] = element_state(*disc_arrays(sec["dem"]), *o.band)
                # the column's own porosity (coupling/simple_shear.cpp column_scalars: the packing's, over the whole column)
                cols[s]["column_porosity"] = struct.unpack_from("<d", sec["specimen"], 0)[0]
    for s, n in settle_steps.items():
        if s in cols:
            cols[s]["settle_steps"] = n
    if o.solid_range:  # only the seeds whose element's solid fraction lies in [LO, HI] (a density-matched sample)
        lo, hi = o.solid_range
        inside = {s for s, c in cols.items() if lo <= c["solid"] <= hi}
        for a in list(rows):
            rows[a] = {s: j for s, j in rows[a].items() if s in inside}
            if not rows[a]:
                del rows[a]
        cols = {s: c for s, c in cols.items() if s in inside}
        print(f"--solid-range {lo:g} {hi:g}: {len(cols)} seeds kept")
    alphas = sorted(rows, key=float)
    fcf = {a: {s: j["liquefied"] and float(j["N_L"]) <= 1.0 for s, j in rows[a].items()} for a in alphas}
    nl = {a: {s: float(j["N_L"]) if j["liquefied"] else math.inf for s, j in rows[a].items()} for a in alphas}
    share = {a: sum(fcf[a].values()) / len(fcf[a]) for a in alphas}
    rng = random.Random(20261225)

    print("first-cycle failures (N_L <= 1) per α: failed / seeds, share, the failures' criteria")
    for a in alphas:
        crit = collections.Counter(rows[a][s]["criterion"] for s in rows[a] if fcf[a][s])
        print(f"  α {a:>7}: {sum(fcf[a].values()):3d} / {len(fcf[a]):3d} = {share[a]:.3f}  {dict(crit)}")

    print("\npairs of αs on their common seeds: both fail, only the lower α, only the higher, neither; 'both' expected if "
          "independent; Fisher's p")
    for i, a1 in enumerate(alphas):
        for a2 in alphas[i + 1:]:
            S = sorted(set(rows[a1]) & set(rows[a2]))
            A = sum(fcf[a1][s] and fcf[a2][s] for s in S)
            B = sum(fcf[a1][s] and not fcf[a2][s] for s in S)
            C = sum(fcf[a2][s] and not fcf[a1][s] for s in S)
            D = len(S) - A - B - C
            e = (A + B) * (A + C) / len(S)
            print(f"  {a1:>7} / {a2:<7} n {len(S):3d}: {A:3d} {B:3d} {C:3d} {D:3d}   expected {e:5.2f}   p {fisher(A, B, C, D):.2g}")

    cases = again = 0
    expected = 0.0
    broken = []
    for i, a1 in enumerate(alphas):
        for a2 in alphas[i + 1:]:
            for s in sorted(set(rows[a1]) & set(rows[a2])):
                if fcf[a1][s]:
                    cases += 1
                    expected += share[a2]
                    again += fcf[a2][s]
                    if not fcf[a2][s]:
                        broken.append(f"seed {s}: {a1} fails, {a2} N_L {rows[a2][s]['N_L']}")
    print(f"\nnesting: of {cases} (seed, lower α failing, higher α) cases {again} fail at the higher α too; a draw at the "
          f"higher α's share gives {expected:.1f}; not again: {broken or 'none'}")

    print("\nSpearman ρ of N_L (run-outs tied at the top) between αs (permutation p): all common seeds | without those "
          "failing in the first cycle at either")
    for i, a1 in enumerate(alphas):
        for a2 in alphas[i + 1:]:
            S = sorted(set(rows[a1]) & set(rows[a2]))
            r1, p1 = spearman([nl[a1][s] for s in S], [nl[a2][s] for s in S], rng)
            S2 = [s for s in S if not fcf[a1][s] and not fcf[a2][s]]
            r2, p2 = spearman([nl[a1][s] for s in S2], [nl[a2][s] for s in S2], rng)
            print(f"  {a1:>7} / {a2:<7}: n {len(S):3d} ρ {r1:+.3f} (p {p1:.2g}) | n {len(S2):3d} ρ {r2:+.3f} (p {p2:.2g})")

    if o.log:
        a, path = o.log
        S = sorted(rows[a])
        toks = [rows[a][s]["N_L"] if rows[a][s]["liquefied"] else f">{o.cap}" for s in S]
        contiguous = S == list(range(1, len(S) + 1))
        with open(path, "w") as f:
            f.write(f"first_cycle.py: α {a}'s seeds from {' '.join(o.caches)}"
                    f"{'' if contiguous else ' (seeds ' + ' '.join(map(str, S)) + ')'}: cycle cap {o.cap}\n")
            f.write(f"   1 {a:>10} x\n")
            f.write(f"     N_L per seed 1–{len(toks)}: [ {' '.join(toks)} ]\n")
        print(f"\n{path}: {len(S)} seeds at α {a}{'' if contiguous else ' (not 1..n: see its header)'}")
    if o.fabric and cols:
        a = o.fabric
        S = sorted(s for s in rows[a] if s in cols)

        def ms(v):
            n = len(v)
            m = sum(v) / n
            sd = math.sqrt(sum((t - m) ** 2 for t in v) / (n - 1)) if n > 1 else float("nan")
            return m, sd, sd / math.sqrt(n)

        F = [s for s in S if fcf[a][s]]
        print(f"\nfabric summary at α {a}: {len(S)} seeds {S[0]}–{S[-1]}, {len(F)} failing in the first cycle "
              f"(share {len(F) / len(S):.3f}, se {math.sqrt(len(F) / len(S) * (1 - len(F) / len(S)) / len(S)):.3f})")
        for k, label in (("solid", "element solid fraction"), ("column_porosity", "column porosity (packing)"),
                         ("window_sd", "element window sd (8 × 3 m)"), ("window_min", "element loosest window"),
                         ("settle_steps", "column settle steps"), ("rmean", "element mean radius")):
            v = [cols[s][k] for s in S if cols[s].get(k) is not None]
            if not v:
                continue
            m, sd, se = ms(v)
            line = f"  {label:<30} mean {m:.5g}  sd {sd:.4g}  se {se:.3g}  (n {len(v)})"
            if F and len(F) < len(S) and k != "settle_steps":
                x, y = [cols[s][k] for s in F], [cols[s][k] for s in S if not fcf[a][s]]
                A, p = auc_perm(x, y, rng)
                line += f";  FCF {sum(x) / len(x):.5g} vs rest {sum(y) / len(y):.5g} (P {A:.3f}, p {p:.2g})"
            print(line)
    if not cols:
        return
    sol = [c["solid"] for c in cols.values()]
    print(f"\nthe cut element from {len(cols)} settled columns (interior from {o.band[0]:g} R̄ above the lowest disc's bottom to "
          f"{o.band[1]:g} R̄ below the cut): solid fraction mean {sum(sol) / len(sol):.4f}, range {min(sol):.4f}–{max(sol):.4f}")
    print("  per α: the failing seeds against the rest (means; P(failing > rest) and its permutation p)")
    for a in alphas:
        S = [s for s in rows[a] if s in cols]
        F, R = [s for s in S if fcf[a][s]], [s for s in S if not fcf[a][s]]
        if not F or not R:
            continue
        out = []
        for k in ("solid", "rmean", "column_porosity", "settle_steps", "discs"):
            val = (lambda s: rows[a][s]["discs"]) if k == "discs" else (lambda s: cols[s].get(k))
            x, y = [val(s) for s in F if val(s) is not None], [val(s) for s in R if val(s) is not None]
            if not x or not y:
                continue
            A, p = auc_perm(x, y, rng)
            out.append(f"{k} {sum(x) / len(x):.5g} vs {sum(y) / len(y):.5g} (P {A:.3f}, p {p:.2g})")
        print(f"  α {a:>7} ({len(F):2d} of {len(S):3d} fail): " + "; ".join(out))
    print("  ρ of N_L with the solid fraction: all seeds | without the failing ones")
    for a in alphas:
        S = sorted(s for s in rows[a] if s in cols)
        r1, p1 = spearman([cols[s]["solid"] for s in S], [nl[a][s] for s in S], rng)
        S2 = [s for s in S if not fcf[a][s]]
        r2, p2 = spearman([cols[s]["solid"] for s in S2], [nl[a][s] for s in S2], rng)
        print(f"  α {a:>7}: n {len(S):3d} ρ {r1:+.3f} (p {p1:.2g}) | n {len(S2):3d} ρ {r2:+.3f} (p {p2:.2g})")
    for a in alphas:
        S = sorted((s for s in rows[a] if s in cols), key=lambda s: cols[s]["solid"])
        if len(S) < 40:
            continue
        q = len(S) / 4
        parts = []
        for i in range(4):
            g = S[round(i * q):round((i + 1) * q)]
            parts.append(f"{cols[g[0]]['solid']:.4f}–{cols[g[-1]]['solid']:.4f}: {sum(fcf[a][s] for s in g)}/{len(g)}")
        print(f"  α {a:>7} by quartile of the solid fraction (failing / seeds): " + "; ".join(parts))
    if o.halves:
        a, prefix = o.halves
        S = sorted((s for s in rows[a] if s in cols), key=lambda s: cols[s]["solid"])
        h = len(S) // 2
        for name, g in (("loose", S[:h]), ("dense", S[h:])):
            toks = [rows[a][s]["N_L"] if rows[a][s]["liquefied"] else f">{o.cap}" for s in sorted(g)]
            with open(f"{prefix}_{name}.log", "w") as f:
                f.write(f"first_cycle.py: the {name} half of α {a}'s seeds by the element's solid fraction "
                        f"({cols[g[0]]['solid']:.4f}–{cols[g[-1]]['solid']:.4f}; seeds {' '.join(map(str, sorted(g)))}): cycle cap {o.cap}\n")
                f.write(f"   1 {a:>10} x\n")
                f.write(f"     N_L per seed 1–{len(toks)}: [ {' '.join(toks)} ]\n")
            print(f"  {prefix}_{name}.log: {len(g)} seeds, solid {cols[g[0]]['solid']:.4f}–{cols[g[-1]]['solid']:.4f}, "
                  f"{sum(fcf[a][s] for s in g)} failing in the first cycle")


if __name__ == "__main__":
    main()
