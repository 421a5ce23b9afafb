#!/usr/bin/env bash
# Sweep benchmark (#21): four tiny runs (tests/sweep/bench.toml) through `ryudo sweep run` with -j 2 against the
# same four one after another (-j 1), one thread per run, interleaved: serial, parallel, serial, parallel, ...
# Prints each pair's wall times and their ratio (serial / parallel; the goal on 2 cores is ≥ 1.8), the median
# ratio, the CPU seconds of each sweep (user + sys of the whole process tree) and the machine load (uptime)
# before and after, since the ratio is only meaningful against the load it was measured under.
# usage: tests/sweep/bench_sweep.sh [RYUDO] [--repeats K] [--shake S]
#   RYUDO default build/ryudo; K default 3; S: seconds of shaking per run (default bench.toml's 1.5); longer runs
#   make the ratio less sensitive to other processes' load
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
ryudo=build/ryudo repeats=3 shake=
while [ $# -gt 0 ]; do
  case "$1" in
    --repeats) repeats=$2; shift 2 ;;
    --shake) shake=$2; shift 2 ;;
    -*) echo "bench_sweep.sh: unknown option $1" >&2; exit 2 ;;
    *) ryudo=$1; shift ;;
  esac
done
ryudo=$(readlink -f "$ryudo")
sweep="$root/tests/sweep/bench.toml"
work=$(mktemp -d /tmp/ryudo_bench_sweep.XXXXXX)
trap 'rm -rf "$work"' EXIT
if [ -n "$shake" ]; then
  sed "s|^set = .*|set = [\"stages.shake.duration_s=$shake\"]|; s|^cases = .*|cases = [\"$root/tests/coupling/tiny.toml\"]|" "$sweep" >"$work/bench.toml"
  sweep="$work/bench.toml"
fi
echo "bench_sweep: $sweep, $(grep '^set' "$sweep")"
echo "bench_sweep: $(nproc) cores; load before: $(uptime | sed 's/.*load average: //')"
ratios=()
for k in $(seq "$repeats"); do
  for j in 1 2; do
    rm -rf "$work/out$j"
    /usr/bin/time -f '%e %U %S' -o "$work/time$j" "$ryudo" -q sweep run "$sweep" --out "$work/out$j" -j "$j" --threads 1 >"$work/log$j" 2>&1 ||
      { cat "$work/log$j" >&2; exit 1; }
    grep -q "4 run now" "$work/log$j" || { cat "$work/log$j" >&2; exit 1; }
  done
  read -r w1 u1 s1 <"$work/time1"
  read -r w2 u2 s2 <"$work/time2"
  r=$(awk -v a="$w1" -v b="$w2" 'BEGIN{printf "%.2f", a / b}')
  ratios+=("$r")
  echo "bench_sweep: repeat $k: one after another $w1 s wall ($(awk -v u="$u1" -v s="$s1" 'BEGIN{print u+s}') s CPU), -j 2 $w2 s wall ($(awk -v u="$u2" -v s="$s2" 'BEGIN{print u+s}') s CPU): speed-up $r"
done
med=$(printf '%s\n' "${ratios[@]}" | sort -g | awk '{a[NR]=$1} END{print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}')
echo "bench_sweep: median speed-up of 4 tiny runs, -j 2 vs one after another: $med (goal ≥ 1.8); load after: $(uptime | sed 's/.*load average: //')"
