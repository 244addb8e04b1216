#!/usr/bin/env bash
# The paper's experiments (../shared/seed, "Implementation and experimental results"): the three
# random scene families, k = 10, 30, 50 and p = 4, 8, ... up to MAX_P, ten scenes of the cube
# family (seeds 1..10) and one of the slices and cone families for each (k, p), and per scene
#   gain1 = (b - a) / b   a: nodes of our skeleton, b: nodes of the classical skeleton
#   gain2 = (d - c) / d   d: arcs of our skeleton, c: arcs used in step 2
#   gain3 = (e - f) / e   per arrangement: e its edges, f the edges the crossing filter keeps.
# gain1 and gain2 come from skeleton_bench --classical (the full skeleton), gain3 from
# shadows_bench (the shadows-scope skeleton; the arrangements are the same). Both binaries
# print their own CSV; python/plot_experiments.py draws them.
# usage: bench/paper_sweep.sh [BUILD_DIR] [MAX_P] [OUT_PREFIX] [MIN_P]
#   writes OUT_PREFIX-skeleton.csv and OUT_PREFIX-shadows.csv (default prefix: paper), and shows
#   one progress line per scene on stderr. MIN_P (default 4) skips the smaller p, to extend an
#   earlier run (the CSVs of two runs concatenate: drop the second header).
set -euo pipefail
build=${1:-build}
maxp=${2:-32}
out=${3:-paper}
minp=${4:-4}
sk=$build/bench/skeleton_bench
sh=$build/bench/shadows_bench
for b in "$sk" "$sh"; do
  [ -x "$b" ] || { echo "paper_sweep.sh: $b not found (build first: make build)" >&2; exit 2; }
done
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
if ! git diff --quiet 2>/dev/null; then commit="$commit+dirty"; fi
sk_csv=$out-skeleton.csv
sh_csv=$out-shadows.csv
# Written to temporary files first, renamed at the end: no partial CSV under the final names.
tmp_sk=$(mktemp "$sk_csv.XXXXXX")
tmp_sh=$(mktemp "$sh_csv.XXXXXX")
trap 'rm -f "$tmp_sk" "$tmp_sh"' EXIT
ps=()
for p in 4 8 16 32 64 128 256; do [ "$p" -le "$maxp" ] && [ "$p" -ge "$minp" ] && ps+=("$p"); done
[ ${#ps[@]} -gt 0 ] || { echo "paper_sweep.sh: no p in [$minp, $maxp] among 4, 8, ..., 256" >&2; exit 2; }
total=0
for fam in cube slices cone; do
  seeds=1; [ "$fam" = cube ] && seeds=10
  total=$((total + 3 * ${#ps[@]} * seeds))
done
n=0
header=""
start=$(date +%s)
for fam in cube slices cone; do
  seeds=1; [ "$fam" = cube ] && seeds=10
  for k in 10 30 50; do
    for p in "${ps[@]}"; do
      for seed in $(seq 1 $seeds); do
        n=$((n + 1))
        if [ -t 2 ]; then
          printf '\r\033[K[%d/%d, %d s] %s k=%d p=%d seed=%d' "$n" "$total" $(( $(date +%s) - start )) "$fam" "$k" "$p" "$seed" >&2
        elif [ "$seed" -eq 1 ]; then
          printf '[%d/%d, %d s] %s k=%d p=%d\n' "$n" "$total" $(( $(date +%s) - start )) "$fam" "$k" "$p" >&2
        fi
        "$sk" --commit "$commit" --family "$fam" --k "$k" --p "$p" --seed "$seed" --threads 2 --classical $header >> "$tmp_sk"
        "$sh" --commit "$commit" --family "$fam" --k "$k" --p "$p" --seed "$seed" --threads 2 $header >> "$tmp_sh"
        header="--no-header"
      done
    done
  done
done
[ -t 2 ] && printf '\r\033[K' >&2
printf '%d scenes in %d s\n' "$n" $(( $(date +%s) - start )) >&2
# mktemp makes 0600 files; give the CSVs the mode of any new file (0666 minus the umask).
mode=$(printf '%o' $(( 0666 & ~0$(umask) )))
chmod "$mode" "$tmp_sk" "$tmp_sh"
mv "$tmp_sk" "$sk_csv"
mv "$tmp_sh" "$sh_csv"
trap - EXIT
echo "wrote $sk_csv and $sh_csv" >&2
