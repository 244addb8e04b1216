#!/usr/bin/env python3
"""Paired runs of two classical_bench binaries (bench/classical_bench.cpp) on one generated scene,
alternating base and new (base, new, new, base, ...) so that load on the shared machine falls on
both alike. Prints each run's CSV line (with a leading pair,which), then the median classical_s of
each binary and the median of the per-pair ratios new/base. The counts must agree (exit 1).

usage: python3 bench/classical_paired.py --base OLD/classical_bench --new build/bench/classical_bench
                                          [--pairs 5] [-- classical_bench options, e.g. --k 30 --p 128]
"""
import argparse
import statistics
import subprocess
import sys


def run(binary, args, header):
    r = subprocess.run([binary] + ([] if header else ["--no-header"]) + args, stdout=subprocess.PIPE, text=True, check=True)
    lines = r.stdout.strip().splitlines()
    return lines


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--base", required=True)
    ap.add_argument("--new", required=True)
    ap.add_argument("--pairs", type=int, default=5)
    ap.add_argument("args", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    args = a.args[1:] if a.args[:1] == ["--"] else a.args
    header = run(a.new, ["--k", "2", "--p", "4"], True)[0]
    cols = header.split(",")
    ci = cols.index("classical_s")
    print("pair,which," + header)
    t = {"base": [], "new": []}
    ratios = []
    counts = {}
    for i in range(a.pairs):
        order = ("base", "new") if i % 2 == 0 else ("new", "base")
        got = {}
        for which in order:
            line = run(a.base if which == "base" else a.new, args, False)[-1]
            print(f"{i},{which},{line}", flush=True)
            f = line.split(",")
            got[which] = float(f[ci])
            t[which].append(got[which])
            counts.setdefault(which, set()).add(tuple(f[-4:]))
        ratios.append(got["new"] / got["base"])
    mb, mn = statistics.median(t["base"]), statistics.median(t["new"])
    print(f"# median classical_s: base {mb:.3f}, new {mn:.3f}; median of the pair ratios new/base "
          f"{statistics.median(ratios):.4f} (base/new {1 / statistics.median(ratios):.1f}x) over {len(ratios)} pairs")
    if counts["base"] != counts["new"] or len(counts["new"]) != 1:
        print(f"# COUNTS DIFFER: base {counts['base']} new {counts['new']}")
        return 1
    print(f"# counts (fve, fee, ff, non-generic) equal: {sorted(counts['new'])[0]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
