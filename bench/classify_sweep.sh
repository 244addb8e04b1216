#!/usr/bin/env bash
# Runs the classifier benchmark over the scenes recorded in docs/benchmarks.md and prints CSV.
# usage: bench/classify_sweep.sh [BUILD_DIR]   (default build)
set -euo pipefail
build=${1:-build}
bin=$build/bench/classify_bench
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
if ! git diff --quiet 2>/dev/null; then commit="$commit+dirty"; fi
"$bin" --commit "$commit" --k 30 --p 32 --points 1000000 --threads 2
"$bin" --commit "$commit" --no-header --k 30 --p 32 --points 200000 --threads 1
for k in 10 50; do "$bin" --commit "$commit" --no-header --k $k --p 32 --points 200000 --threads 2; done
"$bin" --commit "$commit" --no-header --k 30 --p 128 --points 200000 --threads 2
for f in slices cone; do "$bin" --commit "$commit" --no-header --family $f --k 30 --p 32 --points 200000 --threads 2; done
