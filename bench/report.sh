#!/usr/bin/env bash
# make report: the main job. After `make build` (deps and the Release build), a moderate
# fuzz of every test and workload in both Embree modes, a short bench of the headline
# cases, every sweep, the charts, and report/REPORT.md. One progress line per stage.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=build/bin
DATA=report/data
FUZZ_TRI_RAYS=${FUZZ_TRI_RAYS:-100000}
FUZZ_POLY_RAYS=${FUZZ_POLY_RAYS:-25000}
SWEEP_RAYS=${SWEEP_RAYS:-10000}
rm -rf report.tmp && mkdir -p report.tmp/data
start=$(date +%s)
stage() { printf '[report %4ds] %s\n' $(( $(date +%s) - start )) "$*"; }

stage "1/5 machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores"
{
  $BIN/polyhit info
  echo "compiler: $(c++ --version | head -1)"
  for p in libembree-dev libxsimd-dev libgtest-dev libbenchmark-dev libcgal-dev libgmp-dev; do
    echo "$p: $(dpkg-query -W -f='${Version}' "$p" 2>/dev/null || echo '?')"
  done
  echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) logical cores"
  echo "flags: $(grep -m1 '^flags' /proc/cpuinfo | grep -o 'avx512[a-z]*\|avx2\|sse4_2\|fma' | sort -u | tr '\n' ' ')"
} > report.tmp/data/machine.txt

for prims in triangles polygons; do
  rays=$FUZZ_TRI_RAYS; [ $prims = polygons ] && rays=$FUZZ_POLY_RAYS
  for mode in default robust; do
    stage "2/5 fuzz: $prims, Embree $mode mode, $rays rays per workload, every test and ISA"
    # the exit status is recorded in the JSON ("pass"); the report shows it
    $BIN/polyhit fuzz --prims $prims --rays "$rays" --isa all --embree-mode $mode \
      --json report.tmp/data/fuzz_${prims}_${mode}.json --repro report.tmp/data/fuzz_${prims}_${mode}.repro \
      > report.tmp/data/fuzz_${prims}_${mode}.txt || true
  done
done

stage "3/5 bench: headline cases (every triangle test and ISA, packets, coherent, K = 1..256; octagons; Embree; the roofline loops)"
$BIN/polyhit-bench --benchmark_min_time=0.05 --benchmark_repetitions=3 --benchmark_enable_random_interleaving=true \
  --benchmark_filter='^(roofline/pipes/avx512/[a-z_]+|roofline/plain_mt/avx512/(hit|miss)-heavy/coherent/K:[0-9]+|(tri|occ)/[a-z_]+/[a-z0-9_]+/packets/(hit|miss)-heavy/coherent/K:[0-9]+(/threads:1)?|(embree|embree_occ)/[0-9M]+/(default|robust)/(hit|miss)-heavy/coherent/K:[0-9]+|poly/[a-z_]+/[a-z0-9_]+/(hit|miss)-heavy/n:8|embree_poly/[0-9M]+/(default|robust)/(hit|miss)-heavy/n:8)$' \
  --benchmark_out=report.tmp/data/bench.json --benchmark_out_format=json > report.tmp/data/bench.txt 2>&1

stage "3b/5 bench: scene models on spot and K = 1..10^6 (hit-heavy incoherent), Embree's triangles beside them"
$BIN/polyhit-bench --benchmark_min_time=0.05 --benchmark_repetitions=2 --benchmark_enable_random_interleaving=true \
  --benchmark_filter='^(model/[a-z]+/[a-z_]+/spot/hit-heavy/incoherent|model/[a-z]+/(watertight|moller_trumbore)/K:[0-9]+/hit-heavy/incoherent|embree/[0-9M]+/default/(spot|K:[0-9]+)/hit-heavy/incoherent)$' \
  --benchmark_out=report.tmp/data/bench_models.json --benchmark_out_format=json > report.tmp/data/bench_models.txt 2>&1

stage "3c/5 bench: all hits and point-in-mesh on spot, against Embree's re-query loop and CGAL's Side_of_triangle_mesh"
$BIN/polyhit-bench --benchmark_min_time=0.05 --benchmark_repetitions=2 --benchmark_enable_random_interleaving=true \
  --benchmark_filter='^((all|model)/[a-z]+/(watertight|moller_trumbore)/spot/(hit|miss)-heavy/incoherent|embree_requery/[a-z]+/spot/(hit|miss)-heavy/incoherent|inside/[a-z]+/spot|cgal/side_of_triangle_mesh/spot.*)$' \
  --benchmark_out=report.tmp/data/bench_mesh_queries.json --benchmark_out_format=json > report.tmp/data/bench_mesh_queries.txt 2>&1

stage "4/5 sweeps: all twelve, $SWEEP_RAYS rays per point, every test and ISA, Embree in both modes"
$BIN/polyhit sweep --sweep all --rays "$SWEEP_RAYS" --isa all --json report.tmp/data/sweep.json \
  --repro report.tmp/data/sweep.repro > report.tmp/data/sweep.txt

stage "5/5 charts and REPORT.md"
/usr/bin/python3 bench/chart.py --bench report.tmp/data/bench.json report.tmp/data/bench_models.json \
  --fuzz-triangles report.tmp/data/fuzz_triangles_default.json report.tmp/data/fuzz_triangles_robust.json \
  --fuzz-polygons report.tmp/data/fuzz_polygons_default.json report.tmp/data/fuzz_polygons_robust.json \
  --sweep report.tmp/data/sweep.json --out report.tmp > report.tmp/data/charts.txt
/usr/bin/python3 bench/report.py report.tmp > report.tmp/REPORT.md
# the finished report replaces the old one only now, whole
rm -rf report && mv report.tmp report
stage "done: $(pwd)/report/REPORT.md"
