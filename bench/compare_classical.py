#!/usr/bin/env python3
"""The classical count of two classical_bench binaries (bench/classical_bench.cpp) on the same
scenes: every scene under tests/data that reads, and generated scenes of the three families
(k <= 10, p <= 16, 3 seeds; with --large also k = 30, p = 32 ... 128). The counts FvE, FEE, FF
and the non-generic candidates must be equal; prints one line per scene and a summary, exits 1
on a difference (2 on a failing run of the new binary where the base one succeeds).

usage: python3 bench/compare_classical.py --base OLD/classical_bench --new build/bench/classical_bench [--large]
A base binary for a commit whose classical_counts has no phases is built from this bench source
with -DPENUMBRA_CLASSICAL_NO_PHASES (docs/benchmarks.md says how).
"""
import argparse
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def counts(binary, args):
    r = subprocess.run([binary, "--no-header", "--threads", "2"] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       text=True)
    if r.returncode != 0:
        return None, r.stderr.strip().splitlines()[-1] if r.stderr.strip() else f"exit {r.returncode}"
    cols = r.stdout.strip().split(",")
    return tuple(int(c) for c in cols[-4:]), None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--base", required=True)
    ap.add_argument("--new", required=True)
    ap.add_argument("--large", action="store_true")
    a = ap.parse_args()
    cases = [(str(p.relative_to(ROOT)), ["--scene", str(p)]) for p in sorted((ROOT / "tests" / "data").rglob("*.json"))]
    for fam in ("cube", "slices", "cone"):
        for k in (2, 5, 10):
            for p in (4, 8, 16):
                for seed in (1, 2, 3):
                    cases.append((f"{fam} k={k} p={p} seed={seed}", ["--family", fam, "--k", str(k), "--p", str(p),
                                                                      "--seed", str(seed)]))
    if a.large:
        for fam in ("cube", "slices", "cone"):
            for p in (32, 64, 128):
                cases.append((f"{fam} k=30 p={p} seed=1", ["--family", fam, "--k", "30", "--p", str(p), "--seed", "1"]))
    same = differ = refused = 0
    for name, args in cases:
        b, be = counts(a.base, args)
        n, ne = counts(a.new, args)
        if b is None and n is None:
            refused += 1
            print(f"{name}: refused by both ({be})")
            continue
        if b is None or n is None or b != n:
            differ += 1
            print(f"{name}: DIFFERENT base {b or be} new {n or ne}")
            continue
        same += 1
        print(f"{name}: fve {n[0]} fee {n[1]} ff {n[2]} non-generic {n[3]}")
    print(f"# {same} identical, {differ} different, {refused} refused by both, of {len(cases)}")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
