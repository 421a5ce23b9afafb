#!/usr/bin/python3
"""Writes the Naka-gawa case files from one table (so the four models and two inputs cannot drift):
cases/nakagawa_{existing,pile,dmm_pile,dmm_pile_landside}/case.toml (Yodo-gawa input) and case_kobe.toml
(Kobe input), plus the reduced cases used by the tests. Every assumption: cases/nakagawa_common/README.md.
Run: /usr/bin/python3 cases/nakagawa_common/make_cases.py [--sheet-pile u3|u2|rigid]
     the existing sheet pile: u3 (default) a U-type III beam pile [piles.sheet]; u2 the U-type II section
     (sensitivity); rigid the rigid wall of the earlier runs. u2 and rigid write case_<form>.toml and
     case_kobe_<form>.toml beside the default files (run names nakagawa_<model>[_kobe]_<form>).
Layouts of the improved ground (width, depth, area ratio; land side; with or without the pipe pile):
     /usr/bin/python3 cases/nakagawa_common/make_cases.py layout NAME [--width W] [--depth D] [--ratio R,...]
         [--land-width W] [--land-depth D] [--land-ratio R,...] [--no-river] [--no-pile] [--reduced]
writes cases/nakagawa_layouts/NAME/{case.toml, case_kobe.toml, geometry.geo}; bad values exit 2.
"""
import argparse
import math
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
CASES = os.path.dirname(HERE)
GAMMA_W = 9810.0
NU = 0.45        # Table 8: K with ν = 0.45
N_POR = 0.16     # Table 8: K_n with n = 0.16

# Table 8 (tables.md): N, γt kN/m³, φ°, c kPa, σ'v kPa, G MPa, K MPa, τf kPa, R_L20, α, β, K_n MN/m
T8 = {
    1: dict(name="Embankment-A", N=3, gt=16.7, phi=30.0, c=None, sv=48.4, G=31.92, K=308.59, tf=28.0, RL=None, a=None, b=None, Kn=319.91),
    2: dict(name="Embankment-B", N=3, gt=18.6, phi=30.0, c=None, sv=109.1, G=35.68, K=344.89, tf=63.0, RL=0.19, a=0.07, b=0.21, Kn=357.56),
    3: dict(name="Sand", N=9, gt=18.6, phi=35.4, c=None, sv=154.1, G=71.12, K=687.51, tf=109.5, RL=0.24, a=0.07, b=0.19, Kn=712.77),
    4: dict(name="Clay", N=3, gt=16.2, phi=None, c=52.0, sv=198.9, G=30.98, K=299.47, tf=52.0, RL=None, a=None, b=None, Kn=310.47),
    5: dict(name="Clay", N=2, gt=16.2, phi=None, c=65.7, sv=223.1, G=24.01, K=232.13, tf=65.7, RL=None, a=None, b=None, Kn=240.67),
    6: dict(name="Clay", N=2, gt=16.2, phi=None, c=89.3, sv=247.4, G=24.01, K=232.13, tf=89.3, RL=None, a=None, b=None, Kn=240.67),
    7: dict(name="Clay", N=4, gt=16.2, phi=None, c=112.8, sv=271.6, G=37.12, K=358.85, tf=112.8, RL=None, a=None, b=None, Kn=372.01),
    8: dict(name="Clay", N=5, gt=16.2, phi=None, c=143.2, sv=293.9, G=42.70, K=412.80, tf=143.2, RL=None, a=None, b=None, Kn=427.95),
}
# Table 7: improved ground (DMM). strength kPa, area ratio. Land side: rows 4/5 (50 %, 147.2 kPa).
DMM_STRENGTH_100 = 294.3e3   # Pa, the fully treated column (area ratio 100 %)
T7 = {3: (1.00, 294.3e3), 4: (0.50, 147.2e3), 5: (0.50, 147.2e3)}
E_PER_QU = 1000.0            # decisions.md F: small-strain E ≈ 1000·q_u of the treated soil

# Table 6: steel pipe pile (per metre of dike)
PILE = dict(L=18.0, D=1.0, E=2.06e11, I=5.69e-3, A=5.79e-2)

# pieces of geometry.geo → (Table 8 layer, zone) ; zone: None, "dmm" (river side), "land"
PIECES = {
    "L8_clay": (8, None), "L7_clay": (7, None), "L6_clay": (6, None),
    "L5_clay_river": (5, None), "DMM_L5": (5, "dmm"), "L5_clay": (5, None), "LAND_L5": (5, "land"), "L5_clay_land": (5, None),
    "L4_clay_river": (4, None), "DMM_L4": (4, "dmm"), "L4_clay": (4, None), "LAND_L4": (4, "land"), "L4_clay_land": (4, None),
    "L3_sand_river": (3, None), "DMM_L3": (3, "dmm"), "L3_sand": (3, None), "LAND_L3": (3, "land"), "L3_sand_land": (3, None),
    "L2_embB": (2, None), "LAND_L2": (2, "land"), "L2_embB_land": (2, None),
    "L1_embA": (1, None),
}

def elastic_E(G):
    return 2 * G * (1 + NU)

def moduli_from_E(E):
    G = E / (2 * (1 + NU))
    K = E / (3 * (1 - 2 * NU))
    Kn = math.pi / 4 * (1 + N_POR) * (K + 4 * G / 3)   # Table 8's K_n formula
    return G, K, Kn

def strength_of(ratio, layer, zone):
    """Homogenised strength of a zone with area ratio `ratio`: Table 7's printed value where the ratio is Table
    7's for that layer (147.2 kPa at 50 %, 294.3 kPa at 100 %), else ratio × 294.3 kPa (Table 7's 147.2 kPa is
    0.5 × 294.3 = 147.15 rounded: the printed composite is the area-weighted column strength)."""
    r7, s7 = T7.get(layer, (0.50, 147.2e3)) if zone == "dmm" else (0.50, 147.2e3)
    if abs(ratio - r7) < 1e-12:
        return s7
    if abs(ratio - 0.5) < 1e-12:
        return 147.2e3
    if abs(ratio - 1.0) < 1e-12:
        return DMM_STRENGTH_100
    return ratio * DMM_STRENGTH_100

# LAYOUT: None for the four paper models; else the improved zones of one layout (make_cases.py layout ...):
# dict(river={layer: ratio}, land={layer: ratio}, pile=bool, ...). Set by main() before writing a layout.
LAYOUT = None

def treatment(piece, model):
    """(area ratio, strength) of an improved piece, or None where the piece is untreated soil."""
    layer, zone = PIECES[piece]
    if LAYOUT is not None:
        zones = {"dmm": LAYOUT["river"], "land": LAYOUT["land"]}.get(zone, {})
        return (zones[layer], strength_of(zones[layer], layer, zone)) if layer in zones else None
    if zone == "dmm" and model in ("dmm_pile", "dmm_pile_landside"):
        return T7[layer]
    if zone == "land" and model == "dmm_pile_landside":
        return (0.50, 147.2e3)   # land side: Table 7 rows 4/5
    return None

def improved(layer, ratio, strength):
    """DMM material in Table 8 layer `layer` with area ratio `ratio` and (homogenised) strength; stiffness
    area-weighted between the treated column (E = 1000·q_u with q_u = 294.3 kPa) and the untreated layer."""
    E_treated = E_PER_QU * DMM_STRENGTH_100
    E = ratio * E_treated + (1 - ratio) * elastic_E(T8[layer]["G"] * 1e6)
    G, K, Kn = moduli_from_E(E)
    return dict(ratio=ratio, strength=strength, E=E, G=G, K=K, Kn=Kn)

def fmt(v):
    s = f"{v:.6g}".replace("e+0", "e").replace("e+", "e")
    return s if ("." in s or "e" in s) else s + ".0"

ROLLING_FRICTION = 0.2   # docs/dem.md: the recommended μ_r for the dike soils (round discs; a deviation from the paper)

def material(piece, model):
    layer, zone = PIECES[piece]
    t = T8[layer]
    tr = treatment(piece, model)
    lines = [f"[materials.{piece}]", f'group = "{piece}"']
    if tr is not None:
        d = improved(layer, *tr)
        lines[0] += f"   # {'Table 7' if LAYOUT is None else 'layout'}: improved ground in layer {layer} ({'river side' if zone == 'dmm' else 'land side'}), area ratio {d['ratio']:.0%}, strength {d['strength'] / 1e3:.1f} kPa"
        lines += [
            'law = "iwan_clay"          # non-liquefiable, strength S·T independent of the pore pressure (README: DMM)',
            f"unit_weight_N_per_m3 = {fmt(t['gt'] * 1e3)}",
            "radius_m = 0.30", f"porosity = {N_POR}", f"rolling_friction = {ROLLING_FRICTION}",
            f"kn_N_per_m = {fmt(d['Kn'])}         # (π/4)(1+n)(K+4G/3), E = {d['E'] / 1e6:.1f} MPa (area-weighted), ν = {NU}",
            f"G_Pa = {fmt(d['G'])}", f"K_Pa = {fmt(d['K'])}",
            f"tau_max_Pa = {fmt(d['strength'])}",
            f"sigma_ini_Pa = {fmt(t['sv'] * 1e3)}",
            "phi_deg = 0.0", f"c_Pa = {fmt(d['strength'])}",
        ]
        return "\n".join(lines)
    lines[0] += f"   # Table 8 No. {layer} {t['name']} (N = {t['N']})"
    if layer == 1:
        law = 'iwan_dry"           # above the water table: no pore pressure'
    elif t["RL"] is not None:
        law = 'iwan_sand"'
    else:
        law = 'iwan_clay"'
    lines += [f'law = "{law}', f"unit_weight_N_per_m3 = {fmt(t['gt'] * 1e3)}", "radius_m = 0.30", f"porosity = {N_POR}",
              f"rolling_friction = {ROLLING_FRICTION}",
              f"kn_N_per_m = {fmt(t['Kn'] * 1e6)}", f"G_Pa = {fmt(t['G'] * 1e6)}", f"K_Pa = {fmt(t['K'] * 1e6)}",
              f"tau_max_Pa = {fmt(t['tf'] * 1e3)}", f"sigma_ini_Pa = {fmt(t['sv'] * 1e3)}"]
    if t["RL"] is not None:
        lines += [f"alpha = {t['a']}", f"beta = {t['b']}", f"R_L20 = {t['RL']}"]
    if t["phi"] is not None:
        lines += [f"phi_deg = {t['phi']}"]
    else:
        lines += ["phi_deg = 0.0", f"c_Pa = {fmt(t['c'] * 1e3)}"]
    return "\n".join(lines)

MOTIONS = {
    "yodo": dict(suffix="", text='''[motion]
kind = "file"
file = "${RYUDO_SHARED}/data/ground_motions/eqsig_test_motion/test_motion_dt0p01.txt"
format = "eqsig"
units = "m/s2"
window_s = 25.0             # the 25 s window of maximum Arias intensity
window_start_s = -1.0
scale_to_pga_m_per_s2 = 1.38
polarity = 1                # +x = toward the land side
baseline = "cubic"
stand_in = true
stand_in_for = "the paper's Yodo-gawa record at G.L. -30 m near Takami (1995 Hyogoken-Nambu, 25 s, peak about -138 gal)"'''),
    "kobe": dict(suffix="_kobe", text='''[motion]
kind = "file"
file = "${RYUDO_SHARED}/data/ground_motions/kobe_1995/NIS090.AT2"
format = "at2"
units = "g"
window_s = 25.0             # the 25 s window of maximum Arias intensity
window_start_s = -1.0
scale_to_pga_m_per_s2 = 7.17
polarity = 1                # +x = toward the land side
baseline = "cubic"
stand_in = true
stand_in_for = "the paper's Kobe Port Island G.L. -83 m record (1995 Hyogoken-Nambu, peak about 717 gal)"'''),
}

MODELS = {
    "existing": "(a) existing: thin sheet piles in front of the revetment only",
    "pile": "(b) steel pipe pile (Table 6) at the river-side toe, behind the sheet pile",
    "dmm_pile": "(c) improved ground (DMM, Table 7) on the river side with the steel pipe pile",
    "dmm_pile_landside": "(d) (c) plus improved ground on the land side (Figure 24, Table 7 rows 4-5)",
}

# Trench fill at install (piles.*.trench_fill_radius, docs/piles.md "The slot around the pile"): the
# smallest fill disc is 0.5 R̄ instead of the default 0.3 R̄. dt ∝ the smallest radius: with 0.3 the full
# cases drop from dt = 1.40e-4 s to 5.35e-5 s (2.6× the steps of the existing model, measured on
# nakagawa_pile at 12b6718); with 0.5 the step is 0.6 × (1.67× the steps). docs/piles.md, single pile: 0.5 R̄
# leaves a mean proxy–soil gap of 0.048 / 0.023 m (front/back) against 0.012 / 0.015 m with 0.3 R̄.
TRENCH_FILL_RADIUS = 0.5

# The existing sheet pile (decisions.md F): steel sheet pile U-type III per metre of wall, JIS A 5528 section
# table (per metre of wall: A = 191.0 cm²/m, I = 16 800 cm⁴/m, Z = 1 340 cm³/m; type II: 153.0 cm²/m,
# 8 740 cm⁴/m, 874 cm³/m), steel SY295 (JIS A 5523/5528), E = 2.0e5 N/mm² (the sheet-pile design value).
# A beam pile on the old wall line x = 25 from A.P. 0.0 to A.P. -10.0 (geometry.geo curve sheet_pile), head
# and tip free (the tip is embedded 5.6 m below the riverbed). Proxy radius 0.15 m: the interlocked U-III wall
# is 2 × 125 mm deep, so its proxies (diameter 0.30 m) are about that thick, and they stand 0.30 m apart,
# less than the smallest soil disc's diameter (0.50 m), so no disc passes between them. install = packed:
# the proxies are fixed discs while the soil is packed and settled, so the 4.4 m revetment face stands on
# them through settling (a beam installed after settling could not hold it; README).
SHEET = {
    "u3": dict(I=1.68e-4, Z=1.34e-3, A=1.91e-2, text="U-type III"),
    "u2": dict(I=8.74e-5, Z=8.74e-4, A=1.53e-2, text="U-type II (sensitivity)"),
}
SHEET_FORM = "u3"            # u3 | u2 | rigid (make_cases.py --sheet-pile)
SHEET_PROXY_R = 0.15
SHEET_E = 2.0e11

def sheet_block():
    d = SHEET[SHEET_FORM]
    return f'''[piles.sheet]   # the existing sheet pile, steel sheet pile {d["text"]} (JIS A 5528), SY295, per metre of wall
axis = [[25.0, 27.4], [25.0, 17.4]]   # A.P. 0.0 to A.P. -10.0 on the old wall line (geometry.geo curve sheet_pile)
proxy_radius_m = {SHEET_PROXY_R}        # thin: 2 × 125 mm profile depth; 0.30 m spacing < smallest soil disc diameter (make_cases.py)
E_Pa = {fmt(SHEET_E)}
I_m4_per_m = {d["I"]}
A_m2_per_m = {d["A"]}
Z_m3_per_m = {d["Z"]}
grade = "SY295"             # steel sheet pile (JIS A 5523/5528): allowable 180 N/mm² normal, 270 N/mm² seismic
head = "free"
tip = "free"
install = "packed"          # fixed discs through packing and settling: they hold the revetment face'''

def pile_block(reduced=False):
    Z = PILE["I"] / (PILE["D"] / 2)
    x, head, tip = 26.5, 27.4, 27.4 - PILE["L"]
    return f'''[piles.pipe]   # Table 6: L = {PILE["L"]} m, D = {PILE["D"]} m, EI = {PILE["E"] * PILE["I"] / 1e6:.4g} MN·m²/m, A = {PILE["A"]} m²/m
axis = [[{x}, {head}], [{x}, {tip:.1f}]]   # A.P. 0.0 to A.P. -18.0, 1.5 m behind the sheet pile (decisions.md F)
proxy_radius_m = {PILE["D"] / 2}
E_Pa = {fmt(PILE["E"])}
I_m4_per_m = {PILE["I"]}
A_m2_per_m = {PILE["A"]}
Z_m3_per_m = {Z:.6g}         # I/(D/2)
grade = "SKY400"            # SKY400 and SKY490 are both checked (summary.json)
head = "free"
tip = "free"''' + ("" if reduced else f"""
trench_fill_radius = {TRENCH_FILL_RADIUS}   # smallest fill disc / R̄ (default 0.3): 1.67× the steps instead of 2.6× (make_cases.py)""")

# DMM bonds (dem::Model::bond_pairs through a bond modifier of the pile extension): shear strength = the
# Table 7 strength, tensile = 0.15 × it (decisions.md F), bond normal stiffness 0.1 × the zone's K_n (the
# bonds carry the cohesion and tension; the contact law keeps the zone's stiffness). Homogenised.
DMM_BONDS = True
BOND_TENSILE_FRACTION = 0.15
BOND_STIFFNESS_FRACTION = 0.1

def dmm_bond_blocks(model):
    out = []
    for piece, (layer, zone) in PIECES.items():
        tr = treatment(piece, model)
        if tr is None:
            continue
        d = improved(layer, *tr)
        out += [f"[modifiers.bond_{piece}]   # improved ground as a homogenised bonded zone (README: DMM)",
                'kind = "bond"', f'group = "{piece}"', "include_pile = false",
                f"bond_shear_Pa = {fmt(d['strength'])}",
                f"bond_tensile_Pa = {fmt(BOND_TENSILE_FRACTION * d['strength'])}",
                f"bond_kn_N_per_m = {fmt(BOND_STIFFNESS_FRACTION * d['Kn'])}", ""]
    return out

REDUCED_R = 0.75   # m: the reduced cases (tests) use discs 2.5× larger (≈ 1 300 discs) and a short shake

def case_text(model, motion, reduced=False):
    m = MOTIONS[motion]
    name = f"nakagawa_{model}{m['suffix']}" + ("_reduced" if reduced else "") + ("" if SHEET_FORM == "u3" else f"_{SHEET_FORM}")
    out = [f"# Naka-gawa river dike {MODELS[model] if model in MODELS else LAYOUT['text']}.",
           f"# Written by cases/nakagawa_common/make_cases.py (edit that, not this file). Section: sections.md §4;",
           "# ground: Table 8; improved ground: Table 7; pile: Table 6. Every assumption: cases/nakagawa_common/README.md.",
           "schema = 1", "", "[run]", f'name = "{name}"', "seed = 1", "",
           "[geometry]", 'kind = "gmsh"', 'file = "../nakagawa_common/geometry.geo"',
           ('walls = ["base", "left", "right", "sheet_pile"]   # the existing sheet pile as a rigid wall (make_cases.py --sheet-pile rigid)'
            if SHEET_FORM == "rigid" else
            'walls = ["base", "left", "right"]   # the existing sheet pile is the beam pile [piles.sheet] (README)'),
           'base = "base"',
           "# river level = water table under the crest = top of Embankment-B (A.P. +1.2); land side at the ground (A.P. 0.0)",
           "water_table = [[0.0, 28.6], [45.0, 28.6], [59.0, 27.4], [100.0, 27.4]]", ""]
    for piece in PIECES:
        mt = material(piece, model)
        if reduced:
            mt = mt.replace("radius_m = 0.30", f"radius_m = {REDUCED_R}")
        out += [mt, ""]
    if reduced:
        out += ["[stages.settle]", "tolerance = 2e-2             # reduced: a short settle (not an equilibrium state)", "t_max_s = 6.0", "",
                "[stages.shake]", 'rough_base = "fixed"', "duration_s = 0.5", ""]
    else:
        out += ["[stages.settle]", "tolerance = 1e-3", "t_max_s = 30.0", "",
                "[stages.shake]", 'rough_base = "fixed"        # the lowest disc layer follows the base (decisions.md E)',
                'local_damping = 0.157       # ≈ 5 % small-strain damping (D = α_L/π): Masing loops give none at small strain (docs/effective-stress.md §9)', ""]
    out += [m["text"], ""]
    if (model != "existing") if LAYOUT is None else LAYOUT["pile"]:
        out += [pile_block(reduced), ""]   # [piles.pipe] first: pile 0 (the summary's pile_* keys) is the pipe pile
    if SHEET_FORM != "rigid":
        out += [sheet_block(), ""]
    if DMM_BONDS:
        out += dmm_bond_blocks(model)
    out += ["[outputs]", f"vtu_interval_s = {0.25 if reduced else 1.0}", "history_interval_s = 0.01",
            "crest = [39.0, 45.0]        # the crest (6 m wide, centre x = 42)",
            "H_m = 7.0                   # crest minus land-side ground (decisions.md F), not the 8.6 m embankment column", ""]
    return name, "\n".join(out)

def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)

# Layouts (issue #9 item 6): depth of an improved zone by the Table 8 layers it treats (the geometry's pieces
# are cut at the layer boundaries only). River side: from the riverbed A.P. -4.4; land side: from the
# land-side ground A.P. 0.0 (Emb-B fill under the land, then sand 3, clays 4 and 5).
RIVER_DEPTHS = {4.6: [3], 8.4: [3, 4], 12.2: [3, 4, 5]}
LAND_DEPTHS = {1.6: [2], 9.0: [2, 3], 12.8: [2, 3, 4], 16.6: [2, 3, 4, 5]}

def layout_error(option, value, expected):
    print(f"error: make_cases.py layout: {option} = {value!r}: expected {expected}", file=sys.stderr)
    sys.exit(2)

def layers_for(option, depth, table):
    for d, layers in table.items():
        if abs(depth - d) < 1e-6:
            return layers
    layout_error(option, depth, "one of " + ", ".join(f"{d:g}" for d in table) + " m (the zone ends on a Table 8 layer boundary)")

def ratios_for(option, text, layers, default):
    if text is None:
        return {L: default(L) for L in layers}
    try:
        vals = [float(v) for v in text.split(",")]
    except ValueError:
        layout_error(option, text, "comma-separated area ratios in (0, 1]")
    if len(vals) == 1:
        vals = vals * len(layers)
    if len(vals) != len(layers) or not all(0 < v <= 1 for v in vals):
        layout_error(option, text, f"one area ratio in (0, 1], or {len(layers)} (one per treated layer {layers}), each in (0, 1]")
    return dict(zip(layers, vals))

def write_layout(argv):
    """make_cases.py layout NAME [options]: one improved-ground layout as cases/nakagawa_layouts/NAME/
    (case.toml with the Yodo-gawa input, case_kobe.toml with the Kobe input, geometry.geo)."""
    global LAYOUT
    ap = argparse.ArgumentParser(prog="make_cases.py layout", description=write_layout.__doc__)
    ap.add_argument("name", help="layout name (letters, digits, _ and -): run name nakagawa_layout_NAME[_kobe]")
    ap.add_argument("--width", type=float, default=8.0, help="river-side zone width (m), x = 25 - W .. 25 (default 8)")
    ap.add_argument("--depth", type=float, default=12.2, help="river-side zone depth below the riverbed (m): 4.6, 8.4 or 12.2 (default, Table 7)")
    ap.add_argument("--ratio", default=None, help="river-side area ratios, one or one per treated layer from the top (default Table 7: 1.0,0.5,0.5)")
    ap.add_argument("--land-width", type=float, default=0.0, help="land-side zone width (m) centred on the land-side toe x = 59 (default 0: none)")
    ap.add_argument("--land-depth", type=float, default=16.6, help="land-side zone depth below A.P. 0.0 (m): 1.6, 9.0, 12.8 or 16.6 (default, Figure 24)")
    ap.add_argument("--land-ratio", default=None, help="land-side area ratios (default Table 7 rows 4/5: 0.5)")
    ap.add_argument("--no-river", action="store_true", help="no river-side zone (e.g. land side only)")
    ap.add_argument("--no-pile", action="store_true", help="without the steel pipe pile (Table 6)")
    ap.add_argument("--reduced", action="store_true", help="R = 0.75 m and a 0.5 s shake (a quick check, not a result)")
    a = ap.parse_args(argv)
    if not re.fullmatch(r"[A-Za-z0-9_\-]+", a.name):
        layout_error("NAME", a.name, "letters, digits, _ and - only")
    if not (0.6 <= a.width <= 24.0):
        layout_error("--width", a.width, "0.6 to 24 m (between x = 1 and the sheet pile x = 25)")
    if a.land_width != 0.0 and not (0.6 <= a.land_width <= 28.0):
        layout_error("--land-width", a.land_width, "0 (none) or 0.6 to 28 m (centred on the land-side toe x = 59)")
    river = {} if a.no_river else ratios_for("--ratio", a.ratio, layers_for("--depth", a.depth, RIVER_DEPTHS), lambda L: T7[L][0])
    land = {} if a.land_width == 0.0 else ratios_for("--land-ratio", a.land_ratio, layers_for("--land-depth", a.land_depth, LAND_DEPTHS), lambda L: 0.5)
    desc = []
    if river:
        desc.append(f"river-side improved ground x = {25 - a.width:g}-25 m, {a.depth:g} m below the riverbed, area ratio "
                    + "/".join(f"{river[L]:.0%}" for L in sorted(river)) + " in layers " + ",".join(map(str, sorted(river))))
    if land:
        desc.append(f"land-side improved ground x = {59 - a.land_width / 2:g}-{59 + a.land_width / 2:g} m, {a.land_depth:g} m below A.P. 0.0, "
                    "area ratio " + "/".join(f"{land[L]:.0%}" for L in sorted(land)) + " in layers " + ",".join(map(str, sorted(land))))
    desc.append("steel pipe pile (Table 6)" if not a.no_pile else "no pipe pile")
    LAYOUT = dict(river=river, land=land, pile=not a.no_pile, text=f"layout {a.name}: " + "; ".join(desc))
    folder = os.path.join(CASES, "nakagawa_layouts", a.name)
    os.makedirs(folder, exist_ok=True)
    geo = os.path.join(folder, "geometry.geo")
    land_w = a.land_width if a.land_width else 8.0   # no land zone: the pieces stay where the paper models have them
    r = subprocess.run([sys.executable, os.path.join(HERE, "make_geometry.py"), "--dmm-width", f"{a.width:g}",
                        "--land-width", f"{land_w:g}", "-o", geo], capture_output=True, text=True)
    if r.returncode != 0:
        sys.stderr.write(r.stderr)
        sys.exit(r.returncode)
    for motion, m in MOTIONS.items():
        name, text = case_text(f"layout_{a.name}", motion, reduced=a.reduced)
        text = text.replace('file = "../nakagawa_common/geometry.geo"', 'file = "geometry.geo"')
        if a.reduced:
            text = text.replace("# Naka-gawa river dike", "# REDUCED (a quick check): Naka-gawa river dike", 1)
        write(os.path.join(folder, f"case{m['suffix']}.toml"), text)
        print("wrote", os.path.relpath(os.path.join(folder, f"case{m['suffix']}.toml"), os.path.dirname(CASES)), f"({name})")
    print(LAYOUT["text"])

# Improved ground as a modifier of one settled state (#21 item 2; coupling/improve.cpp): the base is model (b) (the
# pipe pile, every piece its Table 8 layer), plus improved materials with no packing region (group = "") and one
# `kind = "improve"` modifier per treated layer whose polygon is the zone; a layout is a set of overrides of the
# modifiers only, so every layout of one packing seed branches from one settled state. `make_cases.py branch` writes
# cases/nakagawa_layouts/dmm_branch_base{,_reduced}.toml and the sweep files dmm_layouts_branch.toml (the study)
# and pilot_branch_reduced.toml (the reduced pilot).
RIVER_Y = {3: (18.4, 23.0), 4: (14.6, 18.4), 5: (10.8, 14.6)}            # river side: sand 3, clays 4 and 5 (y, m)
LAND_Y = {2: (25.8, 27.4), 3: (18.4, 25.8), 4: (14.6, 18.4), 5: (10.8, 14.6)}  # land side below A.P. 0.0
ZONE_X = (17.0, 25.0)        # Table 7's river-side zone: 8 m wide, ending at the sheet pile x = 25
LAND_X = (55.0, 63.0)        # Figure 24's land-side zone: 8 m about the land-side toe x = 59
SPARE_RATIOS = (0.3, 1.0)    # clays 4 and 5 at these area ratios too (the ratio variants)

def imp_name(layer, ratio, zone):
    return f"IMP_{'LAND_' if zone == 'land' else ''}L{layer}_r{round(ratio * 100)}"

def imp_material(layer, ratio, zone, reduced):
    t = T8[layer]
    d = improved(layer, ratio, strength_of(ratio, layer, "dmm" if zone == "dmm" else "land"))
    return "\n".join([
        f"[materials.{imp_name(layer, ratio, zone)}]   # improved ground in layer {layer} ({'river' if zone == 'dmm' else 'land'} side), "
        f"area ratio {ratio:.0%}, strength {d['strength'] / 1e3:.1f} kPa: an improve modifier's target",
        'group = ""                 # no packing region of its own: the discs inside a zone take it after settling',
        'law = "iwan_clay"          # non-liquefiable, strength S·T independent of the pore pressure (README: DMM)',
        f"unit_weight_N_per_m3 = {fmt(t['gt'] * 1e3)}",
        f"radius_m = {REDUCED_R if reduced else 0.30}", f"porosity = {N_POR}", f"rolling_friction = {ROLLING_FRICTION}",
        f"kn_N_per_m = {fmt(d['Kn'])}         # (π/4)(1+n)(K+4G/3), E = {d['E'] / 1e6:.1f} MPa (area-weighted), ν = {NU}",
        f"G_Pa = {fmt(d['G'])}", f"K_Pa = {fmt(d['K'])}", f"tau_max_Pa = {fmt(d['strength'])}",
        f"sigma_ini_Pa = {fmt(t['sv'] * 1e3)}      # the host layer's", "phi_deg = 0.0", f"c_Pa = {fmt(d['strength'])}", ""])

def poly(x0, x1, y0, y1):
    return f"[[{x0:g}, {y0:g}], [{x1:g}, {y0:g}], [{x1:g}, {y1:g}], [{x0:g}, {y1:g}]]"

def bond_keys(layer, ratio, zone):
    d = improved(layer, ratio, strength_of(ratio, layer, "dmm" if zone == "dmm" else "land"))
    return {"material": f'"{imp_name(layer, ratio, zone)}"', "bond_shear_Pa": fmt(d["strength"]),
            "bond_tensile_Pa": fmt(BOND_TENSILE_FRACTION * d["strength"]), "bond_kn_N_per_m": fmt(BOND_STIFFNESS_FRACTION * d["Kn"])}

def imp_modifier(name, layer, ratio, zone, x, y, enabled):
    out = [f"[modifiers.{name}]   # {'river' if zone == 'dmm' else 'land'}-side improved ground in layer {layer}, area ratio {ratio:.0%}",
           'kind = "improve"', f"polygon = {poly(x[0], x[1], *y)}"]
    out += [f"{k} = {v}" for k, v in bond_keys(layer, ratio, zone).items()]
    if not enabled:
        out.append("enabled = false            # model (d)'s land side: the `landside` variant switches it on")
    return "\n".join(out + [""])

def branch_base_text(reduced):
    global LAYOUT
    LAYOUT = None
    _, text = case_text("pile", "yodo", reduced=reduced)
    name = "nakagawa_dmm_branch" + ("_reduced" if reduced else "")
    text = re.sub(r'name = "nakagawa_pile[a-z_]*"', f'name = "{name}"', text, count=1)
    head = ("# Naka-gawa river dike (c) as a branch base: model (b)'s section (the pipe pile, every piece its Table 8 layer), the\n"
            "# improved ground of Table 7 as `kind = \"improve\"` modifiers applied after settling (coupling/improve.cpp), so\n"
            "# every layout of one packing seed branches from one settled state (dmm_layouts_branch.toml).")
    if reduced:
        head = "# REDUCED (a quick check): R = 0.75 m, a 0.5 s shake.\n" + head
    text = re.sub(r"^# Naka-gawa river dike .*\n", head + "\n", text, count=1)
    text = text.replace('file = "../nakagawa_common/geometry.geo"', 'file = "../nakagawa_common/geometry.geo"')
    out = [text, "# ---- improved ground (#21 item 2): materials with no packing region, and the zones as modifiers ----", ""]
    for L in (3, 4, 5):
        for r in sorted({T7[L][0], *((SPARE_RATIOS) if L != 3 else ())}):
            out.append(imp_material(L, r, "dmm", reduced))
    for L in (2, 3, 4, 5):
        out.append(imp_material(L, 0.5, "land", reduced))
    for L in (3, 4, 5):
        out.append(imp_modifier(f"dmm_L{L}", L, T7[L][0], "dmm", ZONE_X, RIVER_Y[L], True))
    for L in (2, 3, 4, 5):
        out.append(imp_modifier(f"land_L{L}", L, 0.5, "land", LAND_X, LAND_Y[L], False))
    return "\n".join(out)

def branch_variants():
    """(label, overrides, comment) of the layouts: model (c) and its variations, as modifier overrides only."""
    def width(w):
        return [f"modifiers.dmm_L{L}.polygon={poly(25.0 - w, 25.0, *RIVER_Y[L])}" for L in (3, 4, 5)]
    def ratio(r):
        return [f"modifiers.dmm_L{L}.{k}={v}" for L in (4, 5) for k, v in bond_keys(L, r, "dmm").items()]
    def walls(r):   # layers 4-5 as walls of the treated soil (the 100 % material) at area ratio r (coupling/improve.cpp)
        return ratio(1.0) + [f"modifiers.dmm_L{L}.{k}={v}" for L in (4, 5)
                             for k, v in (("area_ratio", r), ("pattern", '"walls"'), ("wall_width_m", WALL_WIDTH))]
    off = lambda layers, side="dmm": [f"modifiers.{side}_L{L}.enabled=false" for L in layers]
    return [
        ("table7", [], "model (c): 8 m wide, 12.2 m deep, area ratios 100/50/50 %"),
        ("none", off((3, 4, 5)), "no improvement: model (b), the reference every zone is measured against"),
        ("width4", width(4.0), "river-side zone 4 m wide (x = 21-25)"),
        ("width12", width(12.0), "12 m wide (x = 13-25)"),
        ("depth8", off((5,)), "layers 3-4 only (8.4 m)"),
        ("depth5", off((4, 5)), "the sand (layer 3) only (4.6 m)"),
        ("ratio30", ratio(0.3), "area ratios 100/30/30 %"),
        ("ratio100", ratio(1.0), "100 % in every treated layer"),
        ("landside", [f"modifiers.land_L{L}.enabled=true" for L in (2, 3, 4, 5)], "+ the land-side zone: model (d)"),
        ("walls50", walls(0.5), f"layers 4-5 at 50 % as walls of the treated soil ({walls_text(0.5)}), not smeared"),
        ("walls30", walls(0.3), f"layers 4-5 at 30 % as walls of the treated soil ({walls_text(0.3)})"),
    ]

def walls_text(r):
    """The walls coupling/improve.cpp lays out over the 8 m zone: n = the integer nearest r W / WALL_WIDTH, each r W / n wide."""
    W = ZONE_X[1] - ZONE_X[0]
    n = max(1, math.floor(r * W / WALL_WIDTH + 0.5))
    return f"{n} walls {r * W / n:.2f} m wide at {W / n:.2f} m"

# The walls variants (full section only: radius_m = 0.30 m, walls and gaps >= 4 radius_m = 1.2 m; the reduced section's
# 0.75 m discs would need 3 m walls): wall_width_m, the count of walls over the 8 m zone nearest area_ratio × 8 / 1.2.
WALL_WIDTH = 1.2
WALL_LABELS = ("walls50", "walls30")

def toml_str(s):
    if '"' in s and "'" in s:
        return "'" * 3 + s + "'" * 3   # a multi-line literal string: holds both quotes
    return "'" + s + "'" if '"' in s else '"' + s + '"'

def variant_lines(labels):
    out = []
    for label, sets, comment in branch_variants():
        if label not in labels:
            continue
        out.append(f"  {{ label = \"{label}\", set = [{', '.join(toml_str(x) for x in sets)}] }},   # {comment}")
    return out

KOBE_SET = ['motion.file="${RYUDO_SHARED}/data/ground_motions/kobe_1995/NIS090.AT2"', 'motion.format="at2"', 'motion.units="g"',
            "motion.scale_to_pga_m_per_s2=7.17",
            "motion.stand_in_for=\"the paper's Kobe Port Island G.L. -83 m record (1995 Hyogoken-Nambu, peak about 717 gal)\""]

def sweep_lines(name, base, labels, seeds=(1, 2, 3), sets=()):
    """The body of a branch sweep file: base case `base`, the layouts `labels` × both inputs × `seeds`, every axis branched;
    `sets`: overrides for every row (sweep.set)."""
    return ["schema = 1", "", "[sweep]", f'name = "{name}"', f'cases = ["{base}"]', 'case_labels = ["c"]',
            f"seeds = [{', '.join(str(x) for x in seeds)}]", "threads_per_run = 1"] + \
           ([f"set = [{', '.join(toml_str(x) for x in sets)}]"] if sets else []) + ["", "[axes.layout]", "branch = true", "variants = ["] + variant_lines(labels) + \
           ["]", "", "[axes.input]", "branch = true", "variants = [", '  { label = "yodo", set = [] },',
            "  { label = \"kobe\", set = [" + ", ".join(toml_str(x) for x in KOBE_SET) + "] },", "]", ""]

def write_branch(argv):
    if argv:
        print(f"error: make_cases.py branch: arguments {' '.join(argv)!r}: expected none", file=sys.stderr)
        sys.exit(2)
    folder = os.path.join(CASES, "nakagawa_layouts")
    for reduced in (False, True):
        path = os.path.join(folder, "dmm_branch_base" + ("_reduced" if reduced else "") + ".toml")
        write(path, branch_base_text(reduced))
        print("wrote", os.path.relpath(path, os.path.dirname(CASES)))
    all_labels = [v[0] for v in branch_variants()]
    study = ["# The DMM-layout study as layouts of one settled state (#21 items 2 and 5; written by make_cases.py branch, edit that):",
             "# model (c) against no improvement, widths 4/12 m, depths 8.4/4.6 m, area ratios 30/100 % (smeared into the",
             "# material), 50/30 % as walls of the treated soil (area_ratio, pattern = \"walls\"), + the land side, under",
             "# both inputs, three packing seeds. Every layout is a set of overrides of the improve modifiers of",
             "# dmm_branch_base.toml (coupling/improve.cpp: the settled discs inside each zone take the improved material and",
             "# are bonded), so every row of one seed branches from one settled state: 3 settle runs for 66 rows (`sweep plan`",
             "# says so), and a layout difference is paired by seed (`ryudo compare`). Uncalibrated ground (docs/nakagawa.md).",
             "#   ryudo sweep plan cases/nakagawa_layouts/dmm_layouts_branch.toml --out OUT",
             "#   ryudo sweep run  cases/nakagawa_layouts/dmm_layouts_branch.toml --out OUT -j 2     (or ryudo sweep slurm ... --submit)",
             "#   ryudo compare OUT/nakagawa_dmm_layouts_branch -o OUT/dmm_layouts_branch --reference c-table7-yodo",
             ] + sweep_lines("nakagawa_dmm_layouts_branch", "dmm_branch_base.toml", all_labels)
    write(os.path.join(folder, "dmm_layouts_branch.toml"), "\n".join(study))
    print("wrote cases/nakagawa_layouts/dmm_layouts_branch.toml")
    # the same study on the REDUCED section (a check that every layout runs to the end of its short shake)
    red = ["# The DMM-layout study of dmm_layouts_branch.toml on the REDUCED section (R = 0.75 m, 0.5 s of shaking, uncalibrated",
           "# ground; written by make_cases.py branch): every layout runs to the end of its short shake, paired by seed. Not a",
           "# result, not a ranking (docs/nakagawa.md). Without the walls rows: walls must be 4 radius_m = 3 m wide here.",
           "#   cases/nakagawa_layouts/run_branch.sh reduced OUT build/ryudo -j 1",
           ] + sweep_lines("nakagawa_dmm_layouts_branch_reduced", "dmm_branch_base_reduced.toml",
                           [l for l in all_labels if l not in WALL_LABELS])
    write(os.path.join(folder, "dmm_layouts_branch_reduced.toml"), "\n".join(red))
    print("wrote cases/nakagawa_layouts/dmm_layouts_branch_reduced.toml")
    pilot_labels = ["table7", "none", "width4", "depth5"]
    pilot = ["# A pilot of dmm_layouts_branch.toml on the REDUCED section (R = 0.75 m, 0.5 s of shaking, uncalibrated ground;",
             "# written by make_cases.py branch): model (c), no improvement, the 4 m width and the 4.6 m depth as zones of one",
             "# settled state per seed, both inputs, three seeds: 3 settle runs for 24 rows. A check that the layouts",
             "# branch and the seed statistics pair them, not a result and not a ranking (docs/nakagawa.md).",
             "#   ryudo sweep run cases/nakagawa_layouts/pilot_branch_reduced.toml --out OUT -j 2",
             "#   ryudo compare OUT/nakagawa_pilot_branch_reduced -o OUT/pilot_branch --reference c-table7-yodo",
             ] + sweep_lines("nakagawa_pilot_branch_reduced", "dmm_branch_base_reduced.toml", pilot_labels)
    write(os.path.join(folder, "pilot_branch_reduced.toml"), "\n".join(pilot))
    print("wrote cases/nakagawa_layouts/pilot_branch_reduced.toml")
    # the study run to the end of shaking on the smallest section that still has the zone
    study_labels = ["table7", "none", "width4", "width12", "depth5"]
    study_set = ["stages.settle.tolerance=1e-3", "stages.settle.t_max_s=30", "stages.shake.duration_s=25",
                 "stages.shake.local_damping=0.157", "outputs.vtu_interval_s=1.0"]
    red_study = [
        "# The DMM-layout study a user would run, to the end of shaking, on the smallest section that still has the zone:",
        "# the REDUCED Naka-gawa section (R = 0.75 m, 1,372 discs; the river-side zone is 46-50 discs) with model (c)'s",
        "# Table 7 zone against a narrower (4 m), a wider (12 m) and a shallower (4.6 m: the sand only) zone and no zone,",
        "# as improve zones of one settled state per seed, the full 25 s of each input, five packing seeds. The settle is",
        "# the full section's (tolerance 1e-3, at most 30 s) and so is the shake's local damping (0.157); only the disc",
        "# size is the reduced one. Uncalibrated ground (#20): the table in docs/nakagawa.md is labelled so, not a ranking.",
        "# The inputs are the outermost axis, so the Yodo-gawa rows run first. Written by make_cases.py branch, edit that.",
        "#   ryudo sweep run cases/nakagawa_layouts/dmm_study_reduced.toml --out OUT -j 1 --threads 1",
        "#   ryudo compare OUT/nakagawa_dmm_study_reduced -o OUT/study --reference c-table7-yodo",
        ] + sweep_lines("nakagawa_dmm_study_reduced", "dmm_branch_base_reduced.toml", study_labels, (1, 2, 3, 4, 5), study_set)
    write(os.path.join(folder, "dmm_study_reduced.toml"), "\n".join(red_study))
    print("wrote cases/nakagawa_layouts/dmm_study_reduced.toml")

if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "layout":
        write_layout(sys.argv[2:])
        sys.exit(0)
    if len(sys.argv) > 1 and sys.argv[1] == "branch":
        write_branch(sys.argv[2:])
        sys.exit(0)
    args = sys.argv[1:]
    if len(args) == 2 and args[0] == "--sheet-pile" and args[1] in ("u3", "u2", "rigid"):
        SHEET_FORM = args[1]
    elif args:
        print(f"error: make_cases.py: arguments {' '.join(args)!r}: expected none (the eight cases), '--sheet-pile u3|u2|rigid' "
              "or 'layout NAME [options]' (make_cases.py layout -h)", file=sys.stderr)
        sys.exit(2)
    tag = "" if SHEET_FORM == "u3" else f"_{SHEET_FORM}"
    for model in MODELS:
        for motion, m in MOTIONS.items():
            name, text = case_text(model, motion)
            write(os.path.join(CASES, f"nakagawa_{model}", f"case{m['suffix']}{tag}.toml"), text)
            print("wrote", name)
    if tag:
        sys.exit(0)
    for model in ("existing", "dmm_pile"):   # the reduced (a) and (c) that scripts/test runs end to end
        name, text = case_text(model, "yodo", reduced=True)
        text = text.replace('file = "../nakagawa_common/geometry.geo"', 'file = "geometry.geo"')
        write(os.path.join(HERE, f"reduced_{model}.toml"), text.replace("# Naka-gawa river dike", "# REDUCED (tests): Naka-gawa river dike", 1))
        print("wrote", name)
