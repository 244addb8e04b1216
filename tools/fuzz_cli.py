#!/usr/bin/env python3
"""Black-box mutation fuzzing of the penumbra command-line tool (docs/reliability.md).

Takes the built `penumbra` binary and seed files (tests/data: scenes, meshes), makes mutated
cases (byte flips, deletions, duplications, numbers replaced by extreme values such as 1e308,
1e-400, 4000-digit integers or NaN, deep nesting, huge counts, long names, control characters, NUL
bytes, missing files, bad paths, extreme options) and runs `penumbra check`, `classify` and
`shadows` on each, every run under `timeout 20` and a 4 GB address-space limit, with its output
directed into a fresh temporary directory. Each run's outcome goes to a CSV: exit status or
signal, time, whether an output file was left after a failure, the first line of stderr. The
summary counts outcomes and lists every run that ended by a signal, with exit 1 (internal
error), by timeout, or left an output file after a failure, with the command that reproduces it
(its inputs are kept under OUT/cases/).

    python3 tools/fuzz_cli.py build/penumbra --cases 500 --seed 1 --commands check,classify,shadows

Exit status: 0 when every run ended with exit 0 or 2 and left nothing after a failure, 1 otherwise.
Python 3 standard library only.
"""

import argparse
import collections
import csv
import json
import os
import random
import re
import resource
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MESH_EXTS = (".off", ".obj", ".ply", ".stl")

EXTREME_NUMBERS = [
    "1e308", "-1e308", "1.7976931348623157e308", "1e309", "1e-400", "-1e-400", "4.9e-324",
    "1e99999", "1e-99999", "1e15", "1e16", "1e-15", "1e-16", "0", "-0", "0.0", "1e300", "1e-300",
    "9" * 4000, "-" + "7" * 4000, "1" + "0" * 400 + "/3", "1/" + "3" * 4000, "0." + "0" * 3000 + "1",
    "NaN", "nan", "Infinity", "-Infinity", "inf", "\"nan\"", "\"inf\"", "\"1/0\"", "\"0/0\"",
    "\"1/3\"", "\"-22/7\"", "\"1e-400\"", "\"0x1p3\"", "\"\"", "\" 1\"", "\"1 \"", "\"1//2\"",
    "true", "null", "[]", "{}", "\"\\u0000\"", "1e", "1.", ".5", "-", "+1", "01", "1e+",
    "123456789012345678901234567890.123456789012345678901234567890",
]
EXTREME_OPTION_NUMBERS = [
    "0", "-1", "1e308", "-1e308", "1e309", "1e-400", "1e99999", "1e-99999", "1e-300", "1e-12",
    "1e30", "-1e30", "nan", "inf", "-inf", "", "abc", "1/3", "9" * 4000, "1e-15", "1e15",
]
BAD_PATHS = [
    "does-not-exist.off", "missing/dir/mesh.obj", "", ".", "..", "/", "/dev/null", "/proc/self/mem",
    "/etc/shadow-nope.ply", "x" * 300 + ".off", ("d/" * 200) + "m.off", "mesh\u0000.off",
    "mesh.OFF", "mesh.txt", "mesh", "C:\\mesh.off", "mesh.off/", "~/mesh.off", "\u00e9\u00e8.obj",
    "mesh\n.off", "/tmp", "./../../../../../../../../etc/passwd.off",
]
CONTROL = ["\u0000", "\u0001", "\n", "\r", "\t", "\u001b[31m", "\u007f", "\u2028", "\ufeff", "\\u0000", "\\n", "\\ud800"]


def read_seeds(data_dir):
    """Scene seeds (path -> text) and mesh seeds (basename -> bytes) from tests/data."""
    scenes, meshes = {}, {}
    for dirpath, _, files in os.walk(data_dir):
        for f in sorted(files):
            p = os.path.join(dirpath, f)
            if f.endswith(".json"):
                with open(p, encoding="utf-8") as fh:
                    scenes[os.path.relpath(p, data_dir)] = fh.read()
            elif f.lower().endswith(MESH_EXTS):
                with open(p, "rb") as fh:
                    meshes[f] = fh.read()
    return scenes, meshes


# ---------------------------------------------------------------- byte-level mutations

def m_flip(rng, b):
    if not b:
        return b, "flip(empty)"
    b = bytearray(b)
    n = rng.choice([1, 1, 2, 4, 16])
    for _ in range(n):
        i = rng.randrange(len(b))
        b[i] = rng.randrange(256) if rng.random() < 0.5 else b[i] ^ (1 << rng.randrange(8))
    return bytes(b), f"flip x{n}"


def m_delete(rng, b):
    if not b:
        return b, "delete(empty)"
    i = rng.randrange(len(b))
    n = rng.choice([1, 2, 8, 64, len(b)])
    return b[:i] + b[i + n:], f"delete {n}@{i}"


def m_duplicate(rng, b):
    if not b:
        return b, "duplicate(empty)"
    i = rng.randrange(len(b))
    n = rng.choice([1, 4, 32, 256])
    k = rng.choice([1, 2, 10, 1000])
    return b[:i] + b[i:i + n] * (k + 1) + b[i + n:], f"duplicate {n}@{i} x{k}"


def m_truncate(rng, b):
    i = rng.randrange(len(b) + 1)
    return b[:i], f"truncate@{i}"


def m_insert_control(rng, b):
    i = rng.randrange(len(b) + 1)
    c = rng.choice(CONTROL).encode("utf-8", "surrogatepass")
    return b[:i] + c + b[i:], f"insert control {c!r}@{i}"


NUM_RE = re.compile(rb"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?(?:/\d+)?")


def m_number(rng, b):
    nums = list(NUM_RE.finditer(b))
    if not nums:
        return m_flip(rng, b)
    v = rng.choice(EXTREME_NUMBERS).encode()
    if rng.random() < 0.25:  # every number
        return NUM_RE.sub(lambda m: v, b), f"all numbers -> {v[:40]!r}"
    m = rng.choice(nums)
    return b[:m.start()] + v + b[m.end():], f"number {m.group()[:20]!r} -> {v[:40]!r}"


def m_scale(rng, b):
    """Every number scaled by 10^e (a generic scene scaled to extreme magnitudes)."""
    e = rng.choice([300, -300, 30, -30, 15, -15, 16, -16, 100, -100])

    def sc(m):
        t = m.group().decode()
        if "/" in t or "e" in t.lower():
            return m.group()
        return f"{t}e{e}".encode()
    return NUM_RE.sub(sc, b), f"scale 1e{e}"


MUTATORS_BYTES = [m_flip, m_delete, m_duplicate, m_truncate, m_insert_control, m_number, m_number, m_scale]


# ---------------------------------------------------------------- structural (JSON) mutations

def deep(n):
    return "[" * n + "1" + "]" * n


def s_deep_nesting(rng, doc, text):
    n = rng.choice([100, 1000, 10000, 100000, 500000])
    kind = rng.choice(["vertex", "comment", "root", "objects"])
    if kind == "root":
        return deep(n), f"deep nesting {n} (root)"
    if kind == "objects":
        return '{"objects": ' + deep(n) + "}", f"deep nesting {n} (objects)"
    if kind == "comment":
        return text.replace('{', '{"comment": ' + deep(n) + ", ", 1), f"deep nesting {n} (comment)"
    return text.replace("[[", "[" + deep(n) + ", [", 1), f"deep nesting {n} (vertex)"


def s_huge_count(rng, doc, text):
    objs = doc.get("objects")
    if not isinstance(objs, list) or not objs:
        return None
    n = rng.choice([100, 1000, 5000])
    what = rng.choice(["objects", "vertices"])
    if what == "objects":
        base = rng.choice(objs)
        new = []
        for i in range(n):
            o = dict(base)
            o["name"] = f"o{i}"
            o.pop("light", None)
            new.append(o)
        doc["objects"] = objs + new
        return json.dumps(doc), f"{n} copies of one object"
    o = rng.choice([o for o in objs if isinstance(o, dict)] or [None])
    if o is None or not isinstance(o.get("vertices"), list) or not o["vertices"]:
        return None
    o["vertices"] = o["vertices"] * n
    return json.dumps(doc), f"vertices x{n}"


def s_many_tiny(rng, doc, text):
    """1000 objects with tiny coordinates (issue 14: 1e-99999)."""
    n = rng.choice([200, 1000])
    e = rng.choice(["1e-99999", "1e-400", "1e-20"])
    objs = [{"name": "L", "light": True, "vertices": [[-1, -1, 10], [1, -1, 10], [0, 1, 10]]}]
    for i in range(n):
        objs.append({"name": f"t{i}", "vertices": [[i, 0, 5], [f"{i}.5", 0, 5], [i, f"{e}", 5]]})
    return json.dumps({"objects": objs}), f"{n} objects with {e}"


def s_name(rng, doc, text):
    objs = doc.get("objects")
    if not isinstance(objs, list) or not objs or not isinstance(objs[0], dict):
        return None
    o = rng.choice([o for o in objs if isinstance(o, dict)])
    v = rng.choice(["x" * 100000, "*", "", " ", "L\nL", "a\u0000b", "\u001b[2J", "\u00e9\u4e2d\U0001f600",
                    "a=b", "a b", "name," * 1000, "-o", "--light"])
    o["name"] = v
    return json.dumps(doc), f"name -> {v[:20]!r} ({len(v)} chars)"


def s_mesh_path(rng, doc, text):
    objs = doc.get("objects")
    if not isinstance(objs, list) or not objs or not isinstance(objs[-1], dict):
        return None
    o = rng.choice([o for o in objs if isinstance(o, dict)])
    p = rng.choice(BAD_PATHS)
    o.pop("vertices", None)
    o["mesh"] = p
    return json.dumps(doc), f"mesh path -> {p[:30]!r}"


def s_plane(rng, doc, text):
    vals = [[1, 0, 0], [0, 0, 0], [1.2e29, 1, 0], [1e-300, 0, 0], [1, 1, 1], ["1/3", "1/7", "1/11"],
            [1e308, 1e308, 0], [0, 1, 0], [1, 0]]
    key = rng.choice(["origin", "u", "v"])
    doc.setdefault("plane", {})
    if not isinstance(doc["plane"], dict):
        return None
    v = rng.choice(vals)
    doc["plane"][key] = v
    return json.dumps(doc), f"plane {key} -> {v}"


def s_types(rng, doc, text):
    objs = doc.get("objects")
    if not isinstance(objs, list) or not objs or not isinstance(objs[0], dict):
        return None
    o = rng.choice([o for o in objs if isinstance(o, dict)])
    key = rng.choice(["light", "vertices", "name", "mesh", "extra"])
    v = rng.choice([None, 1, "true", [], {}, [[0, 0, 0]], [[0, 0, 0]] * 3, [[1, 2]], "x", 1e400 if False else 1e308])
    o[key] = v
    return json.dumps(doc), f"object {key} -> {str(v)[:30]}"


STRUCT_MUTATORS = [s_deep_nesting, s_huge_count, s_many_tiny, s_name, s_name, s_mesh_path, s_mesh_path, s_plane, s_types]


def mutate_bytes(rng, b, depth=None):
    depth = depth or rng.choice([1, 1, 1, 2, 3])
    notes = []
    for _ in range(depth):
        b, note = rng.choice(MUTATORS_BYTES)(rng, b)
        notes.append(note)
    return b, "; ".join(notes)


# ---------------------------------------------------------------- points files and options

def points_text(rng):
    lines = []
    for _ in range(rng.choice([1, 3, 10])):
        lines.append(f"{rng.randint(-8, 8)} {rng.choice(['0', '1/3', '0.25', '-2.5', '3'])}")
    text = "\n".join(lines) + "\n"
    r = rng.random()
    if r < 0.5:
        return text, "points ok"
    if r < 0.6:
        return "0 0\n" * rng.choice([1000, 20000]), "many points"
    if r < 0.7:
        return rng.choice(EXTREME_NUMBERS) + " " + rng.choice(EXTREME_NUMBERS) + "\n", "extreme point"
    if r < 0.8:
        return "1 2\u00003 4\n", "NUL in points"
    b, note = mutate_bytes(rng, text.encode())
    return b.decode("utf-8", "surrogateescape"), "points " + note


def window_opts(rng):
    c = rng.random()
    if c < 0.5:
        return [], ""
    if c < 0.75:
        w = [str(rng.choice([-6, -1e-400, -1e30, 0, "-1/3"])), str(rng.choice([-6, 0, -1e308])),
             str(rng.choice([6, 1e308, 1e-400, 0, 1e30, "1/3"])), str(rng.choice([6, 1e308, 0]))]
        return ["--window"] + w, "window " + " ".join(w)
    w = [rng.choice(EXTREME_OPTION_NUMBERS) for _ in range(4)]
    if rng.random() < 0.2:
        w = w[:rng.randrange(4)]
    return ["--window"] + w, "window " + " ".join(x[:12] for x in w)


def shadows_opts(rng, out):
    opts, notes = ["-o", os.path.join(out, "result.json")], []
    w, note = window_opts(rng)
    if w:
        opts += w
        notes.append(note)
    if rng.random() < 0.25:
        t = rng.choice(EXTREME_OPTION_NUMBERS)
        opts += ["--tolerance", t]
        notes.append(f"tolerance {t[:12]}")
    if rng.random() < 0.15:
        n = rng.choice(["*", "", "nope", "L", "L\n", "x" * 5000])
        opts += ["--light", n]
        notes.append(f"light {n[:12]!r}")
    if rng.random() < 0.1:
        t = rng.choice(["0", "-3", "100000", "abc", "1"])
        opts += ["--threads", t]
        notes.append(f"threads {t}")
    if rng.random() < 0.3:
        bad = rng.random() < 0.5
        svg = os.path.join(out, "no-such-dir", "s.svg") if bad else os.path.join(out, "s.svg")
        opts += ["--svg", svg]
        notes.append("svg into a missing folder" if bad else "svg")
    if rng.random() < 0.15:
        bad = rng.random() < 0.5
        png = os.path.join(out, "no-such-dir", "s.png") if bad else os.path.join(out, "s.png")
        opts += ["--png", png]
        notes.append("png into a missing folder" if bad else "png")
    if rng.random() < 0.05:
        opts += ["--curves"]
    return opts, notes


# ---------------------------------------------------------------- one case

def make_case(rng, scenes, meshes, case_dir):
    """Writes the inputs of one case into case_dir; returns (scene file name, mutation notes)."""
    seed_name = rng.choice(sorted(scenes))
    text = scenes[seed_name]
    notes = [f"seed {seed_name}"]
    # Every mesh seed is available next to the scene (the mesh scenes reference them).
    for name, data in meshes.items():
        with open(os.path.join(case_dir, name), "wb") as fh:
            fh.write(data)
    r = rng.random()
    if r < 0.15 and meshes:  # mutate a mesh file that the scene references
        ms = [k for k in sorted(scenes) if '"mesh"' in scenes[k]]
        if ms:
            seed_name = rng.choice(ms)
            text = scenes[seed_name]
            notes = [f"seed {seed_name}"]
        name = rng.choice(sorted(meshes))
        ext = rng.choice(MESH_EXTS)
        newname = "m" + ext
        b, note = mutate_bytes(rng, meshes[name])
        if rng.random() < 0.2:  # NaN/inf floats in a binary STL (issue 14)
            import struct
            tri = struct.pack("<3f", 0, 0, 1) + struct.pack("<9f", *[rng.choice([float("nan"), float("inf"), 1e38, 0.0, 5.0]) for _ in range(9)]) + b"\0\0"
            b, note, newname = b"\0" * 80 + struct.pack("<I", 1) + tri, "binary STL with nan/inf", "m.stl"
        with open(os.path.join(case_dir, newname), "wb") as fh:
            fh.write(b)
        try:
            doc = json.loads(text)
            for o in doc.get("objects", []):
                if isinstance(o, dict) and "mesh" in o:
                    o["mesh"] = newname
                    break
            text = json.dumps(doc)
        except ValueError:
            pass
        notes.append(f"mesh {name} as {newname}: {note}")
        data = text.encode()
    elif r < 0.55:
        b, note = mutate_bytes(rng, text.encode())
        data = b
        notes.append(note)
    else:
        try:
            doc = json.loads(text)
        except ValueError:
            doc = None
        res = None
        if isinstance(doc, dict):
            for _ in range(4):
                mut = rng.choice(STRUCT_MUTATORS)
                res = mut(rng, json.loads(text), text)
                if res:
                    break
        if res:
            data = res[0].encode("utf-8", "surrogatepass")
            notes.append(res[1])
        else:
            data, note = mutate_bytes(rng, text.encode())
            notes.append(note)
    scene_file = "scene.json"
    if rng.random() < 0.03:
        scene_file = rng.choice(["missing.json", "/nonexistent/scene.json", ".", "x" * 300 + ".json"])
        notes.append(f"scene path {scene_file[:20]!r}")
    with open(os.path.join(case_dir, "scene.json"), "wb") as fh:
        fh.write(data)
    ptext, pnote = points_text(rng)
    with open(os.path.join(case_dir, "points.txt"), "wb") as fh:
        fh.write(ptext.encode("utf-8", "surrogateescape"))
    notes.append(pnote)
    return scene_file, notes


def limit_resources(mem_bytes):
    def f():
        resource.setrlimit(resource.RLIMIT_AS, (mem_bytes, mem_bytes))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        os.setsid()
    return f


def run_one(binary, args, cwd, timeout, mem_bytes):
    cmd = ["timeout", "-k", "5", str(timeout), binary] + args
    t0 = time.monotonic()
    p = subprocess.run(cmd, cwd=cwd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE, preexec_fn=limit_resources(mem_bytes))
    dt = time.monotonic() - t0
    rc = p.returncode
    if rc < 0:
        outcome = "signal " + signal.Signals(-rc).name
    elif rc == 124:
        outcome = "timeout"
    elif rc == 137:
        outcome = "timeout (killed)"
    elif rc > 128 and rc - 128 in signal.valid_signals():
        outcome = "signal " + signal.Signals(rc - 128).name
    else:
        outcome = f"exit {rc}"
    err = p.stderr.decode("utf-8", "replace").strip().splitlines()
    return outcome, dt, (err[0] if err else "")[:300], cmd


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("binary", help="the built penumbra binary (build/penumbra)")
    ap.add_argument("--cases", type=int, default=200, help="number of mutated cases (default 200)")
    ap.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    ap.add_argument("--commands", default="check,classify,shadows", help="commands run on each case")
    ap.add_argument("--data", default=os.path.join(ROOT, "tests", "data"), help="seed folder (tests/data)")
    ap.add_argument("--out", default="fuzz-cli-out", help="folder of the CSV and of kept cases (default fuzz-cli-out)")
    ap.add_argument("--timeout", type=int, default=20, help="seconds per run (default 20)")
    ap.add_argument("--mem-gb", type=float, default=4, help="address-space limit per run in GB (default 4)")
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args()
    binary = os.path.abspath(a.binary)
    commands = [c for c in a.commands.split(",") if c]
    for c in commands:
        if c not in ("check", "classify", "shadows"):
            ap.error(f"unknown command {c!r} (check, classify, shadows)")
    scenes, meshes = read_seeds(a.data)
    if not scenes:
        ap.error(f"no seed scenes in {a.data}")
    rng = random.Random(a.seed)
    os.makedirs(os.path.join(a.out, "cases"), exist_ok=True)
    csv_path = os.path.join(a.out, f"fuzz_cli-seed{a.seed}.csv")
    mem = int(a.mem_gb * 1e9)
    counts = collections.Counter()
    findings = []
    t_start = time.monotonic()
    with open(csv_path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["case", "command", "outcome", "seconds", "left_output", "stderr_first_line", "mutation"])
        for case in range(a.cases):
            case_dir = tempfile.mkdtemp(prefix=f"penumbra-fuzz-{case}-")
            keep = False
            try:
                scene_file, notes = make_case(rng, scenes, meshes, case_dir)
                for cmdname in commands:
                    out = tempfile.mkdtemp(prefix="out-", dir=case_dir)
                    if cmdname == "check":
                        args = ["check", scene_file]
                    elif cmdname == "classify":
                        args = ["classify", scene_file, "--points", "points.txt", "-o", os.path.join(out, "classified.txt")]
                    else:
                        opts, extra = shadows_opts(rng, out)
                        args = ["shadows", scene_file] + opts
                    outcome, dt, err, cmd = run_one(binary, args, case_dir, a.timeout, mem)
                    left = []
                    if outcome != "exit 0":
                        for dp, _, fs in os.walk(out):
                            left += [os.path.relpath(os.path.join(dp, f), out) for f in fs]
                    mutation = "; ".join(notes + (extra if cmdname == "shadows" else []))
                    w.writerow([case, cmdname, outcome, f"{dt:.2f}", " ".join(left), err, mutation[:500]])
                    fh.flush()
                    counts[(cmdname, outcome)] += 1
                    bad = outcome not in ("exit 0", "exit 2") or bool(left)
                    if bad:
                        keep = True
                        kept = os.path.join(os.path.abspath(a.out), "cases", str(case))
                        rel = [os.path.relpath(x, case_dir) if x.startswith(case_dir) else x for x in cmd[5:]]
                        repro = (f"cd {shlex.quote(kept)} && (ulimit -v {mem // 1024}; timeout 20 "
                                 f"{shlex.quote(binary)} {' '.join(shlex.quote(x) for x in rel)})")
                        findings.append((case, cmdname, outcome, dt, left, err, mutation, repro))
                        if not a.quiet:
                            print(f"case {case} {cmdname}: {outcome}{' (left ' + ' '.join(left) + ')' if left else ''}: {err[:120]}", flush=True)
                if keep:
                    kept = os.path.join(a.out, "cases", str(case))
                    shutil.rmtree(kept, ignore_errors=True)
                    shutil.copytree(case_dir, kept, symlinks=True)
            finally:
                shutil.rmtree(case_dir, ignore_errors=True)
            if not a.quiet and (case + 1) % 50 == 0:
                print(f"... {case + 1} cases, {time.monotonic() - t_start:.0f} s", flush=True)
    total = time.monotonic() - t_start
    print(f"\nfuzz_cli: {a.cases} cases x {len(commands)} commands, seed {a.seed}, {total:.0f} s; CSV {csv_path}")
    for cmdname in commands:
        parts = [f"{o}: {n}" for (c, o), n in sorted(counts.items()) if c == cmdname]
        print(f"  {cmdname}: " + ", ".join(parts))
    if findings:
        print(f"\n{len(findings)} finding(s) (signal, exit 1, timeout, other exit, or output left after a failure):")
        for case, cmdname, outcome, dt, left, err, mutation, repro in findings:
            print(f"- case {case} {cmdname}: {outcome} after {dt:.1f} s{'; left ' + ' '.join(left) if left else ''}")
            print(f"    mutation: {mutation[:300]}")
            print(f"    stderr: {err[:200]}")
            print(f"    repro: {repro}")
    else:
        print("no findings: every run ended with exit 0 or 2 and left no output after a failure")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
