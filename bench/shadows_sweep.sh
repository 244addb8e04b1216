#!/usr/bin/env bash
# The end-to-end benchmark of docs/benchmarks.md: skeleton + exact shadows for the cube family,
# k = 10, 30, 50 and p = 4 ... 128, with the 1024 x 1024 reference raster of the same scene
# for k = 30 (the comparison the shadows issue asks for).
# usage: bench/shadows_sweep.sh [BUILD_DIR] [MAX_P]   (prints CSV; default build, 128)
set -euo pipefail
build=${1:-build}
maxp=${2:-128}
bin=$build/bench/shadows_bench
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
if ! git diff --quiet 2>/dev/null; then commit="$commit+dirty"; fi
header=""
for k in 10 30 50; do
  for p in 4 8 16 32 64 128; do
    [ "$p" -le "$maxp" ] || continue
    raster=0
    [ "$k" -eq 30 ] && raster=1024
    "$bin" --commit "$commit" --k $k --p $p --threads 2 --raster $raster $header
    header="--no-header"
  done
done
