#!/bin/bash
# The DMM layouts as zones of one settled state per seed (#21 items 2, 5): writes the branch base cases and the sweep
# files (make_cases.py branch), runs the sweep (finished rows kept, interrupted ones resumed), `ryudo compare` against
# model (c) with the seed intervals, and the layout table (branch_table.py).
# Usage: cases/nakagawa_layouts/run_branch.sh [pilot|reduced|study_reduced|study] [OUT] [RYUDO] [sweep-run arguments, e.g. -j 2]
#   pilot: pilot_branch_reduced.toml (REDUCED section, 24 rows); reduced: dmm_layouts_branch_reduced.toml (the study's
#   54 rows without walls on the REDUCED section, ~20 min); study_reduced: dmm_study_reduced.toml (5 layouts x 2 inputs
#   x 5 seeds on the REDUCED section to the end of the 25 s shake, 50 rows, ~1 CPU h); study: dmm_layouts_branch.toml (66 rows, ~61-147 CPU h: 50-120 x 66/54)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
which="${1:-pilot}"
out="${2:-out}"
ryudo="${3:-build/ryudo}"
shift $(( $# > 3 ? 3 : $# ))
case "$which" in
  pilot) sweep="$here/pilot_branch_reduced.toml"; name=nakagawa_pilot_branch_reduced; ref=c-table7-yodo ;;
  study) sweep="$here/dmm_layouts_branch.toml"; name=nakagawa_dmm_layouts_branch; ref=c-table7-yodo ;;
  reduced) sweep="$here/dmm_layouts_branch_reduced.toml"; name=nakagawa_dmm_layouts_branch_reduced; ref=c-table7-yodo ;;
  study_reduced) sweep="$here/dmm_study_reduced.toml"; name=nakagawa_dmm_study_reduced; ref=c-table7-yodo ;;
  *) echo "error: run_branch.sh: '$which': expected pilot, reduced, study_reduced or study" >&2; exit 2 ;;
esac
/usr/bin/python3 "$here/../nakagawa_common/make_cases.py" branch
rc=0
"$ryudo" sweep run "$sweep" --out "$out" "$@" || rc=1
"$ryudo" compare "$out/$name" -o "$out/${name}_compare" --reference "$ref" || rc=1
/usr/bin/python3 "$here/branch_table.py" "$out/${name}_compare" > "$out/${name}_table.md" || rc=1
echo "table: $out/${name}_table.md"
exit $rc
