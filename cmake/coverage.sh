#!/usr/bin/env bash
# make coverage's report, after the test suite ran in the coverage build: line and branch
# coverage of kernels/ and of reference/, each header's counts merged over every
# translation unit that compiled it (the per-ISA kernels among them). Writes
# <out>/{kernels,reference}.txt (per file) and .json (summary), and fails if kernels/ is
# under 97% of lines.
#   cmake/coverage.sh <coverage build dir> <out dir>
set -euo pipefail
build=${1:-build-coverage}
out=${2:-report/coverage}
root=$(pwd)
mkdir -p "$out"
# CMake's compiler-identification objects have notes but no data or source (gcov would
# complain about each); they are not ours
find "$build" -path '*/CompilerIdCXX/*' -name '*.gcno' -delete
# one gcov pass over the whole build; the per-tree reports filter it
gcovr --root "$root" --object-directory "$build" --exclude-unreachable-branches --exclude-throw-branches \
  -j "$(nproc)" --json "$out/all.json" "$build" >/dev/null
status=0
for tree in kernels reference; do
  fail=()
  [[ $tree == kernels ]] && fail=(--fail-under-line 97)
  echo "== $tree/"
  gcovr --root "$root" --add-tracefile "$out/all.json" --filter "$root/$tree/" --txt "$out/$tree.txt" \
    --json-summary-pretty --json-summary "$out/$tree.json" --print-summary "${fail[@]}" || status=$?
done
[[ $status -eq 0 ]] || echo "coverage: kernels/ is under 97% of lines (see $out/kernels.txt)" >&2
exit $status
