#!/usr/bin/env bash
# Radius study of the truncated Yodo-gawa damaged section (the paper's Figure 16): the sweep radius.toml (which
# replaced this script's loop: R = 30, 15, 7.5 cm × clay area S = A_c and S = 1 m, and the at-rest controls
# branched from the settled states), then the study's table and figures and a report per run.
#
#   cases/yodogawa_radius/run_study.sh [OUT_ROOT] [sweep-run arguments, e.g. -j 2]     (default OUT_ROOT = out/radius)
#
# Writes OUT_ROOT/yodogawa_radius/<R>-<S>-<quake|rest>/ (the runs), OUT_ROOT/yodogawa_radius/radius_study.md,
# .csv, .png, _binned.png (tools/radius_study.py), OUT_ROOT/yodogawa_radius/compare.md, .png, _seeds.* and
# `ryudo report` in every run folder. `ryudo sweep plan cases/yodogawa_radius/radius.toml` prints the CPU estimate.
# Environment: RYUDO (binary; default build/ryudo), NICE (5).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
OUT="${1:-out/radius}"
shift $(( $# > 0 ? 1 : 0 ))
RYUDO="${RYUDO:-$root/build/ryudo}"
NICE="${NICE:-5}"
[ -x "$RYUDO" ] || { echo "run_study.sh: $RYUDO: not an executable (set RYUDO=path/to/ryudo)" >&2; exit 2; }
rc=0
nice -n "$NICE" "$RYUDO" sweep run "$here/radius.toml" --out "$OUT" "$@" || rc=1
dirs=()
for d in "$OUT"/yodogawa_radius/*/; do [ -f "$d/summary.json" ] && dirs+=("${d%/}"); done
[ ${#dirs[@]} -gt 0 ] || exit 1
for d in "${dirs[@]}"; do nice -n "$NICE" "$RYUDO" report "$d" > "$d/report.console" 2>&1 || echo "report of $d failed (see $d/report.console)" >&2; done
nice -n "$NICE" "$RYUDO" compare "$OUT/yodogawa_radius" -o "$OUT/yodogawa_radius/compare" > /dev/null || rc=1
nice -n "$NICE" /usr/bin/python3 "$root/tools/radius_study.py" "$OUT/yodogawa_radius" "${dirs[@]}" || rc=1
exit $rc
