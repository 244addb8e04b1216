#!/usr/bin/env bash
# The skeleton benchmark of docs/benchmarks.md: cube family, k = 10, 30, 50 and p = 4 ... 128.
# usage: bench/skeleton_sweep.sh [BUILD_DIR] [MAX_P]   (prints CSV; default build, 128)
set -euo pipefail
build=${1:-build}
maxp=${2:-128}
bin=$build/bench/skeleton_bench
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
if ! git diff --quiet 2>/dev/null; then commit="$commit+dirty"; fi
header=""
for k in 10 30 50; do
  for p in 4 8 16 32 64 128; do
    [ "$p" -le "$maxp" ] || continue
    "$bin" --commit "$commit" --k $k --p $p --threads 2 $header
    header="--no-header"
  done
done
