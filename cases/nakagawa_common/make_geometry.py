#!/usr/bin/python3
"""Writes geometry.geo: the Naka-gawa section of /work/shared/docs/sections.md §4 as one conforming
gmsh file holding every piece the four models need (existing, pipe pile, DMM + pile, land-side DMM).

Origin at the left base corner, x from the river (left) to the land (right), y = A.P. + 27.4 m.
Each layer is cut at x = 17, 25, 55 and 63 m where the improved zones (Table 7) lie, so every model
uses the same surfaces and only the materials given to them differ. One plane surface per physical
surface (the packer fills the first loop of a physical surface only).
Run: /usr/bin/python3 cases/nakagawa_common/make_geometry.py  (rewrites geometry.geo beside it)
Layouts (make_cases.py layout ...): --dmm-width W (river-side zone x = 25 - W to 25, default 8 m),
--land-width W (land-side zone centred on the land-side toe x = 59, default 8 m), -o PATH (default
geometry.geo beside this script). Bad values exit 2 naming the option.
"""
import argparse
import os
import sys

_ap = argparse.ArgumentParser(description="writes the Naka-gawa geometry (sections.md §4)")
_ap.add_argument("--dmm-width", type=float, default=8.0, help="river-side improved zone width (m), x = 25 - W .. 25")
_ap.add_argument("--land-width", type=float, default=8.0, help="land-side improved zone width (m), centred on x = 59")
_ap.add_argument("-o", "--out", default=None, help="output .geo path (default: geometry.geo beside this script)")
ARGS = _ap.parse_args()
if not (0.6 <= ARGS.dmm_width <= 24.0):   # at least 2 R̄ wide; leaves >= 1 m of untreated ground at the left wall
    print(f"error: --dmm-width {ARGS.dmm_width}: expected 0.6 to 24 m (the zone lies between x = 1 and the sheet pile x = 25)", file=sys.stderr)
    sys.exit(2)
if not (0.6 <= ARGS.land_width <= 28.0):  # stays between the crest's land-side edge x = 45 and the right wall x = 100
    print(f"error: --land-width {ARGS.land_width}: expected 0.6 to 28 m (centred on the land-side toe x = 59)", file=sys.stderr)
    sys.exit(2)

# levels (m): sections.md §4.1
Y = dict(base=0.0, l8=3.2, l7=7.0, l6=10.8, l5=14.6, l4=18.4, bed=23.0, l3=25.8, ground=27.4, wt=28.6, crest=34.4)
W = 100.0
XD0, XD1 = 25.0 - ARGS.dmm_width, 25.0   # river-side DMM zone (default width 8 m: x = 17-25, sections.md §4.2)
XL0, XL1 = 59.0 - ARGS.land_width / 2, 59.0 + ARGS.land_width / 2   # land-side improvement (default 8 m about the toe x = 59)
TOE_R, TOE_L = 25.0, 59.0  # embankment toes (river side at the sheet pile)
CREST = (39.0, 45.0)       # crest 6 m, slopes 1:2
X28_R, X28_L = 27.4, 56.6  # slopes at the water table level y = 28.6

def rect(x0, x1, y0, y1):
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]

surfaces = [  # (physical name, polygon counter-clockwise)
    ("L8_clay", rect(0, W, Y["base"], Y["l8"])),
    ("L7_clay", rect(0, W, Y["l8"], Y["l7"])),
    ("L6_clay", rect(0, W, Y["l7"], Y["l6"])),
]
for lay, y0, y1 in (("L5", Y["l6"], Y["l5"]), ("L4", Y["l5"], Y["l4"])):
    surfaces += [
        (f"{lay}_clay_river", rect(0, XD0, y0, y1)),
        (f"DMM_{lay}", rect(XD0, XD1, y0, y1)),
        (f"{lay}_clay", rect(XD1, XL0, y0, y1)),
        (f"LAND_{lay}", rect(XL0, XL1, y0, y1)),
        (f"{lay}_clay_land", rect(XL1, W, y0, y1)),
    ]
surfaces += [
    ("L3_sand_river", rect(0, XD0, Y["l4"], Y["bed"])),
    ("DMM_L3", rect(XD0, XD1, Y["l4"], Y["bed"])),
    ("L3_sand", rect(XD1, XL0, Y["l4"], Y["l3"])),
    ("LAND_L3", rect(XL0, XL1, Y["l4"], Y["l3"])),
    ("L3_sand_land", rect(XL1, W, Y["l4"], Y["l3"])),
    ("L2_embB", [(XD1, Y["l3"]), (XL0, Y["l3"]), (XL0, Y["ground"]), (TOE_L, Y["ground"]), (X28_L, Y["wt"]),
                 (X28_R, Y["wt"]), (TOE_R, Y["ground"])]),
    ("LAND_L2", rect(XL0, XL1, Y["l3"], Y["ground"])),
    ("L2_embB_land", rect(XL1, W, Y["l3"], Y["ground"])),
    ("L1_embA", [(X28_R, Y["wt"]), (X28_L, Y["wt"]), (CREST[1], Y["crest"]), (CREST[0], Y["crest"])]),
]
# curves (polylines); the sheet pile in front of the revetment: A.P. 0.0 to A.P. -10.0 at x = 25
LEFT_TOP, RIGHT_TOP = 30.0, 31.0   # side walls continue above the ground so thrown discs stay in
curves = {
    "base": [(0, 0), (W, 0)],
    "left": [(0, 0), (0, Y["bed"]), (0, LEFT_TOP)],
    "right": [(W, 0), (W, Y["ground"]), (W, RIGHT_TOP)],
    "sheet_pile": [(TOE_R, Y["ground"]), (TOE_R, Y["ground"] - 10.0)],
    "free_surface": [(0, Y["bed"]), (XD1, Y["bed"]), (TOE_R, Y["ground"]), (CREST[0], Y["crest"]),
                     (CREST[1], Y["crest"]), (TOE_L, Y["ground"]), (W, Y["ground"])],
}

# Points private to one surface: the sheet pile (x = 25 below the riverbed) must be an edge that the two
# sides do not share, or the packer (which walls in only the unshared edges) would pack discs across it.
# The left pieces get extra vertices on x = 25 that the right pieces do not, so no edge matches there.
PRIVATE = {"DMM_L3": [(TOE_R, 0.5 * (Y["l4"] + Y["bed"]))], "DMM_L4": [(TOE_R, Y["ground"] - 10.0)]}
private_pts = {(round(p[0], 6), round(p[1], 6)) for v in PRIVATE.values() for p in v}

pts = []
def pid(p):
    p = (round(p[0], 6), round(p[1], 6))
    if p not in pts:
        pts.append(p)
    return pts.index(p) + 1
for _, poly in surfaces:
    for p in poly:
        pid(p)
for c in curves.values():
    for p in c:
        pid(p)
for v in PRIVATE.values():
    for p in v:
        pid(p)

def on_segment(p, a, b):
    cross = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
    if abs(cross) > 1e-9:
        return None
    L2 = (b[0] - a[0]) ** 2 + (b[1] - a[1]) ** 2
    t = ((p[0] - a[0]) * (b[0] - a[0]) + (p[1] - a[1]) * (b[1] - a[1])) / L2
    return t if 1e-9 < t < 1 - 1e-9 else None

def refine(path, closed, own=None):
    """Insert every known point lying on an edge (T-junctions), in order along the edge; private points
    only into their own surface (own = its name) and into curves (own = None)."""
    out = []
    n = len(path)
    mine = {(round(p[0], 6), round(p[1], 6)) for p in PRIVATE.get(own, [])}
    usable = [q for q in pts if q not in private_pts or own is None or q in mine]
    for k in range(n if closed else n - 1):
        a, b = path[k], path[(k + 1) % n]
        out.append(a)
        mids = sorted((t, q) for q in usable if (t := on_segment(q, a, b)) is not None)
        out += [q for _, q in mids]
    if not closed:
        out.append(path[-1])
    return out

lines = {}  # (i, j) -> tag
def line(i, j):
    if (i, j) in lines:
        return lines[(i, j)]
    if (j, i) in lines:
        return -lines[(j, i)]
    lines[(i, j)] = len(lines) + 1
    return lines[(i, j)]

def area(poly):
    return 0.5 * sum(poly[k][0] * poly[(k + 1) % len(poly)][1] - poly[(k + 1) % len(poly)][0] * poly[k][1]
                     for k in range(len(poly)))

surf_loops = []
for name, poly in surfaces:
    assert area(poly) > 0, name
    ids = [pid(p) for p in refine(poly, True, name)]
    surf_loops.append((name, [line(ids[k], ids[(k + 1) % len(ids)]) for k in range(len(ids))], area(poly)))
curve_lines = {}
for name, c in curves.items():
    ids = [pid(p) for p in refine(c, False)]
    curve_lines[name] = [abs(line(ids[k], ids[k + 1])) for k in range(len(ids) - 1)]

here = os.path.dirname(os.path.abspath(__file__))
out = ["// Naka-gawa river dike (sections.md §4), every piece of the four models; written by make_geometry.py",
       "// (do not edit by hand). Units m; y = A.P. + 27.4 m; layers of Table 8 (mid-depth reading, γw = 9.81).",
       "// Surface areas (m²): " + ", ".join(f"{n} {a:.2f}" for n, _, a in surf_loops),
       f"// Total {sum(a for *_, a in surf_loops):.2f} m².",
       "lc = 1.0;"]
out += [f"Point({k + 1}) = {{{p[0]:g}, {p[1]:g}, 0, lc}};" for k, p in enumerate(pts)]
out += [f"Line({t}) = {{{i}, {j}}};" for (i, j), t in sorted(lines.items(), key=lambda kv: kv[1])]
for s, (name, ls, _) in enumerate(surf_loops, start=1):
    out.append(f"Curve Loop({s}) = {{{', '.join(map(str, ls))}}};")
    out.append(f"Plane Surface({s}) = {{{s}}};")
for s, (name, _, _) in enumerate(surf_loops, start=1):
    out.append(f'Physical Surface("{name}") = {{{s}}};')
for name, ls in curve_lines.items():
    out.append(f'Physical Curve("{name}") = {{{", ".join(map(str, ls))}}};')
target = ARGS.out or os.path.join(here, "geometry.geo")
if ARGS.dmm_width != 8.0 or ARGS.land_width != 8.0:
    out.insert(1, f"// Layout: river-side improved zone x = {XD0:g}-{XD1:g} m, land-side zone x = {XL0:g}-{XL1:g} m.")
with open(target + ".tmp", "w") as f:
    f.write("\n".join(out) + "\n")
os.replace(target + ".tmp", target)
print(f"{len(surf_loops)} surfaces, {len(lines)} lines, {len(pts)} points, area {sum(a for *_, a in surf_loops):.2f} m²")
