#!/usr/bin/env bash
# Runs every libFuzzer target of a SOFTPATH_FUZZ=ON build for SECONDS each (default 30), or for
# RUNS inputs if given (then, with the fixed FUZZ_SEED, the same inputs on every machine: what CI
# runs), seeded with tests/fuzz/corpus/<target>/ and the regressions. New inputs go to
# BUILD/fuzz-corpus/, crashing ones to BUILD/fuzz-artifacts/; exits non-zero if any target found one.
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DSOFTPATH_FUZZ=ON
#   cmake --build build-fuzz -j2 && tests/fuzz/run.sh build-fuzz 30
set -uo pipefail
build=${1:?usage: tests/fuzz/run.sh BUILD_DIR [SECONDS [RUNS]]}
seconds=${2:-30}
runs=${3:--1}
src=$(cd "$(dirname "$0")" && pwd)
failed=()
for target in config obj off stl ply dae glb viewer_json viewer_obj sweep; do
  bin="$build/tests/fuzz/fuzz_$target"
  work="$build/fuzz-corpus/$target"
  artifacts="$build/fuzz-artifacts/$target"
  mkdir -p "$work" "$artifacts"
  seeds=("$src/corpus/$target")
  [ -d "$src/regressions/$target" ] && seeds+=("$src/regressions/$target")
  echo "== fuzz_$target: ${seconds}s"
  # -timeout: an input that takes longer is reported as a hang; -rss_limit_mb: as a memory blow-up.
  # -seed: the same mutations on every run (FUZZ_SEED=0 for a random one), so that CI repeats.
  # A sweep checks every run's config: inputs of at most 1 KiB keep a run of the cross product
  # within the 10 s timeout (its lists stay short).
  extra=()
  [ "$target" = sweep ] && extra=(-max_len=1024)
  if ! "$bin" ${extra[@]+"${extra[@]}"} -seed="${FUZZ_SEED:-1}" -runs="$runs" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
       -artifact_prefix="$artifacts/" "$work" "${seeds[@]}" 2>"$build/fuzz-$target.log"; then
    failed+=("$target")
    tail -n 40 "$build/fuzz-$target.log"
    ls -l "$artifacts"
  else
    grep -E "stat::number_of_executed_units|stat::new_units_added" "$build/fuzz-$target.log" | tr '\n' ' '
    echo
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzzers found crashing inputs: ${failed[*]} (see $build/fuzz-artifacts/; keep each as tests/fuzz/regressions/<target>/ with its fix)"
  exit 1
fi
