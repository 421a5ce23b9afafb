#!/bin/bash
# A one-node Slurm cluster on localhost for `ryudo sweep slurm` (#21 item 3): installs Debian's slurm-wlm and
# munge where they are missing (as root; apt), starts munged, slurmctld and slurmd (proctrack/linuxproc,
# task/none, one node with 2 CPUs) with their files under WORK, submits the four-row tiny sweep
# (tests/sweep/tiny.toml: two settle rows, two rows branching from them) with `ryudo sweep slurm --submit`,
# waits, checks every row finished and equals the same sweep run locally (`ryudo sweep run -j 2`), and
# stops the daemons it started. Where the packages cannot be installed it fails saying so.
#
#   tests/sweep/slurm_test.sh RYUDO WORK        (tests/sweep/slurm_test.cpp runs it under ctest)
set -uo pipefail
ryudo="$(readlink -f "${1:?usage: slurm_test.sh RYUDO WORK}")"
work="$(mkdir -p "${2:?usage: slurm_test.sh RYUDO WORK}" && cd "$2" && pwd)"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
sweep="$here/tiny.toml"
fail() { echo "slurm_test: FAIL: $*" >&2; exit 1; }

# ---- packages
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null || ! command -v sbatch >/dev/null; then
  [ "$(id -u)" = 0 ] || fail "slurm-wlm and munge are not installed and this is not root: cannot install them (apt-get install slurm-wlm munge as root)"
  echo "slurm_test: installing slurm-wlm munge (apt)"
  export DEBIAN_FRONTEND=noninteractive
  if ! apt-get install -y -qq --no-install-recommends slurm-wlm munge >"$work/apt.log" 2>&1; then
    apt-get update -qq >>"$work/apt.log" 2>&1
    apt-get install -y -qq --no-install-recommends slurm-wlm munge >>"$work/apt.log" 2>&1 ||
      fail "the Debian packages slurm-wlm and munge could not be installed (see $work/apt.log): the Slurm test cannot run here"
  fi
  command -v slurmctld >/dev/null || fail "slurm-wlm installed but slurmctld not found"
fi
[ "$(id -u)" = 0 ] || fail "the one-node cluster runs its daemons as root; this is not root"

# ---- daemons (every file under $work; other ports than a real cluster's)
rm -rf "$work/slurm" "$work/munge" "$work/out_slurm" "$work/out_local"
mkdir -p "$work/slurm/state" "$work/slurm/spool" "$work/munge"
chmod 700 "$work/munge"
pids=()
stop() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null
  done
}
trap stop EXIT
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
sock="$work/munge/munge.socket"
munged --foreground --force --socket="$sock" --key-file="$work/munge/munge.key" --pid-file="$work/munge/munged.pid" \
  --log-file="$work/munge/munged.log" --seed-file="$work/munge/munged.seed" >"$work/munge/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$sock" ] && break; sleep 0.1; done
[ -S "$sock" ] || fail "munged did not start (see $work/munge/munged.log)"
mem_mb=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 * 8 / 10 ))
conf="$work/slurm/slurm.conf"
cat >"$conf" <<EOF
ClusterName=ryudotest
SlurmctldHost=localhost
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
StateSaveLocation=$work/slurm/state
SlurmdSpoolDir=$work/slurm/spool
SlurmctldPidFile=$work/slurm/slurmctld.pid
SlurmdPidFile=$work/slurm/slurmd.pid
SlurmctldLogFile=$work/slurm/slurmctld.log
SlurmdLogFile=$work/slurm/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MaxArraySize=10001
NodeName=ryudo1 NodeHostname=localhost NodeAddr=127.0.0.1 CPUs=2 RealMemory=$mem_mb State=UNKNOWN
PartitionName=main Nodes=ryudo1 Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$conf"
slurmctld -D -f "$conf" >"$work/slurm/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$conf" -N ryudo1 >"$work/slurm/slurmd.out" 2>&1 &
pids+=($!)
up=0
for _ in $(seq 150); do
  st="$(sinfo -h -N -o '%T' 2>/dev/null | head -1)"
  case "$st" in idle*|mixed*|allocated*) up=1; break ;; esac
  sleep 0.2
done
[ "$up" = 1 ] || { tail -5 "$work/slurm/slurmctld.log" "$work/slurm/slurmd.log" >&2; fail "the one-node cluster did not come up (node state '$st')"; }
echo "slurm_test: one-node cluster up ($(sinfo -h -N -o '%N %c CPUs %m MB %T'))"

# ---- the sweep on Slurm
"$ryudo" sweep slurm "$sweep" --out "$work/out_slurm" --submit || fail "ryudo sweep slurm --submit failed"
jobs="$(tr '\n' ',' <"$work/out_slurm/tiny_sweep/slurm_jobs.txt" | sed 's/,$//')"
[ -n "$jobs" ] || fail "no job ids in slurm_jobs.txt"
echo "slurm_test: submitted jobs $jobs"
done_=0
for _ in $(seq 1500); do   # ≤ 300 s
  [ -z "$(squeue -h -j "$jobs" 2>/dev/null)" ] && { done_=1; break; }
  sleep 0.2
done
[ "$done_" = 1 ] || { squeue; fail "the jobs did not end within 300 s"; }
"$ryudo" sweep status "$sweep" --out "$work/out_slurm" | tee "$work/status.txt"
grep -q "done 4, running 0, failed 0, left 0" "$work/status.txt" || { cat "$work/out_slurm/tiny_sweep"/slurm-*.out >&2; fail "not every row finished on Slurm"; }
ntasks=$(ls "$work/out_slurm/tiny_sweep"/slurm-*.out | wc -l)
[ "$ntasks" = 4 ] || fail "expected 4 array-task logs, found $ntasks"

# ---- the same sweep locally; every row identical
"$ryudo" sweep run "$sweep" --out "$work/out_local" -j 2 >"$work/local.txt" 2>&1 || { cat "$work/local.txt"; fail "the local sweep failed"; }
diffs=0
for d in "$work/out_local/tiny_sweep"/*/; do
  row="$(basename "$d")"
  s="$work/out_slurm/tiny_sweep/$row"
  for f in history.csv particles.pvd $(cd "$d" && ls vtu/*.vtu); do
    cmp -s "$d/$f" "$s/$f" || { echo "slurm_test: $row/$f differs" >&2; diffs=$((diffs + 1)); }
  done
  /usr/bin/python3 - "$d/summary.json" "$s/summary.json" <<'PY' || diffs=$((diffs + 1))
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for k in ("wall_time_s", "peak_rss_bytes", "threads", "threads_used", "resumed_from", "branched_from"):
    a.pop(k, None), b.pop(k, None)
bad = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
if bad:
    print(f"slurm_test: {sys.argv[2]}: summary differs in {bad}", file=sys.stderr)
    sys.exit(1)
PY
done
echo "slurm_test: 4 rows on Slurm vs the local sweep: differences measured $diffs, reference 0"
[ "$diffs" = 0 ] || fail "the Slurm rows differ from the local run"
echo "slurm_test: PASS"
