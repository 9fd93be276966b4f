#!/usr/bin/env bash
# Applies .clang-format to softpath's C++ sources (not to third-party files under experiments/envs
# or build trees), new files not yet added to git included. With --check, changes nothing and
# exits 1 when a file is not formatted.
set -euo pipefail
cd "$(dirname "$0")/.."
formatter=${CLANG_FORMAT:-clang-format}
if ! command -v "$formatter" >/dev/null; then
  echo "format.sh: $formatter not found (apt-get install clang-format)" >&2
  exit 2
fi
mapfile -t files < <(git ls-files --cached --others --exclude-standard '*.h' '*.hpp' '*.cpp' '*.cc' | grep -v -E '^(build|experiments/envs|viewer/node_modules)/')
if [[ "${1:-}" == "--check" ]]; then
  "$formatter" --dry-run --Werror "${files[@]}"
else
  "$formatter" -i "${files[@]}"
fi
