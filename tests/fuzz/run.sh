#!/usr/bin/env bash
# Runs every libFuzzer target of a SOFTPATH_FUZZ=ON build for SECONDS each (default 30), seeded
# with tests/fuzz/corpus/<target>/ and the regressions. New inputs go to BUILD/fuzz-corpus/,
# crashing ones to BUILD/fuzz-artifacts/; exits non-zero if any target found one.
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DSOFTPATH_FUZZ=ON
#   cmake --build build-fuzz -j2 && tests/fuzz/run.sh build-fuzz 30
set -uo pipefail
build=${1:?usage: tests/fuzz/run.sh BUILD_DIR [SECONDS]}
seconds=${2:-30}
src=$(cd "$(dirname "$0")" && pwd)
failed=()
for target in config obj off stl ply; do
  bin="$build/tests/fuzz/fuzz_$target"
  work="$build/fuzz-corpus/$target"
  artifacts="$build/fuzz-artifacts/$target"
  mkdir -p "$work" "$artifacts"
  seeds=("$src/corpus/$target")
  [ -d "$src/regressions/$target" ] && seeds+=("$src/regressions/$target")
  echo "== fuzz_$target: ${seconds}s"
  # -timeout: an input that takes longer is reported as a hang; -rss_limit_mb: as a memory blow-up.
  if ! "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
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
