#!/bin/bash
# The Naka-gawa paper models × the two inputs × three packing seeds: the sweep paper_models.toml (which replaced
# this script's loop), then the countermeasure table with the seed intervals (`ryudo compare`) and the
# engineering checks (study_table.py).
# Usage: cases/nakagawa_common/run_all.sh [OUT] [RYUDO] [sweep-run arguments, e.g. -j 2]
#   OUT results root (default ./out): the runs go to OUT/nakagawa_paper/<model>-<input>-s<seed>/
#   RYUDO the executable (default build/ryudo). Finished runs are kept, interrupted ones resumed (ryudo sweep run).
# The exit code is 1 if any run failed.
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
out="${1:-out}"
ryudo="${2:-build/ryudo}"
shift $(( $# > 2 ? 2 : $# ))
failed=0
"$ryudo" sweep run "$here/paper_models.toml" --out "$out" "$@" || failed=1
if ls "$out"/nakagawa_paper/*/summary.json >/dev/null 2>&1; then
  "$ryudo" compare "$out/nakagawa_paper" -o "$out/nakagawa_compare" || failed=1
  /usr/bin/python3 "$here/study_table.py" $(dirname "$out"/nakagawa_paper/*/summary.json) > "$out/nakagawa_study_table.md" || failed=1
  echo "wrote $out/nakagawa_compare.md (.png, _seeds.png), $out/nakagawa_study_table.md"
fi
exit $failed
