#!/bin/bash
# A set of improved-ground layouts for the Naka-gawa section (issue #9 item 6): writes each layout's case
# files with make_cases.py, runs them one after another with one thread, then `ryudo compare` over them.
# Usage: cases/nakagawa_layouts/run_set.sh OUT [RYUDO] [ryudo-run arguments...]
#   OUT    results root (default ./out); RYUDO the executable (default build/ryudo)
#   e.g.   cases/nakagawa_layouts/run_set.sh out build/ryudo --t-end 5      (5 s of shaking each)
# Edit LAYOUTS to choose the set; each line: NAME followed by `make_cases.py layout` options.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
out="${1:-out}"
ryudo="${2:-build/ryudo}"
shift $(( $# > 2 ? 2 : $# ))
LAYOUTS=(
  "table7     --width 8"                        # = model (c): Table 7, 8 m wide, 12.2 m deep, 100/50/50 %
  "width4     --width 4"
  "width12    --width 12"
  "depth8     --depth 8.4"                      # layers 3-4 only
  "depth5     --depth 4.6"                      # the sand (layer 3) only
  "ratio30    --ratio 1.0,0.3,0.3"
  "ratio100   --ratio 1.0"
  "landside   --width 8 --land-width 8"         # = model (d)
)
dirs=()
for spec in "${LAYOUTS[@]}"; do
  read -r name opts <<< "$spec"
  # shellcheck disable=SC2086
  /usr/bin/python3 "$here/../nakagawa_common/make_cases.py" layout "$name" $opts
  start=$(date +%s)
  "$ryudo" run "$here/$name/case.toml" --threads 1 --out "$out" "$@"
  echo "nakagawa_layout_$name: $(( $(date +%s) - start )) s wall"
  dirs+=("$out/nakagawa_layout_$name")
done
"$ryudo" compare "${dirs[@]}" -o "$out/nakagawa_layouts_compare"
