#!/bin/bash
# The eight Naka-gawa runs (four models × the Yodo-gawa and Kobe inputs), one after another with one
# thread each, then the countermeasure table and figure. Usage: cases/nakagawa_common/run_all.sh OUT [RYUDO]
#   OUT    results root (default ./out); RYUDO the executable (default build/ryudo)
# Extra arguments after RYUDO go to every `ryudo run` (e.g. --t-end 5 for a shorter study).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
cases="$(dirname "$here")"
out="${1:-out}"
ryudo="${2:-build/ryudo}"
shift $(( $# > 2 ? 2 : $# ))
dirs=()
for model in existing pile dmm_pile dmm_pile_landside; do
  for f in case.toml case_kobe.toml; do
    name="nakagawa_${model}$([ "$f" = case_kobe.toml ] && echo _kobe || true)"
    start=$(date +%s)
    "$ryudo" run "$cases/nakagawa_${model}/$f" --threads 1 --out "$out" "$@"
    echo "$name: $(( $(date +%s) - start )) s wall"
    dirs+=("$out/$name")
  done
done
"$ryudo" compare "${dirs[@]}" -o "$out/nakagawa_compare"
