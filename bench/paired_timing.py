#!/usr/bin/env python3
"""Paired wall-clock runs of two penumbra binaries on the same command, alternating base and new
(base, new, new, base, ...) so that load on the machine falls on both alike.

usage:
  python3 bench/paired_timing.py --base BASE/penumbra --new NEW/penumbra [--runs 8] -- ARGS...
ARGS are penumbra's arguments; '{out}' in them becomes a fresh output path per run, e.g.
  python3 bench/paired_timing.py --base /tmp/b/penumbra --new build/penumbra -- shadows s.json -o {out}
Prints one CSV line per run (pair,which,seconds), then the ratio new/base of each pair and their
median. Exits 2 when a run fails.
"""
import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def timed(binary, args, out):
    cmd = [binary] + [a.replace("{out}", out) for a in args]
    t0 = time.monotonic()
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    if r.returncode != 0:
        sys.exit(f"paired_timing: {' '.join(cmd)} failed ({r.returncode}): {r.stderr.decode()[:500]}")
    return time.monotonic() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--base", required=True)
    ap.add_argument("--new", required=True)
    ap.add_argument("--runs", type=int, default=8, help="pairs (default 8)")
    ap.add_argument("args", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    args = a.args[1:] if a.args[:1] == ["--"] else a.args
    if not args:
        ap.error("penumbra's arguments are missing (after --)")
    ratios = []
    print("pair,which,seconds")
    with tempfile.TemporaryDirectory() as d:
        out = str(Path(d) / "out.json")
        timed(a.base, args, out)  # warm the page cache
        for i in range(a.runs):
            order = ("base", "new") if i % 2 == 0 else ("new", "base")
            t = {}
            for which in order:
                t[which] = timed(a.base if which == "base" else a.new, args, out)
                print(f"{i},{which},{t[which]:.4f}", flush=True)
            ratios.append(t["new"] / t["base"])
    print("# ratios new/base: " + " ".join(f"{r:.3f}" for r in ratios))
    print(f"# median ratio {statistics.median(ratios):.3f} over {len(ratios)} pairs")


if __name__ == "__main__":
    main()
