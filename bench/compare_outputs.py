#!/usr/bin/env python3
"""Refactors prove themselves: the outputs of a penumbra binary against those of a base commit.

Builds the base commit once in a git worktree (only the `penumbra` target, no tests, benches or
Python module), generates a fixed set of scenes with the BASE binary (so both sides read the same
files), runs `penumbra shadows SCENE -o result.json` and `penumbra skeleton SCENE -o skeleton.json`
with both binaries, and compares:

  * the exit status of every run;
  * result.json byte for byte, except the timings object `"seconds": {...}` of its stats;
  * skeleton.json byte for byte (it holds no timings);
  * for refused scenes (exit 2), the messages are compared too, but a different message is
    reported as a note, not a difference (error texts are allowed to improve).

The scene set (default): the three families cube, slices, cone with k = 5, 10, 20, 30 and
p = 4, 8, 16, 32, once with one light (seed 1) and once with two lights (seed 2): 96 scenes; plus
every scene in tests/data/*.json (18 today): 114 scenes in all. `--quick` keeps k <= 10 and
p <= 16 (54 scenes).

usage:
  python3 bench/compare_outputs.py [--base REV] [--new BUILD/penumbra] [--work DIR] [--quick]
                                   [--threads N] [--keep-going]
Prints one CSV line per scene and command (scene,command,base_exit,new_exit,verdict,base_s,new_s)
and a summary; exits 0 when every output is identical, 1 otherwise, 2 on a usage or build error.
"""
from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
SECONDS = re.compile(rb'"seconds"\s*:\s*\{[^{}]*\}')


def run(cmd, **kw):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, **kw)


def build_base(rev: str, work: Path) -> Path:
    sha = run(["git", "-C", str(REPO), "rev-parse", "--short=12", rev + "^{commit}"])
    if sha.returncode != 0:
        sys.exit(f"compare_outputs: '{rev}' is not a commit of {REPO}")
    sha = sha.stdout.decode().strip()
    tree = work / f"base-{sha}"
    binary = tree / "build" / "penumbra"
    if binary.exists():
        return binary
    if not tree.exists():
        r = run(["git", "-C", str(REPO), "worktree", "add", "--detach", str(tree), sha])
        if r.returncode != 0:
            sys.exit("compare_outputs: git worktree add failed:\n" + r.stderr.decode())
    print(f"# building the base {sha} in {tree}/build (penumbra only)", file=sys.stderr)
    cfg = ["cmake", "-S", str(tree), "-B", str(tree / "build"), "-DCMAKE_BUILD_TYPE=Release",
           "-DPENUMBRA_BUILD_TESTS=OFF", "-DPENUMBRA_BUILD_BENCH=OFF", "-DPENUMBRA_BUILD_PYTHON=OFF"]
    for cmd in (cfg, ["cmake", "--build", str(tree / "build"), "--target", "penumbra", "-j",
                      str(os.cpu_count() or 2)]):
        r = run(cmd)
        if r.returncode != 0:
            sys.exit("compare_outputs: building the base failed:\n" + r.stdout.decode()[-3000:] + r.stderr.decode()[-3000:])
    return binary


def scene_set(base: Path, scenes: Path, quick: bool) -> list[Path]:
    scenes.mkdir(parents=True, exist_ok=True)
    out = []
    ks = [5, 10] if quick else [5, 10, 20, 30]
    ps = [4, 8, 16] if quick else [4, 8, 16, 32]
    for family in ("cube", "slices", "cone"):
        for k in ks:
            for p in ps:
                for lights, seed in ((1, 1), (2, 2)):
                    f = scenes / f"{family}-k{k}-p{p}-l{lights}-s{seed}.json"
                    if not f.exists():
                        r = run([str(base), "generate", family, "--k", str(k), "--p", str(p), "--seed", str(seed),
                                 "--lights", str(lights), "-o", str(f)])
                        if r.returncode != 0:
                            sys.exit(f"compare_outputs: generate failed for {f.name}: {r.stderr.decode()}")
                    out.append(f)
    # The hand-made scenes are read where they are (mesh paths are relative to them).
    out += sorted((REPO / "tests" / "data").glob("*.json"))
    return out


def one(binary: Path, command: str, scene: Path, out: Path, threads: int):
    out.unlink(missing_ok=True)
    cmd = [str(binary), command, str(scene), "-o", str(out)]
    if threads:
        cmd += ["--threads", str(threads)]
    t0 = time.monotonic()
    r = run(cmd, timeout=3600)
    secs = time.monotonic() - t0
    data = out.read_bytes() if out.exists() else None
    return r.returncode, data, r.stderr.decode(errors="replace").strip(), secs


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--base", default="6f96267", help="the commit to compare against (default 6f96267)")
    ap.add_argument("--new", default=str(REPO / "build" / "penumbra"), help="the binary under test")
    ap.add_argument("--work", default=os.environ.get("PENUMBRA_COMPARE_DIR", "/tmp/penumbra-compare"),
                    help="where the base worktree, the scenes and the outputs go")
    ap.add_argument("--quick", action="store_true", help="only k <= 10, p <= 16 (36 + the tests/data scenes)")
    ap.add_argument("--threads", type=int, default=0, help="--threads for both binaries (default: all cores)")
    ap.add_argument("--keep-going", action="store_true", help="do not stop at the first difference")
    a = ap.parse_args()
    new = Path(a.new).resolve()
    if not new.exists():
        print(f"compare_outputs: {new}: no such binary", file=sys.stderr)
        return 2
    work = Path(a.work)
    work.mkdir(parents=True, exist_ok=True)
    base = build_base(a.base, work)
    scenes = scene_set(base, work / ("scenes-quick" if a.quick else "scenes"), a.quick)
    import tempfile
    outs = Path(tempfile.mkdtemp(prefix="out-", dir=work))  # one per run: several runs may share `work`
    print(f"# base {base}\n# new  {new}\n# {len(scenes)} scenes", file=sys.stderr)
    print("scene,command,base_exit,new_exit,verdict,base_s,new_s")
    diffs, notes, same = [], [], 0
    for scene in scenes:
        for command in ("shadows", "skeleton"):
            rb = one(base, command, scene, outs / f"base.{command}.json", a.threads)
            rn = one(new, command, scene, outs / f"new.{command}.json", a.threads)
            verdict = "identical"
            if rb[0] != rn[0]:
                verdict = "exit-differs"
            elif rb[0] == 0:
                b, n = rb[1] or b"", rn[1] or b""
                if command == "shadows":
                    b, n = SECONDS.sub(b'"seconds": {}', b), SECONDS.sub(b'"seconds": {}', n)
                if b != n:
                    verdict = "output-differs"
                    keep = outs / "differ" / f"{scene.stem}.{command}"
                    keep.mkdir(parents=True, exist_ok=True)
                    (keep / "base.json").write_bytes(b)
                    (keep / "new.json").write_bytes(n)
            elif rb[2] != rn[2]:
                verdict = "identical (message differs)"
                notes.append(f"{scene.name} {command}: base: {rb[2][:200]!r}\n    new: {rn[2][:200]!r}")
            print(f"{scene.name},{command},{rb[0]},{rn[0]},{verdict},{rb[3]:.3f},{rn[3]:.3f}", flush=True)
            if verdict.startswith("identical"):
                same += 1
            else:
                diffs.append(f"{scene.name} {command}: {verdict}")
                if not a.keep_going:
                    break
        if diffs and not a.keep_going:
            break
    print(f"# {same} identical, {len(diffs)} different", file=sys.stderr)
    for n in notes:
        print("# note: " + n, file=sys.stderr)
    for d in diffs:
        print("# DIFFERENT: " + d + (f" (kept in {outs / 'differ'})" if "output" in d else ""), file=sys.stderr)
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main())
