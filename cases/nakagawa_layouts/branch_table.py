#!/usr/bin/python3
"""The layout table of a branch sweep (dmm_layouts_branch.toml, pilot_branch_reduced.toml) from `ryudo compare`'s
PREFIX_seeds.csv and PREFIX_diff.csv, as markdown (docs/nakagawa.md pastes it; every number is computed here).
Usage: branch_table.py PREFIX [--title TEXT] [--metrics m1,m2,...] [--only TEXT]
  --metrics: the six below by default; --only: only the groups whose name holds TEXT (e.g. -kobe)"""
import csv
import sys

METRICS = [("crest_settlement_m", "crest settlement (m)"), ("pile_top_dx_m", "pipe-pile top dx (m)"),
           ("ru_ge_0p8_area", "area r_u ≥ 0.8 (fraction)"), ("improved_discs", "improved discs"),
           ("improved_bonds", "bonds"), ("improved_bonds_broken", "bonds broken")]
# more that --metrics may name
MORE = [("crest_settlement_over_H", "crest settlement / H"), ("crest_dx_m", "crest dx (m)"),
        ("pile_sigma_max_Pa", "pipe-pile σ_max (Pa)"), ("piles.pipe.utilisation.SKY400_seismic", "pipe pile σ_max / SKY400 seismic"),
        ("liquefied_ge_0p95", "area r_u ≥ 0.95 (fraction)"), ("improved_area_m2", "improved area (m², of discs)"),
        ("improved_tau_ratio_mean", "zone bonds' τ/τ_max, mean (broken: 1)")]


def g(v):
    return f"{float(v):.4g}"


def main(argv):
    if not argv or argv[0].startswith("-"):
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    prefix = argv[0]
    title = argv[argv.index("--title") + 1] if "--title" in argv else ""
    metrics = METRICS
    if "--metrics" in argv:
        names = argv[argv.index("--metrics") + 1].split(",")
        known = dict(METRICS + MORE)
        bad = [n for n in names if n not in known]
        if bad:
            print(f"error: branch_table.py: --metrics {','.join(bad)}: expected some of {','.join(known)}", file=sys.stderr)
            sys.exit(2)
        metrics = [(n, known[n]) for n in names]
    try:
        seeds = list(csv.DictReader(open(prefix + "_seeds.csv")))
        diffs = list(csv.DictReader(open(prefix + "_diff.csv")))
    except OSError as e:
        print(f"error: branch_table.py: {e}: expected the files of `ryudo compare ... -o {prefix}`", file=sys.stderr)
        sys.exit(2)
    groups = sorted({r["group"] for r in seeds}, key=lambda x: [r["group"] for r in seeds].index(x))
    if "--only" in argv:
        only = argv[argv.index("--only") + 1]
        groups = [x for x in groups if only in x]
    by = {(r["group"], r["metric"]): r for r in seeds}
    dby = {(r["group"], r["metric"]): r for r in diffs}
    ref = diffs[0]["reference"] if diffs else groups[0]
    if title:
        print(title + "\n")
    print("| layout | metric | n | mean | sd | se | 95 % interval | − " + ref + " (pairing, 95 % interval) | exceeds scatter | seeds needed |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for grp in ([ref] if ref in groups else []) + [x for x in groups if x != ref]:
        for m, label in metrics:
            r = by.get((grp, m))
            if r is None:
                continue
            d = dby.get((grp, m))
            dtxt = (f"{g(d['difference'])} ({d['pairing']}, [{g(d['ci95_lo'])}, {g(d['ci95_hi'])}])" if d else "–")
            print(f"| {grp} | {label} | {r['n']} | {g(r['mean'])} | {g(r['sd'])} | {g(r['se'])} | [{g(r['ci95_lo'])}, {g(r['ci95_hi'])}] | "
                  f"{dtxt} | {d['exceeds_scatter'] if d else '–'} | {d['seeds_needed'] if d else '–'} |")


if __name__ == "__main__":
    main(sys.argv[1:])
