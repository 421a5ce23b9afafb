#!/usr/bin/python3
"""ryudo compare RUN_DIR... : the countermeasure study as one table and one figure.

Reads each run folder's summary.json (and, for the liquefied area per sand layer, the last particle
snapshot with the case file named in resolved.toml); writes OUT.md (markdown table) and OUT.png.
OUT defaults to compare in the parent folder of the first run; `-o PATH` (without extension) sets it.
Columns: model, input, H, crest settlement and settlement/H (beside the paper's), pile-top horizontal
displacement (beside the paper's), the largest pile stress σ = |N|/A + |M|/Z over time and depth with
its utilisation against the SKY400 and SKY490 seismic allowables, the Table 4 class the settlement
implies, the area fraction with U/σ_ini ≥ 0.8 (all sand, and per sand layer), wall time.
With `--seeds PREFIX` (what `ryudo compare` passes): the seed statistics `ryudo compare` computed
(PREFIX_seeds.csv, PREFIX_diff.csv, PREFIX_seeds.md: per group of runs that differ only in the packing seed,
mean, sd, se and the 95 % Student-t interval; the differences between groups) are appended to OUT.md and
drawn in PREFIX_seeds.png: per metric, every run's value and each group's mean with its 95 % interval.
Exit codes: 0 ok, 2 a folder is not a run folder (no readable summary.json).
"""
import json
import math
import os
import pathlib
import re
import sys
import xml.etree.ElementTree as ET

try:
    import tomllib
except ImportError:  # Python < 3.11
    tomllib = None

# The paper's Naka-gawa results (tables.md, text-only parameters). Keys: (model, input).
PAPER = {
    ("existing", "Yodo-gawa"): dict(s_over_H=0.70),
    ("pile", "Yodo-gawa"): dict(s_over_H=0.54, pile_top_m=2.0),
    ("dmm_pile", "Yodo-gawa"): dict(s_over_H=0.47, pile_top_m=0.7),
    ("dmm_pile", "Kobe"): dict(pile_top_m=0.9),
    ("dmm_pile_landside", "Kobe"): dict(settlement_m=2.5, pile_top_m=1.4),
}
MODEL_ORDER = ["existing", "pile", "dmm_pile", "dmm_pile_landside"]
MODEL_TEXT = {"existing": "(a) existing sheet pile", "pile": "(b) + steel pipe pile", "dmm_pile": "(c) + DMM (river side)",
              "dmm_pile_landside": "(d) + DMM land side"}


class RunFolderError(Exception):
    pass


def atomic_write(path, data, mode="w"):
    tmp = f"{path}.tmp.{os.getpid()}"
    with open(tmp, mode) as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def model_of(name):
    """nakagawa_<model>[_kobe][_reduced][_rigid|_u2], or a sweep row <model>-<yodo|kobe>-s<seed> → model; other
    names are their own model."""
    n = re.sub(r"-s\d+$", "", name)      # a sweep row's seed (ryudo sweep: <base>-<labels>-s<seed>)
    n = re.sub(r"-(yodo|kobe)$", "_\\1", n)  # the input axis of the Naka-gawa sweeps
    n = re.sub(r"^nakagawa_", "", n)
    n = re.sub(r"_(rigid|u2)$", "", n)   # the sheet-pile form (make_cases.py --sheet-pile)
    n = re.sub(r"_reduced$", "", n)
    n = re.sub(r"_(kobe|yodo)$", "", n)
    return n


def input_of(summary):
    f = os.path.basename(str(summary.get("motion_file", "")))
    if "NIS090" in f:
        return "Kobe"
    if "test_motion" in f:
        return "Yodo-gawa"
    if not f:
        return str(summary.get("motion", "–"))[:20] or "–"
    return f


def material_order(run):
    """Material names in the order `ryudo run` numbers them (their order in the case file), from the case
    file named in resolved.toml; None if that file cannot be found."""
    res = run / "resolved.toml"
    if not res.exists():
        return None
    m = re.search(r"^# source: (.+)$", res.read_text(), re.M)
    if not m:
        return None
    src = pathlib.Path(m.group(1).strip())
    here = pathlib.Path(__file__).resolve().parent.parent
    for cand in ([src] if src.is_absolute() else [pathlib.Path.cwd() / src, here / src, run.parent / src]):
        if cand.exists():
            names = re.findall(r"^\s*\[materials\.([A-Za-z0-9_\-]+)\]", cand.read_text(), re.M)
            return names or None
    return None


def last_snapshot(run):
    pvd = run / "particles.pvd"
    if not pvd.exists():
        return None
    files = [d.get("file") for d in ET.parse(pvd).getroot().iter("DataSet")]
    return run / files[-1] if files else None


def layer_of(material):
    """Sand pieces → the Table 8 layer they belong to (L2_embB_land → L2, LAND_L3 → L3); others unchanged."""
    m = re.match(r"^(?:LAND_|DMM_)?(L\d+)", material)
    return m.group(1) if m else material


def liquefied_by_layer(run, summary):
    """{layer: fraction of the disc area with U/σ_ini ≥ 0.8} over the iwan_sand materials, from the last snapshot."""
    names = material_order(run)
    snap = last_snapshot(run)
    if not names or snap is None or not snap.exists():
        return {}
    try:
        import meshio
        import numpy as np
    except ImportError:
        return {}
    laws = {}
    res = run / "resolved.toml"
    if tomllib is not None:
        laws = {k: v.get("law", "linear") for k, v in tomllib.loads(res.read_text()).get("materials", {}).items()}
    mesh = meshio.read(snap)
    mat = np.asarray(mesh.point_data["material"]).astype(int).ravel()
    ur = np.asarray(mesh.point_data["u_ratio"]).ravel()
    area = math.pi * np.asarray(mesh.point_data["radius_m"]).ravel() ** 2
    tot, liq = {}, {}
    for k, name in enumerate(names):
        if laws and laws.get(name) != "iwan_sand":
            continue
        sel = mat == k
        if not sel.any():
            continue
        lay = layer_of(name)
        tot[lay] = tot.get(lay, 0.0) + float(area[sel].sum())
        liq[lay] = liq.get(lay, 0.0) + float(area[sel & (ur >= 0.8)].sum())
    return {lay: liq[lay] / tot[lay] for lay in sorted(tot) if tot[lay] > 0}


def read_run(path):
    run = pathlib.Path(path)
    p = run / "summary.json"
    if not p.exists():
        raise RunFolderError(f"{p}: missing (expected the summary.json that `ryudo run` writes)")
    try:
        s = json.loads(p.read_text())
    except (OSError, ValueError) as e:
        raise RunFolderError(f"{p}: unreadable ({e}); expected the JSON object `ryudo run` writes")
    name = s.get("case", run.name)
    r = dict(dir=run, name=name, model=model_of(name), input=input_of(s), s=s)
    r["layers"] = liquefied_by_layer(run, s)
    r["paper"] = PAPER.get((r["model"], r["input"]), {})
    return r


def num(v, f="{:.2f}", none="–"):
    return none if v is None or (isinstance(v, float) and not math.isfinite(v)) else f.format(v)


def pipe(s, key):
    """The steel pipe pile's value: piles.pipe.<key> in a run with per-pile keys (pile_names), else the
    pile-0 keys of older runs (pile_top_dx_m, pile_sigma_max_Pa, utilisation.<grade>_<case>)."""
    if "pile_names" in s:
        return s.get(f"piles.pipe.{key}")
    return s.get(key if key.startswith("utilisation.") else f"pile_{key}")


def sheet(s, key):
    """The sheet pile's value (piles.sheet.<key>; None with the rigid-wall sheet pile or older runs)."""
    return s.get(f"piles.sheet.{key}")


def table(runs):
    layers = sorted({k for r in runs for k in r["layers"]})
    head = ["run", "model", "input", "H (m)", "crest settlement (m)", "settlement/H", "paper", "pile top dx (m)", "paper",
            "max σ pile (MPa)", "util. SKY400 seismic", "util. SKY490 seismic", "sheet pile top dx (m)",
            "max σ sheet pile (MPa)", "util. sheet SY295 normal / seismic", "Table 4 Fs(Δu) class",
            "U/σ_ini ≥ 0.8: sand"] + [f"{k}" for k in layers] + ["shake (s)", "wall (s)"]
    L = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in runs:
        s, pp = r["s"], r["paper"]
        H = s.get("H_m")
        paper_sh = pp.get("s_over_H")
        if paper_sh is None and "settlement_m" in pp and H:
            paper_sh = pp["settlement_m"] / H
        sig = pipe(s, "sigma_max_Pa")
        ssig = sheet(s, "sigma_max_Pa")
        sun, sus = sheet(s, "utilisation.SY295_normal"), sheet(s, "utilisation.SY295_seismic")
        row = [r["name"], MODEL_TEXT.get(r["model"], r["model"]), r["input"], num(H, "{:.1f}"),
               num(s.get("crest_settlement_m")), num(s.get("crest_settlement_over_H")), num(paper_sh),
               num(pipe(s, "top_dx_m")), num(pp.get("pile_top_m"), "{:.1f}"),
               num(sig / 1e6 if sig is not None else None, "{:.1f}"),
               num(pipe(s, "utilisation.SKY400_seismic")), num(pipe(s, "utilisation.SKY490_seismic")),
               num(sheet(s, "top_dx_m")), num(ssig / 1e6 if ssig is not None else None, "{:.1f}"),
               f"{num(sun)} / {num(sus)}" if ssig is not None else "–",
               str(s.get("table4_fs_du_class", "–")), num(s.get("ru_ge_0p8_area"))]
        row += [num(r["layers"].get(k)) for k in layers]
        row += [num(s.get("shake_duration_s"), "{:.1f}"), num(s.get("wall_time_s"), "{:.0f}")]
        L.append("| " + " | ".join(row) + " |")
    L += ["", "Settlement = the largest settlement of the crest discs (the top 2R of the crest window); settlement/H with",
          "H from the case (`outputs.H_m`). Pile stress σ = |N|/A + |M|/Z, the largest over every sampled time",
          "(`outputs.history_interval_s`) and node; utilisation = σ / σ_allowable (seismic: 1.5 × normal;",
          "SKY490 277.5 N/mm²); pile = the steel pipe pile, sheet pile = the existing sheet pile as a beam (SY295:",
          "180 / 270 N/mm²; – where it is a rigid wall). U/σ_ini ≥ 0.8: fraction of the disc area of the `iwan_sand` materials at the end",
          "(per Table 8 layer where the case file could be found). Paper: tables.md (Naka-gawa, text-only results);",
          "the land-side crest settlement ≈ 2.5 m is quoted without its input, shown with Kobe."]
    rule = next((r["s"].get("table4_rule") for r in runs if r["s"].get("table4_rule")), None)
    if rule:
        L += ["", f"Table 4 rule: {rule}"]
    return "\n".join(L) + "\n"


def figure(runs, png):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import io

    labels = [f"{r['model']}\n{r['input']}" for r in runs]
    x = list(range(len(runs)))
    fig, ax = plt.subplots(1, 3, figsize=(min(40, max(9, 1.6 * len(runs) * 1.5)), 4.2))  # capped: a sweep has many runs
    vals = [r["s"].get("crest_settlement_over_H", float("nan")) for r in runs]
    ax[0].bar(x, vals, color="#3f6fb5", label="ryudo")
    for i, r in enumerate(runs):
        pp, H = r["paper"], r["s"].get("H_m")
        ps = pp.get("s_over_H", pp["settlement_m"] / H if "settlement_m" in pp and H else None)
        if ps is not None:
            ax[0].plot([i - 0.4, i + 0.4], [ps, ps], "r-", lw=2, label="paper" if i == 0 or "paper" not in
                       ax[0].get_legend_handles_labels()[1] else None)
    ax[0].set_ylabel("crest settlement / H")
    ax[0].axhline(0.25, color="0.7", lw=0.8, ls=":")
    ax[0].axhline(0.5, color="0.7", lw=0.8, ls=":")
    ax[0].axhline(0.75, color="0.7", lw=0.8, ls=":")
    ax[0].legend(fontsize=8)
    dx = [pipe(r["s"], "top_dx_m") for r in runs]
    dx = [float("nan") if v is None else v for v in dx]
    ax[1].bar(x, [abs(v) if v == v else v for v in dx], color="#6a9f3a", label="ryudo |dx|")
    for i, r in enumerate(runs):
        if "pile_top_m" in r["paper"]:
            ax[1].plot([i - 0.4, i + 0.4], [r["paper"]["pile_top_m"]] * 2, "r-", lw=2)
    ax[1].set_ylabel("pile-top horizontal displacement (m)")
    w = 0.38
    w = 0.27
    for j, (g, c, f) in enumerate((("SKY400", "#b5793f", pipe), ("SKY490", "#7a3fb5", pipe), ("SY295", "#3fa5b5", sheet))):
        u = [f(r["s"], f"utilisation.{g}_seismic") for r in runs]
        u = [float("nan") if v is None else v for v in u]
        ax[2].bar([i + (j - 1) * w for i in x], u, w, color=c, label=f"{'sheet pile ' if g == 'SY295' else 'pipe pile '}{g} seismic")
    ax[2].axhline(1.0, color="r", lw=1)
    ax[2].set_ylabel("max pile stress / allowable")
    ax[2].legend(fontsize=8)
    for a in ax:
        a.set_xticks(x)
        a.set_xticklabels(labels, fontsize=7)
        a.grid(axis="y", alpha=0.3)
    fig.suptitle("Naka-gawa countermeasures (red: the paper)", fontsize=10)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=130)
    plt.close(fig)
    atomic_write(png, buf.getvalue(), "wb")


SEED_METRICS = ["crest_settlement_over_H", "crest_settlement_m", "pile_top_dx_m", "pile_sigma_max_Pa", "utilisation.SKY400_seismic",
                "utilisation.SKY490_seismic", "ru_ge_0p8_area", "liquefied_ge_0p95", "slip_fs_du", "u_ratio_max"]


def read_seed_stats(csv_path):
    import csv
    with open(csv_path, newline="") as f:
        return list(csv.DictReader(f))


def seed_figure(rows, png):
    """Per metric (up to 8, SEED_METRICS first): each group's runs (dots) and mean with its 95 % interval (bar)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import io

    groups = []
    for r in rows:
        if r["group"] not in groups:
            groups.append(r["group"])
    have = []
    for r in rows:
        if r["metric"] not in have:
            have.append(r["metric"])
    metrics = [m for m in SEED_METRICS if m in have] + [m for m in have if m not in SEED_METRICS]
    metrics = metrics[:8]
    if not metrics:
        return False
    ncol = min(4, len(metrics))
    nrow = (len(metrics) + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(min(40, max(3.2 * ncol, 1.1 * len(groups) * ncol)), 3.4 * nrow), squeeze=False)
    for k, m in enumerate(metrics):
        ax = axes[k // ncol][k % ncol]
        for i, g in enumerate(groups):
            r = next((x for x in rows if x["group"] == g and x["metric"] == m), None)
            if r is None:
                continue
            vals = [float(v) for v in r["values"].split(";") if v]
            ax.plot([i + 0.12] * len(vals), vals, "o", ms=3, color="0.45", zorder=2)
            mean = float(r["mean"])
            if r["ci95_lo"] and r["ci95_hi"]:
                lo, hi = float(r["ci95_lo"]), float(r["ci95_hi"])
                ax.errorbar([i], [mean], yerr=[[mean - lo], [hi - mean]], fmt="s", color="#3f6fb5", capsize=4, ms=5, zorder=3)
            else:
                ax.plot([i], [mean], "s", color="#b5793f", ms=5, zorder=3)
        ax.set_title(m, fontsize=8)
        ax.set_xticks(range(len(groups)))
        ax.set_xlim(-0.5, len(groups) - 0.5)  # a group's dots beside its mean (autoscaling put them at the axis' edges)
        ax.set_xticklabels(groups, fontsize=6, rotation=30, ha="right")
        ax.grid(axis="y", alpha=0.3)
    for k in range(len(metrics), nrow * ncol):
        axes[k // ncol][k % ncol].axis("off")
    fig.suptitle("seed scatter: runs (dots), group mean and 95 % Student-t interval (blue; orange: one seed, no interval)", fontsize=9)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=120)
    plt.close(fig)
    atomic_write(png, buf.getvalue(), "wb")
    return True


def main(argv):
    args, out, seeds = [], None, None
    it = iter(argv)
    for a in it:
        if a in ("-o", "--out"):
            out = next(it, None)
        elif a == "--seeds":
            seeds = next(it, None)
        elif a in ("-h", "--help"):
            print(__doc__)
            return 0
        else:
            args.append(a)
    if not args:
        print("usage: compare.py RUN_DIR... [-o OUT]", file=sys.stderr)
        return 2
    try:
        runs = [read_run(a) for a in args]
    except RunFolderError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    order = {m: i for i, m in enumerate(MODEL_ORDER)}
    runs.sort(key=lambda r: (r["input"] != "Yodo-gawa", order.get(r["model"], 99), r["name"]))
    out = pathlib.Path(out) if out else pathlib.Path(args[0]).resolve().parent / "compare"
    md = table(runs)
    if seeds:
        md += "\n" + pathlib.Path(f"{seeds}_seeds.md").read_text()
    atomic_write(f"{out}.md", "# Countermeasure comparison\n\n" + md)
    try:
        figure(runs, f"{out}.png")
    except ImportError as e:
        print(f"warning: no figure ({e})", file=sys.stderr)
    wrote = [f"{out}.md", f"{out}.png"]
    if seeds:
        try:
            if seed_figure(read_seed_stats(f"{seeds}_seeds.csv"), f"{seeds}_seeds.png"):
                wrote.append(f"{seeds}_seeds.png")
        except ImportError as e:
            print(f"warning: no seed figure ({e})", file=sys.stderr)
        wrote += [f"{seeds}_seeds.csv", f"{seeds}_diff.csv"]
    print(md, end="")
    print("wrote " + ", ".join(wrote))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
