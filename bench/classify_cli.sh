#!/usr/bin/env bash
# End-to-end timing of `penumbra classify` through the CLI (issue 15: 10^6 points of cube k = 30,
# p = 32), paired: each run times the base binary (today's classify) and then the new one with
# --method classifier and --method map, alternating, on the same points file, and checks that the
# outputs are byte-identical. One CSV line per (run, binary/method).
# usage: bench/classify_cli.sh BASE_BINARY [NEW_BINARY (build/penumbra)] [RUNS (3)] [POINTS (1000000)]
set -euo pipefail
base=$1
new=${2:-build/penumbra}
runs=${3:-3}
points=${4:-1000000}
dir=$(mktemp -d /tmp/classify-cli.XXXXXX)
trap 'rm -rf "$dir"' EXIT
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
if ! git diff --quiet 2>/dev/null; then commit="$commit+dirty"; fi
machine=$(grep -m1 "model name" /proc/cpuinfo | sed 's/.*: //; s/,/ /g')
"$new" generate cube --k 30 --p 32 --seed 1 -o "$dir/scene.json" 2>/dev/null
# The points of bench/classify_bench: a grid of step 1/1024 over the box of the objects' centres,
# widened by half its size (+1) on each side, as exact decimals.
python3 - "$dir/scene.json" "$points" > "$dir/points.txt" <<'PY'
import json, random, sys
from fractions import Fraction
d = json.load(open(sys.argv[1]))
cs = []
for o in d["objects"]:
    v = [[float(Fraction(c)) for c in p[:2]] for p in o["vertices"]]
    cs.append([sum(p[i] for p in v) / len(v) for i in range(2)])
lo = [min(c[i] for c in cs) for i in range(2)]
hi = [max(c[i] for c in cs) for i in range(2)]
rng = random.Random(1)
out = []
for _ in range(int(sys.argv[2])):
    xy = []
    for i in range(2):
        w = hi[i] - lo[i] + 2
        c = rng.randint(int((lo[i] - w / 2) * 1024), int((hi[i] + w / 2) * 1024))
        xy.append(("%.10f" % (c / 1024)).rstrip("0").rstrip("."))
    out.append(" ".join(xy))
print("\n".join(out))
PY
echo "machine,commit,run,binary,method,k,p,points,wall_s,user_s,max_rss_mb,identical_to_base"
for r in $(seq 1 "$runs"); do
  for m in base classifier map; do
    if [ $m = base ]; then cmd=("$base" classify "$dir/scene.json" --points "$dir/points.txt" -o "$dir/$m.out")
    else cmd=("$new" classify "$dir/scene.json" --points "$dir/points.txt" --method $m -o "$dir/$m.out"); fi
    /usr/bin/time -f "%e %U %M" -o "$dir/time" "${cmd[@]}"
    read -r wall user rss < "$dir/time"
    same=yes
    if [ $m != base ] && ! cmp -s "$dir/base.out" "$dir/$m.out"; then same=no; fi
    echo "$machine,$commit,$r,$([ $m = base ] && echo base || echo new),$m,30,32,$points,$wall,$user,$((rss / 1024)),$same"
  done
done
