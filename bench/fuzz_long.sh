#!/bin/sh
# The long fuzz: `polyhit fuzz --rays 11111112` (10^8 rays over the 9 triangle
# workloads; every test, every ISA) in both Embree modes, one workload per process, so
# that a run can stop and resume: a workload whose JSON exists is skipped. The rays of a
# workload depend only on the seed and its name, so these rows are those of one run.
#   bench/fuzz_long.sh CLI OUT_DIR [COMMIT]
# writes OUT_DIR/<mode>/<workload>.json and appends one line per workload to
# OUT_DIR/runs.log (commit, mode, workload, start, end, exit status). Reproducers go to
# OUT_DIR/<mode>/<workload>.repro (large; not kept in git).
set -u
cli=$1 out=$2 commit=${3:-unknown}
rays=11111112
workloads="uniform hit-heavy miss-heavy edge vertex grazing far degenerate invalid"
for mode in default robust; do
  mkdir -p "$out/$mode"
  for wl in $workloads; do
    json="$out/$mode/$wl.json"
    [ -e "$json" ] && continue
    start=$(date -u +%FT%TZ)
    "$cli" fuzz --rays $rays --workload "$wl" --embree-mode $mode --json "$json" \
      --repro "$out/$mode/$wl.repro" > "$out/$mode/$wl.txt" 2>&1
    rc=$?
    echo "$commit $mode $wl $start $(date -u +%FT%TZ) rc=$rc" >> "$out/runs.log"
  done
done
