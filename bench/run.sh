#!/usr/bin/env bash
# make bench: every benchmark case, Google Benchmark JSON to build/bench.json, and the ratios.
# Two repetitions of each case, interleaved in random order: the machine is shared, and
# its slow spells then hit the two at different times; the ratios use the faster one.
set -euo pipefail
cd "$(dirname "$0")/.."
./build/bin/polyhit-bench --benchmark_min_time=0.03 --benchmark_repetitions=2 \
  --benchmark_enable_random_interleaving=true --benchmark_out=build/bench.json --benchmark_out_format=json \
  --benchmark_counters_tabular=true "$@" > build/bench.txt
echo "polyhit-bench: $(grep -c '"repetition_index": 0' build/bench.json) cases in build/bench.json, 2 repetitions each" \
  "(console output in build/bench.txt)"
/usr/bin/python3 bench/ratios.py build/bench.json
