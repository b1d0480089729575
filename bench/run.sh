#!/usr/bin/env bash
# make bench: every benchmark case, Google Benchmark JSON to build/bench.json, and the ratios.
set -euo pipefail
cd "$(dirname "$0")/.."
./build/bin/polyhit-bench --benchmark_min_time=0.05 --benchmark_out=build/bench.json --benchmark_out_format=json \
  --benchmark_counters_tabular=true "$@" > build/bench.txt
echo "polyhit-bench: $(grep -c '"name"' build/bench.json) cases in build/bench.json (console output in build/bench.txt)"
/usr/bin/python3 bench/ratios.py build/bench.json
