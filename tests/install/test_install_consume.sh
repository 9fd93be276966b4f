#!/bin/bash
# softpath as a library (docs/library.md), from the outside: `cmake --install` into a fresh
# prefix; every installed header compiles on its own and pulls in none of the heavy libraries;
# examples/consumer configures with find_package(softpath), builds against the prefix, and runs
# Ball in Cup to the goal, its per-step callback seeing every step result.json counts.
#   test_install_consume.sh CMAKE BUILD_DIR SOURCE_DIR CXX GENERATOR [FLAGS]
# FLAGS: compiler and linker flags the installed libraries need (a sanitizer tree's).
set -euo pipefail
cmake=$1 build=$2 source=$3 cxx=$4 generator=$5 flags=${6:-}
work=$(mktemp -d "${TMPDIR:-/tmp}/softpath-install.XXXXXX")
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix

"$cmake" --install "$build" --prefix "$prefix" > "$work/install.log"
test -f "$prefix/lib/cmake/softpath/softpathConfig.cmake" || { echo "no softpathConfig.cmake in $prefix"; exit 1; }

# Each public header alone: it compiles, and its includes, followed to the end, reach no
# nlohmann, CGAL, OMPL, SUNDIALS, Assimp, pybind11, yaml-cpp or FCL header.
forbidden='/(nlohmann|CGAL|ompl[^/]*|sundials|cvode|nvector|sunmatrix|sunlinsol|assimp|pybind11|yaml-cpp|fcl)/'
headers=$(cd "$prefix/include/softpath" && find . -name '*.h' | sed 's|^\./||' | sort)
test -n "$headers" || { echo "no headers installed under $prefix/include/softpath"; exit 1; }
check_header() {  # $1: header path relative to include/softpath
  local deps=$work/deps/${1//\//_}.d
  if ! echo "#include \"$1\"" | "$cxx" -std=c++20 -fsyntax-only -x c++ -I"$prefix/include/softpath" \
      -isystem /usr/include/eigen3 -MD -MF "$deps" -MT x -o /dev/null - 2> "$deps.err"; then
    echo "installed header $1 does not compile on its own:"; head -20 "$deps.err"; return 1
  fi
  if grep -Eo "[^ ]*$forbidden[^ ]*" "$deps" | head -3 | grep . ; then
    echo "installed header $1 includes the headers above"; return 1
  fi
}
export -f check_header
export work prefix cxx forbidden
mkdir -p "$work/deps"
echo "$headers" | xargs -P 2 -I{} bash -c 'check_header {}'
echo "$(echo "$headers" | wc -l) installed headers compile alone and include no heavy library"

"$cmake" -S "$source/examples/consumer" -B "$work/consumer" -G "$generator" \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="$flags" > "$work/configure.log" \
  || { cat "$work/configure.log"; exit 1; }
"$cmake" --build "$work/consumer" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
out=$work/run
"$work/consumer/consumer" "$source/experiments/ball_in_cup.yaml" "$out" seed=1 output.frames_every=0 \
  | tee "$work/consumer.out"
python3 - "$out/result.json" "$work/consumer.out" <<'PY'
import json, re, sys
result = json.load(open(sys.argv[1]))
seen = int(re.search(r"callback steps (\d+)", open(sys.argv[2]).read()).group(1))
assert result["success"], "Ball in Cup did not reach the goal through the installed library"
assert seen == result["timing"]["steps"], f"callback saw {seen} steps, result.json has {result['timing']['steps']}"
print(f"consumer: goal reached in {seen} steps, every one seen by the callback")
PY
