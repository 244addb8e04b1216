#!/usr/bin/env bash
# Same labels: `penumbra classify` of a base binary against a new one with --method classifier, map
# and auto, on every scene of tests/data (touching, resting, degenerate included) and 12 generated
# ones, 15,000 points each (a grid of step 1/6, many points exactly on boundaries, and more).
# usage: bench/classify_compare.sh BASE_BINARY [NEW_BINARY (build/penumbra)]; one line per scene, then a summary.
set -u
base=$1; new=${2:-build/penumbra}; d=$(mktemp -d /tmp/classify-compare.XXXXXX); trap "rm -rf $d" EXIT; data=$(cd "$(dirname "$0")/../tests/data" && pwd)
python3 -c "
for i in range(-60,61):
  for j in range(-60,61):
    print('%d/6 %d/6' % (i, j))
for i in range(-500,501,7):
  print('%s %d/37' % (i/50, i % 400))
" > $d/pts.txt
scenes=$(ls $data/*.json $data/touching/*.json $data/resting/*.json $data/degenerate/*.json 2>/dev/null)
for f in cube slices cone; do for k in 3 8; do for l in 1 2; do
  $new generate $f --k $k --p 8 --seed $k --lights $l -o $d/gen-$f-$k-$l.json 2>/dev/null; scenes="$scenes $d/gen-$f-$k-$l.json"; done; done; done
ok=0; bad=0
for s in $scenes; do
  $base classify $s --points $d/pts.txt -o $d/base.out 2>/dev/null; rb=$?
  line="$(basename $s) base=$rb"
  for m in classifier map auto; do
    $new classify $s --points $d/pts.txt --method $m --threads 2 -o $d/$m.out 2>$d/$m.err; r=$?
    if [ $r = 0 ] && [ $rb = 0 ]; then if cmp -s $d/base.out $d/$m.out; then v=same; ok=$((ok+1)); else v=DIFF; bad=$((bad+1)); fi
    elif [ $m = map ] && [ $r = 2 ]; then v="refused($(head -c 80 $d/$m.err | tr '\n' ' '))"
    else v="exit$r"; [ $r = $rb ] || bad=$((bad+1)); fi
    line="$line $m=$v"
  done
  echo "$line"
done
echo "# $ok identical, $bad different"
