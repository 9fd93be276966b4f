#!/usr/bin/env bash
# `softpath sweep --slurm` on a real single-node Slurm (scripts/slurm-local.sh): 8 short Ball in
# Cup runs (two integrators x two time steps x two seeds) as a 4-task job array, merged with
# `--merge` and compared with the same sweep run here with --jobs 2 (timing columns aside); then
# one shard's runs are lost and a second `--slurm` redoes only that shard. The cluster is shut
# down at the end whatever happened, and no slurm or munge process may remain.
#
#   tests/cluster/test_slurm_sweep.sh SOFTPATH_BINARY SOURCE_DIR
#
# A watchdog bounds the whole test (SOFTPATH_CLUSTER_TEST_LIMIT seconds, default 120): the body
# runs under `timeout`, which ends it and everything it started; the cleanup runs after it.
set -uo pipefail

if [ "${1:-}" != --body ]; then
  # ---------------------------------------------------------------------------------- driver
  [ $# -eq 2 ] || { echo "usage: $0 SOFTPATH_BINARY SOURCE_DIR" >&2; exit 2; }
  bin=$1
  src=$2
  limit=${SOFTPATH_CLUSTER_TEST_LIMIT:-120}
  t0=$(date +%s.%N)
  work=$(mktemp -d "${TMPDIR:-/tmp}/softpath_cluster.XXXXXX")
  chmod 755 "$work"
  echo $$ >"$work/driver.pid"
  # A run that was killed outright (SIGKILL, a ctest timeout) could not shut its cluster down:
  # its daemons would hold the ports. Stop the clusters whose test is no longer running: its
  # driver's pid is gone, a zombie not yet reaped, or taken by another program since.
  test_running() {
    [ -n "$1" ] && [ -r "/proc/$1/cmdline" ] || return 1
    [ "$(awk '/^State:/ {print $2}' "/proc/$1/status" 2>/dev/null)" != Z ] || return 1
    tr '\0' ' ' <"/proc/$1/cmdline" 2>/dev/null | grep -q 'test_slurm_sweep\.sh'
  }
  for old in "${TMPDIR:-/tmp}"/softpath_cluster.*/; do
    old=${old%/}
    [ "$old" != "$work" ] && [ -d "$old/cluster/run" ] || continue
    test_running "$(cat "$old/driver.pid" 2>/dev/null || true)" && continue
    if ls "$old"/cluster/run/*.pid >/dev/null 2>&1; then
      echo "stopping what is left of an earlier run's cluster in $old"
      timeout -k 5 60 bash "$src/scripts/slurm-local.sh" stop "$old/cluster" || echo "WARNING: $old/cluster did not stop" >&2
    fi
  done
  slurm_procs() {
    for name in slurmctld slurmd slurmstepd slurmscriptd munged; do pgrep -x "$name" || true; done | sort
  }
  before=$(slurm_procs)
  rc=1
  cleanup() {
    trap - EXIT INT TERM
    # Stop the cluster even when the body failed or the watchdog ended it.
    if [ -d "$work/cluster" ]; then
      local t
      t=$(date +%s.%N)
      if timeout -k 5 60 bash "$src/scripts/slurm-local.sh" stop "$work/cluster"; then
        echo "cluster stopped in $(awk -v a="$t" -v b="$(date +%s.%N)" 'BEGIN {printf "%.1f", b - a}') s"
      else
        echo "FAIL: the cluster did not stop cleanly" >&2
        rc=1
      fi
    fi
    local after leaked
    after=$(slurm_procs)
    leaked=$(comm -13 <(echo "$before") <(echo "$after") | grep . || true)
    if [ -n "$leaked" ]; then
      echo "FAIL: slurm or munge processes left behind:" >&2
      ps -o pid,ppid,etimes,args -p "$(echo "$leaked" | paste -sd,)" >&2 || true
      rc=1
    fi
    # Nor any job process: they carry this cluster's SLURM_CONF (the body that set it has ended).
    leaked=$(grep -lzxF "SLURM_CONF=$work/cluster/slurm.conf" /proc/[0-9]*/environ 2>/dev/null |
      sed 's|^/proc/\([0-9]*\)/environ$|\1|' | grep -vx "$$" || true)
    if [ -n "$leaked" ]; then
      echo "FAIL: job processes of the cluster left behind:" >&2
      ps -o pid,ppid,etimes,args -p "$(echo "$leaked" | paste -sd,)" >&2 || true
      rc=1
    fi
    if [ "$rc" = 0 ]; then
      rm -rf "$work"
    else
      echo "kept for a look: $work" >&2
    fi
    echo "cluster test: $(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN {printf "%.1f", b - a}') s in all, exit $rc"
    exit "$rc"
  }
  trap cleanup EXIT
  trap 'echo "FAIL: interrupted" >&2; exit 1' INT TERM
  timeout -k 10 "$limit" bash "$0" --body "$bin" "$src" "$work"
  rc=$?
  if [ "$rc" = 124 ] || [ "$rc" = 137 ]; then
    echo "FAIL: watchdog: the test took more than ${limit}s and was stopped" >&2
    rc=1
  fi
  exit "$rc"
fi

# -------------------------------------------------------------------------------------- body
bin=$2
src=$3
work=$4
fail() {
  echo "FAIL: $*" >&2
  for f in "$work"/cluster/log/*.log; do
    [ -f "$f" ] && { echo "---- $f (last 15 lines)" >&2; tail -n 15 "$f" >&2; }
  done
  exit 1
}
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN {printf "%.1f", b - a}'; }

for prog in sbatch squeue scontrol slurmctld slurmd munged; do
  command -v "$prog" >/dev/null || [ -x "/usr/sbin/$prog" ] ||
    fail "$prog not found: the cluster test needs Debian's slurm-wlm and munge (scripts/install-deps.sh)"
done
[ -x "$bin" ] || fail "no softpath binary at $bin"

# Slurm's ports exist once per host.
t=$(now)
bash "$src/scripts/slurm-local.sh" start "$work/cluster" >"$work/cluster.env"
case $? in
  0) ;;
  3) fail "ports 6817/6818 (slurmctld/slurmd) are in use on this host: stop the Slurm that holds them, then rerun the test" ;;
  *) fail "the single-node cluster did not start" ;;
esac
# shellcheck disable=SC1091
. "$work/cluster.env"
echo "cluster started in $(since "$t") s ($SLURM_CONF)"
sinfo
# On loopback only, when the host name resolves there (slurm-local.sh then binds the daemons to it).
if command -v ss >/dev/null; then
  listening=$(ss -Hltn '( sport = :6817 or sport = :6818 )' | awk '{print $4}' | sort -u | paste -sd' ')
  echo "listening on: $listening"
  case "$(getent ahostsv4 "$(hostname -s)" | awk 'NR == 1 {print $1}')" in
    127.*)
      for a in $listening; do
        case "$a" in 127.*:*) ;; *) fail "slurmctld or slurmd listens on $a, not on loopback only" ;; esac
      done
      ;;
  esac
fi

cat >"$work/sweep.yaml" <<EOF
# 8 short Ball in Cup runs for the cluster test
name: cluster_test
base: [$src/experiments/ball_in_cup.yaml]
seeds: [1, 2]
groups:
  - simulation.integrator: [implicit_euler]
    simulation.dt: [0.0025, 0.005]
  - simulation.integrator: [explicit]
    simulation.dt: [0.0005, 0.001]
set:
  output.frames_every: 0
EOF
out=$work/slurm_out
local_out=$work/local_out

# The script as it will be submitted.
script=$("$bin" sweep "$work/sweep.yaml" --slurm --shards 4 --out "$out" --dry-run) || fail "--dry-run failed"
echo "$script"
grep -qx '#SBATCH --array=1-4' <<<"$script" || fail "--dry-run: no '#SBATCH --array=1-4'"
grep -q -- "--shard \"\${SLURM_ARRAY_TASK_ID}/4\"" <<<"$script" || fail "--dry-run: no --shard \${SLURM_ARRAY_TASK_ID}/4"
[ ! -e "$out" ] || fail "--dry-run wrote $out"

# wait_job ID SECONDS: until Slurm holds no queued or running task of the job; then every task
# must have completed (no accounting here: `scontrol show job` instead of sacct).
wait_job() {
  local job=$1 deadline=$((SECONDS + $2))
  while [ -n "$(squeue -h -j "$job" -o %i 2>/dev/null)" ]; do
    [ $SECONDS -lt $deadline ] || { squeue -j "$job" >&2; fail "job $job not done after $2 s"; }
    sleep 0.2
  done
  local states
  states=$(scontrol -o show job "$job" | grep -o 'JobState=[A-Z_]*' | sort | uniq -c)
  echo "job $job: $states"
  if grep -v -q 'JobState=COMPLETED' <<<"$states"; then
    tail -n 5 "$out"/slurm/shard-*.out >&2
    fail "job $job: not every array task completed"
  fi
}

t=$(now)
submit=$("$bin" sweep "$work/sweep.yaml" --slurm --shards 4 --out "$out" 2>&1) || fail "--slurm failed: $submit"
echo "$submit"
job=$(sed -n 's/.*submitted job \([0-9][0-9]*\):.*/\1/p' <<<"$submit" | head -n 1)
[ -n "$job" ] || fail "no job id in: $submit"
grep -q 'array tasks 1-4 of 4 shards, 8 of 8 runs' <<<"$submit" || fail "unexpected submission: $submit"
wait_job "$job" 90
tasks=$(scontrol -o show job "$job" | grep -o 'ArrayTaskId=[0-9]*' | sort | paste -sd' ')
[ "$tasks" = "ArrayTaskId=1 ArrayTaskId=2 ArrayTaskId=3 ArrayTaskId=4" ] || fail "job $job is not a 4-task array: $tasks"
echo "array of 4 tasks ran in $(since "$t") s"
for k in 1 2 3 4; do
  grep -q "^shard $k/4 of job $job" "$out/slurm/shard-$k.out" || fail "no output of task $k in $out/slurm/shard-$k.out"
  grep -q "2 runs in shard $k/4 of 8, 2 executed" "$out/slurm/shard-$k.out" || fail "task $k: $(cat "$out/slurm/shard-$k.out")"
done

merge=$("$bin" sweep "$work/sweep.yaml" --merge --out "$out" 2>&1)
[ $? = 0 ] || fail "--merge exit code not 0: $merge"
echo "$merge"
grep -q '8 runs in 4 shards: 8 complete' <<<"$merge" || fail "--merge: $merge"

t=$(now)
"$bin" sweep "$work/sweep.yaml" --jobs 2 --out "$local_out" --quiet || fail "the local sweep failed"
echo "local sweep with --jobs 2 ran in $(since "$t") s"

# results.csv of the array equals the local one, timing columns aside.
same_table() {
  python3 - "$1" "$2" <<'EOF'
import csv, sys
def table(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    keep = [i for i, c in enumerate(rows[0]) if not c.startswith("timing.")]
    return [[r[i] for i in keep] for r in rows]
a, b = table(sys.argv[1]), table(sys.argv[2])
if len(a) != 9:
    sys.exit(f"{sys.argv[1]}: {len(a) - 1} rows, expected 8")
if a != b:
    for ra, rb in zip(a, b):
        if ra != rb:
            sys.exit(f"tables differ:\n  {ra}\n  {rb}")
    sys.exit(f"tables differ in length: {len(a)} and {len(b)} lines")
print(f"results.csv: {len(a) - 1} rows x {len(a[0])} columns (timings aside) equal to the local sweep's")
EOF
}
same_table "$out/results.csv" "$local_out/results.csv" || fail "the merged results.csv differs from the local sweep's"
grep -q '^8 runs$' "$out/results.ompl.log" || grep -q '^2 runs$' "$out/results.ompl.log" ||
  fail "results.ompl.log holds no runs"
[ "$(grep -c '^softpath_' "$out/results.ompl.log")" = 4 ] || fail "results.ompl.log: expected 4 planners"

# A lost shard: its two runs go; the merge reports them, a second --slurm redoes only them.
lost=$(sed -n '4p' "$out/results.csv" | cut -d, -f1)  # run 2 (0-based): shard 3/4
kept=$(sed -n '2p' "$out/results.csv" | cut -d, -f1)  # run 0: shard 1/4
[ -n "$lost" ] && [ -n "$kept" ] || fail "cannot read run ids from results.csv"
rm -rf "$out/runs/$lost"
kept_done=$(stat -c %Y.%y "$out/runs/$kept/done")
merge=$("$bin" sweep "$work/sweep.yaml" --merge --out "$out" 2>&1)
[ $? = 1 ] || fail "--merge with a lost run must exit 1: $merge"
grep -q 'shard 3/4: 1 of 2 runs complete, 1 missing' <<<"$merge" || fail "--merge does not report shard 3/4: $merge"
grep -q "missing: $lost" <<<"$merge" || fail "--merge does not name $lost: $merge"
echo "$merge"

t=$(now)
submit=$("$bin" sweep "$work/sweep.yaml" --slurm --out "$out" 2>&1) || fail "second --slurm failed: $submit"
echo "$submit"
grep -q 'array tasks 3 of 4 shards, 1 of 8 runs' <<<"$submit" || fail "the rerun must submit shard 3 alone: $submit"
job2=$(sed -n 's/.*submitted job \([0-9][0-9]*\):.*/\1/p' <<<"$submit" | head -n 1)
wait_job "$job2" 60
echo "rerun of shard 3 ran in $(since "$t") s"
grep -q "2 runs in shard 3/4 of 8, 1 executed, 1 skipped as complete" "$out/slurm/shard-3.out" ||
  fail "shard 3 rerun: $(tail -n 3 "$out/slurm/shard-3.out")"
[ "$(stat -c %Y.%y "$out/runs/$kept/done")" = "$kept_done" ] || fail "the rerun touched $kept of shard 1"
merge=$("$bin" sweep "$work/sweep.yaml" --merge --out "$out" 2>&1) || fail "--merge after the rerun: $merge"
same_table "$out/results.csv" "$local_out/results.csv" || fail "after the rerun results.csv differs from the local sweep's"

# Everything done: the same --slurm again submits nothing and merges.
again=$("$bin" sweep "$work/sweep.yaml" --slurm --out "$out" 2>&1) || fail "third --slurm: $again"
grep -q 'nothing to submit' <<<"$again" || fail "a complete sweep must submit nothing: $again"
echo "PASS"
exit 0
