#!/bin/bash
# The DMM-layout study (dmm_layouts.toml, which replaced this script's loop): writes the layouts' case files with
# make_cases.py, runs the sweep (8 layouts × 2 inputs × 3 seeds; finished rows kept, interrupted ones resumed),
# then `ryudo compare` over it against model (c) with the seed intervals.
# Usage: cases/nakagawa_layouts/run_set.sh [OUT] [RYUDO] [sweep-run arguments, e.g. -j 2]
#   OUT results root (default ./out); RYUDO the executable (default build/ryudo)
# Edit LAYOUTS here and the [axes.layout] variants of dmm_layouts.toml together.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
out="${1:-out}"
ryudo="${2:-build/ryudo}"
shift $(( $# > 2 ? 2 : $# ))
LAYOUTS=(
  "width4     --width 4"
  "width12    --width 12"
  "depth8     --depth 8.4"                      # layers 3-4 only
  "depth5     --depth 4.6"                      # the sand (layer 3) only
  "ratio30    --ratio 1.0,0.3,0.3"
  "ratio100   --ratio 1.0"
  "landside   --width 8 --land-width 8"         # = model (d)
)
for spec in "${LAYOUTS[@]}"; do
  read -r name opts <<< "$spec"
  # shellcheck disable=SC2086
  /usr/bin/python3 "$here/../nakagawa_common/make_cases.py" layout "$name" $opts
done
rc=0
"$ryudo" sweep run "$here/dmm_layouts.toml" --out "$out" "$@" || rc=1
"$ryudo" compare "$out/nakagawa_dmm_layouts" -o "$out/nakagawa_layouts_compare" --reference c-table7-yodo || rc=1
exit $rc
