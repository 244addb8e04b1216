#!/usr/bin/env bash
# The degenerate families of issue 13 end to end (docs/benchmarks.md, "The degenerate families"):
# skeleton + exact shadows of `penumbra generate boxes|city --k K --seed S` for k = 10, 20, 50,
# 100, 200 (bench/shadows_bench's CSV line per run). A scene the pipeline refuses (not
# supported, exit 2) is a recorded outcome: shadows_bench prints a comment line
# "# refused,machine,build,family,k,p,seed,lights,threads,seconds,peak_mb,message" instead.
# A run longer than TIMEOUT seconds (default 1200) is stopped and recorded as "# timeout,...".
# usage: bench/families_sweep.sh [BUILD_DIR] [MAX_K] [SEEDS]   (prints CSV; default build, 200, 1)
set -uo pipefail
build=${1:-build}
maxk=${2:-200}
seeds=${3:-1}
bin=$build/bench/shadows_bench
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
if ! git diff --quiet 2>/dev/null; then commit="$commit+dirty"; fi
header=""
for family in boxes city; do
  for k in 10 20 50 100 200; do
    [ "$k" -le "$maxk" ] || continue
    for seed in $(seq 1 "$seeds"); do
      timeout "${TIMEOUT:-1200}" "$bin" --commit "$commit" --family $family --k $k --seed "$seed" --threads 2 $header 2>/dev/null
      status=$?
      [ $status -eq 0 ] && header="--no-header"
      if [ $status -eq 124 ]; then echo "# timeout,$family,$k,$seed,${TIMEOUT:-1200} s"
      elif [ $status -gt 2 ]; then echo "# crashed,$family,$k,$seed,status $status"; fi
    done
  done
done
