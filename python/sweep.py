#!/usr/bin/env python3
"""Run a sweep of penumbra measurements on Dask: a grid of random scenes (families x k x p x
seeds x lights) times measurements (skeleton, classical, shadows), one task per (scene,
measurement), on a LocalCluster using every core or on a running Dask cluster. Each task runs the
penumbra binary in child processes (`penumbra generate`, then `penumbra skeleton [--classical] --stats-only -o`
or `penumbra shadows -o`) and reads their JSON; a task that exits non-zero, crashes, times out or
runs out of memory is recorded as a row with its status and message and the sweep goes on.

usage: sweep.py --out TABLE.csv [--families F[:SEEDS] ...] --k K ... (--p P ... | --max-p N)
                [--seeds SEEDS] [--lights L ...] [--measurements M ...] [--export PREFIX] ...

One row per finished task is appended to TABLE.csv (flushed at once): the task's parameters, its
status and message, wall seconds, the child's peak RSS, the measured columns (those of
bench/skeleton_bench and bench/shadows_bench), the machine and the build. A rerun with the same
--out skips every task that already has a row (ok or failed) and reruns the failed ones only with
--retry-failed. --parquet FILE also writes the whole table as Parquet (pandas, pyarrow).
--export PREFIX writes PREFIX-skeleton.csv and PREFIX-shadows.csv, the ok rows of
the grid in the two CSV formats of bench/paper_sweep.sh (read by python/plot_experiments.py and
python/plot_benchmarks.py). docs/experiments.md, "Running sweeps (Dask)", says more.

Exit status: 0 every task of the grid ok; 1 some task not ok (its row says why; the table and the
export are written all the same); 2 bad usage or input.

This module needs only the standard library and dask.distributed (tqdm for the progress bar when
it is installed). It will become the submodule penumbra.sweep of the installable package
(issue 17, item 5).
"""

import argparse
import csv
import datetime
import io
import json
import os
import platform
import re
import resource
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import uuid

MEASUREMENTS = ("skeleton", "classical", "shadows")
FAMILIES = ("cube", "slices", "cone")
STATUSES = ("ok", "error", "crash", "timeout", "memory", "lost")

# A task is known by these (the resume key).
KEY = ["measurement", "family", "k", "p", "seed", "lights"]
RUN = ["threads", "status", "message", "wall_s", "peak_rss_mb", "started", "hostname", "machine",
       "cores", "build", "commit", "version"]
# The columns of bench/skeleton_bench and bench/shadows_bench (their CSV headers, in order).
SKELETON_BENCH = ("machine,cores,build,commit,algorithm,family,k,p,seed,threads,generate_s,nodes_s,"
                  "ev_arcs_s,eee_arcs_s,germs_s,classical_s,skeleton_s,peak_mb,nodes,vv,vee,eeee,arcs,"
                  "ev,eee,relevant_a,relevant_b,degeneracies,classical_nodes,classical_vv,fve,fee,ff,"
                  "gain1,gain2").split(",")
SHADOWS_BENCH = ("machine,cores,build,commit,family,k,p,seed,lights,threads,skeleton_scope,skeleton_s,"
                 "traces_s,trim_s,arrangement_a_s,filter_a_s,arrangement_b_s,filter_b_s,map_s,"
                 "verify_s,combined_s,output_s,shadows_s,total_s,raster_px,raster_s,peak_mb,"
                 "skeleton_arcs,traces_a,edges_a,kept_a,traces_b,edges_b,kept_b,boundary_curves,"
                 "gain3_a,gain3_b").split(",")
# In the table, peak_mb is peak_rss_mb and algorithm is always "product": not repeated.
_MEASURED = [c for c in SKELETON_BENCH + SHADOWS_BENCH
             if c not in KEY + RUN + ["algorithm", "peak_mb"]]
MEASURED = list(dict.fromkeys(_MEASURED))
COLUMNS = KEY + RUN + MEASURED

SHADOWS_PHASES = ["traces", "trim", "arrangement_a", "filter_a", "arrangement_b", "filter_b",
                  "map", "verify", "combined", "output"]
# What a child out of memory says (std::bad_alloc, GMP, the loader or thread creation under
# --memory-limit, i.e. RLIMIT_AS; Python in the tests): its status is "memory".
MEMORY_MESSAGES = re.compile(r"bad_alloc|cannot allocate memory|out of memory|memoryerror|"
                             r"failed to map segment|resource temporarily unavailable", re.I)


class UsageError(Exception):
    pass


# ---------------------------------------------------------------------------------------------
# The grid.

def int_list(text):
    """'1-10' -> 1..10; '3' -> [3]; '1,4,7' -> [1, 4, 7]."""
    out = []
    for part in str(text).split(","):
        part = part.strip()
        if not part:
            continue
        m = re.fullmatch(r"(\d+)-(\d+)", part)
        try:
            if m:
                a, b = int(m.group(1)), int(m.group(2))
                if b < a:
                    raise ValueError
                out += list(range(a, b + 1))
            else:
                out.append(int(part))
        except ValueError:
            raise UsageError("bad integer list '%s' (want N, A-B or N,M,...)" % text)
    return out


def powers_of_two(lo, hi):
    out, p = [], 4
    while p <= hi:
        if p >= lo:
            out.append(p)
        p *= 2
    return out


def build_grid(families, ks, ps, seeds, lights, measurements):
    """The tasks, in order family, k, p, seed, lights, measurement. `families` holds
    (family, seeds or None); None takes `seeds`."""
    tasks, seen = [], set()
    for fam, fam_seeds in families:
        for k in ks:
            for p in ps:
                for seed in (fam_seeds if fam_seeds is not None else seeds):
                    for L in lights:
                        for m in measurements:
                            t = {"measurement": m, "family": fam, "k": k, "p": p, "seed": seed,
                                 "lights": L}
                            if task_key(t) not in seen:
                                seen.add(task_key(t))
                                tasks.append(t)
    return tasks


def task_key(row):
    return tuple(str(row.get(c, "")).strip() for c in KEY)


def task_name(t):
    return "%s %s k=%s p=%s seed=%s%s" % (t["measurement"], t["family"], t["k"], t["p"], t["seed"],
                                           "" if str(t["lights"]) == "1" else " lights=%s" % t["lights"])


def parse_size(text):
    """'4G', '512M', '100k' (powers of 1024) or a number of bytes."""
    m = re.fullmatch(r"\s*(\d+(?:\.\d+)?)\s*([kKmMgGtT]?)[iI]?[bB]?\s*", str(text))
    if not m:
        raise UsageError("bad size '%s' (want e.g. 4G, 512M)" % text)
    return int(float(m.group(1)) * 1024 ** " KMGT".index(m.group(2).upper() or " "))


# ---------------------------------------------------------------------------------------------
# One child process: time and memory limits, its own peak RSS (wait4).

class Child:
    """What became of one child process."""

    def __init__(self, cmd):
        self.cmd = cmd
        self.status = "ok"
        self.code = 0
        self.stdout = ""
        self.stderr = ""
        self.wall_s = 0.0
        self.maxrss_kb = 0

    def message(self):
        """One line: the end of stderr (or what happened)."""
        text = " | ".join(l.strip() for l in self.stderr.strip().splitlines() if l.strip())
        if len(text) > 400:
            text = "..." + text[-397:]
        prog = os.path.basename(self.cmd[0]) + " " + self.cmd[1]
        if self.status == "timeout":
            what = "%s: timed out after %.1f s (killed)" % (prog, self.wall_s)
        elif self.code < 0:
            try:
                name = signal.Signals(-self.code).name
            except ValueError:
                name = "signal %d" % -self.code
            what = "%s: killed by %s" % (prog, name)
        elif self.code:
            what = "%s: exit status %d" % (prog, self.code)
        else:
            what = ""
        return "; ".join(s for s in (what, text) if s)


def _status_kb(pid, field):
    """A 'VmXXX:' field of /proc/PID/status in kB (0 when it cannot be read)."""
    try:
        with open("/proc/%s/status" % pid) as f:
            for line in f:
                if line.startswith(field + ":"):
                    return int(line.split()[1])
    except (OSError, ValueError, IndexError):
        pass
    return 0


def run_child(cmd, cwd, deadline=None, memory_bytes=None):
    """Run cmd (stdout and stderr into files of cwd) in its own session; kill its process group at
    `deadline` (time.monotonic()); RLIMIT_AS = memory_bytes (set in the child before exec).

    Peak RSS: the rusage wait4 returns for this one child (ru_maxrss). Linux folds into it the
    memory the child had at exec, a copy of this process's (the Dask worker's, about 60 MB), so
    ru_maxrss is the child's own peak when it is above this process's VmHWM; otherwise the
    highest VmHWM of /proc/PID/status read while the child ran (every 5-100 ms) is used, unless
    that is below 1 MB (read during the exec: no real figure), when ru_maxrss, an upper bound, is."""
    c = Child(cmd)
    n = len([f for f in os.listdir(cwd) if f.startswith("stdout")])
    out_path, err_path = os.path.join(cwd, "stdout%d" % n), os.path.join(cwd, "stderr%d" % n)

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (memory_bytes, memory_bytes))

    polled_kb = 0
    t0 = time.monotonic()
    with open(out_path, "wb") as out, open(err_path, "wb") as err:
        try:
            proc = subprocess.Popen(cmd, cwd=cwd, stdin=subprocess.DEVNULL, stdout=out, stderr=err,
                                    start_new_session=True,
                                    preexec_fn=limit if memory_bytes else None)
        except OSError as e:
            c.status, c.code, c.stderr = "error", 127, "cannot run %s: %s" % (cmd[0], e)
            return c
        killed = False
        delay = 0.005
        while True:
            # The child is reaped only here, so its pid cannot be reused before killpg.
            pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
            if pid:
                break
            polled_kb = max(polled_kb, _status_kb(proc.pid, "VmHWM"))
            if deadline is not None and not killed and time.monotonic() >= deadline:
                try:
                    os.killpg(proc.pid, signal.SIGKILL)
                except OSError:
                    pass
                killed = True
            time.sleep(delay)
            delay = min(delay * 2, 0.1)
    c.wall_s = time.monotonic() - t0
    c.code = os.waitstatus_to_exitcode(status)
    proc.returncode = c.code
    # Read after the child's exit: VmHWM only grows, so this bounds what the child inherited.
    inherited_kb = _status_kb("self", "VmHWM")
    # A child that ends within the first polls may have been read only while it was still being
    # exec'ed (VmHWM of a few kB: seen in CI, 4 kB): no real peak. Then the only sound figure is
    # ru_maxrss, an upper bound (it includes what the child inherited).
    if usage.ru_maxrss > inherited_kb or polled_kb < 1024:
        c.maxrss_kb = usage.ru_maxrss
    else:
        c.maxrss_kb = polled_kb
    with open(out_path, errors="replace") as f:
        c.stdout = f.read()
    with open(err_path, errors="replace") as f:
        c.stderr = f.read()
    if killed:
        c.status = "timeout"
    elif c.code != 0:
        if MEMORY_MESSAGES.search(c.stderr):
            c.status = "memory"
        elif c.code < 0:
            c.status = "crash"
        else:
            c.status = "error"
    return c


# ---------------------------------------------------------------------------------------------
# Reading the CLI's output.

def json_value(path, key, where):
    """The value of top-level `key` of the JSON object in `path`, decoded from the file's head or
    tail (penumbra writes skeleton stats first and shadows stats last, after megabytes of nodes or
    regions); the whole file is decoded when the key is not found there."""
    size = os.path.getsize(path)
    chunk = 1 << 20
    with open(path, "rb") as f:
        if where == "tail" and size > chunk:
            f.seek(size - chunk)
        text = f.read(chunk).decode("utf-8", errors="replace")
    i = text.rfind('"%s":' % key) if where == "tail" else text.find('"%s":' % key)
    if i >= 0:
        try:
            return json.JSONDecoder().raw_decode(text[i + len(key) + 3:].lstrip())[0]
        except ValueError:
            pass
    with open(path) as f:
        return json.load(f)[key]


def skeleton_phases(stdout):
    """(total seconds, {phase: seconds}) from the 'time: ...' line of `penumbra skeleton`."""
    m = re.search(r"^time: (\S+) s \([^;]*;(.*)\)\s*$", stdout, re.M)
    if not m:
        return float("nan"), {}
    phases = {}
    for part in m.group(2).split(","):
        pm = re.fullmatch(r"\s*(.+?) (\S+) s\s*", part)
        if pm:
            try:
                phases[pm.group(1)] = phases.get(pm.group(1), 0.0) + float(pm.group(2))
            except ValueError:
                pass
    return float(m.group(1)), phases


def skeleton_columns(path, stdout, classical):
    st = json_value(path, "stats", "head")
    try:
        degeneracies = len(json_value(path, "degeneracies", "tail"))
    except (KeyError, TypeError):
        degeneracies = 0
    total, ph = skeleton_phases(stdout)
    # The phase names of compute_skeleton and of the brute force, grouped as skeleton_bench does.
    group = {"nodes_s": ["vv+vee nodes", "vv", "vee", "eeee"], "ev_arcs_s": ["ev arcs", "ev"],
             "eee_arcs_s": ["eee arcs + eeee nodes", "eee"], "germs_s": ["germs"],
             "classical_s": ["classical"]}
    row = {col: sum(ph.get(n, 0.0) for n in names) for col, names in group.items()}
    c = st.get("classical") or {}
    arcs = st["ev"] + st["eee"]
    row.update({
        "skeleton_s": total, "nodes": st["nodes"], "vv": st["vv"], "vee": st["vee"], "eeee": st["eeee"],
        "arcs": st["arcs"], "ev": st["ev"], "eee": st["eee"], "relevant_a": st["relevant_a"],
        "relevant_b": st["relevant_b"], "degeneracies": degeneracies,
        "classical_nodes": c.get("nodes", 0), "classical_vv": c.get("vv", 0), "fve": c.get("fve", 0),
        "fee": c.get("fee", 0), "ff": c.get("ff", 0),
        # As skeleton_bench: gain1 = -1 without the classical count, gain2 = 0 without arcs.
        "gain1": 1.0 - st["nodes"] / c["nodes"] if classical and c.get("nodes") else -1.0,
        "gain2": 1.0 - (st["relevant_a"] + st["relevant_b"]) / arcs if arcs else 0.0,
    })
    return row


def shadows_columns(path, stdout):
    st = json_value(path, "stats", "tail")
    sec = st.get("seconds", {})
    row = {"skeleton_scope": st.get("skeleton_scope", ""), "skeleton_s": sec.get("skeleton", 0.0)}
    for ph in SHADOWS_PHASES:
        row[ph + "_s"] = sec.get(ph, 0.0)
    m = re.search(r"^time: .*\btotal (\S+) s\s*$", stdout, re.M)
    total = float(m.group(1)) if m else sum(sec.values())
    row.update({"total_s": total, "shadows_s": total - row["skeleton_s"], "raster_px": 0, "raster_s": 0.0,
                "skeleton_arcs": st.get("skeleton_arcs", 0)})
    sums = dict.fromkeys(["traces_a", "edges_a", "kept_a", "traces_b", "edges_b", "kept_b"], 0)
    curves = 0
    for layer in st.get("layers", []):
        if layer.get("light") == "*":
            curves = sum(layer.get("boundary_curves", {}).values())
            continue
        for x in "ab":
            a = layer.get("arrangement_" + x, {})
            sums["traces_" + x] += a.get("traces", 0)
            sums["edges_" + x] += a.get("edges", 0)
            sums["kept_" + x] += a.get("kept_edges", 0)
    row.update(sums)
    row["boundary_curves"] = curves
    # As Shadow_result::gain3_a/b: over the lights' arrangements, 0 without edges.
    for x in "ab":
        e, k = sums["edges_" + x], sums["kept_" + x]
        row["gain3_" + x] = (e - k) / e if e else 0.0
    return row


# ---------------------------------------------------------------------------------------------
# One task (runs on a Dask worker).

def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip().replace(",", " ")
    except OSError:
        pass
    return platform.processor() or platform.machine() or "unknown"


def machine_info():
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        cores = os.cpu_count() or 0
    return {"hostname": socket.gethostname(), "machine": cpu_model(), "cores": cores}


def run_task(task, cfg):
    """Generate the scene and measure it; returns the row (never raises for a child's failure)."""
    t0 = time.monotonic()
    row = dict(task)
    row.update(machine_info())
    row.update(cfg["build_info"])
    row["threads"] = cfg["threads"]
    row["started"] = datetime.datetime.now().astimezone().isoformat(timespec="seconds")
    deadline = t0 + cfg["timeout"] if cfg.get("timeout") else None
    pen, mem = cfg["penumbra"], cfg.get("memory_bytes")
    work = tempfile.mkdtemp(prefix="penumbra-sweep-", dir=cfg.get("work_dir") or None)
    children = []
    try:
        gen = run_child([pen, "generate", task["family"], "--k", str(task["k"]), "--p", str(task["p"]),
                         "--seed", str(task["seed"]), "--lights", str(task["lights"]), "-o", "scene.json"],
                        work, deadline, mem)
        children.append(gen)
        if gen.status == "ok":
            m = task["measurement"]
            if m == "shadows":
                cmd = [pen, "shadows", "scene.json", "--threads", str(cfg["threads"]), "-o", "out.json"]
            else:
                # --stats-only: the counts without the nodes and arcs (hundreds of MB at p = 128)
                cmd = [pen, "skeleton", "scene.json", "--threads", str(cfg["threads"]), "-o", "out.json", "--stats-only"]
                if m == "classical":
                    cmd.insert(3, "--classical")
            meas = run_child(cmd, work, deadline, mem)
            children.append(meas)
            if meas.status == "ok":
                out = os.path.join(work, "out.json")
                try:
                    row.update(shadows_columns(out, meas.stdout) if m == "shadows"
                               else skeleton_columns(out, meas.stdout, m == "classical"))
                except (OSError, ValueError, KeyError, TypeError) as e:
                    row["status"] = "error"
                    row["message"] = "reading %s's output: %s: %s" % (m, type(e).__name__, e)
        row["generate_s"] = gen.wall_s
        last = children[-1]
        row.setdefault("status", last.status)
        row.setdefault("message", last.message() if last.status != "ok" else "")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    row["wall_s"] = time.monotonic() - t0
    row["peak_rss_mb"] = max(c.maxrss_kb for c in children) / 1024.0
    return row


# ---------------------------------------------------------------------------------------------
# The table: one CSV, a row appended per finished task.

def fmt(v):
    if v is None:
        return ""
    if isinstance(v, float):
        return "%.10g" % v
    return str(v)


class Table:
    def __init__(self, path):
        self.path = path
        self.rows = []
        self.skipped_lines = 0
        self.columns = list(COLUMNS)
        if os.path.exists(path) and os.path.getsize(path) > 0:
            self._load()

    def _load(self):
        with open(self.path, newline="") as f:
            reader = csv.DictReader(f)
            columns = reader.fieldnames or []
            if "status" not in columns or any(c not in columns for c in KEY):
                raise UsageError("%s: not a sweep table (no %s columns)" % (self.path, ", ".join(KEY + ["status"])))
            for r in reader:
                # A line cut short (the runner killed while writing) or garbled: not a finished task.
                if None in r or None in r.values() or r.get("status") not in STATUSES:
                    self.skipped_lines += 1
                    continue
                self.rows.append(r)
        if columns != COLUMNS:
            # Another version's columns: rewrite with ours first, then theirs (atomically).
            self.columns = COLUMNS + [c for c in columns if c not in COLUMNS]
            self._rewrite()

    def _rewrite(self):
        tmp = self.path + ".tmp"
        with open(tmp, "w", newline="") as f:
            w = csv.DictWriter(f, self.columns, extrasaction="ignore")
            w.writeheader()
            for r in self.rows:
                w.writerow(r)
        os.replace(tmp, self.path)

    def done(self):
        """{key: status}: 'ok' when the task has an ok row, else the status of its last row."""
        out = {}
        for r in self.rows:
            k = task_key(r)
            if out.get(k) != "ok":
                out[k] = r["status"]
        return out

    def append(self, row):
        new = not os.path.exists(self.path) or os.path.getsize(self.path) == 0
        if not new:
            with open(self.path, "rb") as f:
                f.seek(-1, os.SEEK_END)
                ends_with_newline = f.read(1) == b"\n"
        rec = {c: fmt(row.get(c)) for c in self.columns}
        rec["message"] = " | ".join(l.strip() for l in rec.get("message", "").splitlines() if l.strip())
        buf = io.StringIO()
        w = csv.DictWriter(buf, self.columns, extrasaction="ignore", lineterminator="\n")
        if new:
            w.writeheader()
        w.writerow(rec)
        with open(self.path, "a", newline="") as f:
            if not new and not ends_with_newline:
                f.write("\n")
            f.write(buf.getvalue())
            f.flush()
            os.fsync(f.fileno())
        self.rows.append(rec)


# ---------------------------------------------------------------------------------------------
# Export into the CSV formats of bench/skeleton_bench and bench/shadows_bench.

def _bench_value(column, v):
    if v in (None, ""):
        return ""
    try:
        x = float(v)
    except ValueError:
        return v
    if column.startswith("gain"):
        return "%.4f" % x
    if column.endswith("_s"):
        return "%.3f" % x
    if column == "peak_mb":
        return "%.0f" % x
    return v


def export(table, tasks, prefix):
    """PREFIX-skeleton.csv (skeleton and classical rows; a skeleton row only when its scene has no
    classical row) and PREFIX-shadows.csv: the ok rows of the grid's tasks (the last ok row of
    each), in the grid's order. Returns the paths and row counts."""
    last_ok = {}
    for r in table.rows:
        if r["status"] == "ok":
            last_ok[task_key(r)] = r
    out = {"skeleton": [], "shadows": []}
    for t in tasks:
        r = last_ok.get(task_key(t))
        if r is None:
            continue
        if t["measurement"] == "skeleton" and task_key(dict(t, measurement="classical")) in last_ok:
            continue  # the classical row has the same counts, and more
        r = dict(r, peak_mb=r.get("peak_rss_mb", ""), algorithm="product")
        out["shadows" if t["measurement"] == "shadows" else "skeleton"].append(r)
    written = []
    for kind, columns in (("skeleton", SKELETON_BENCH), ("shadows", SHADOWS_BENCH)):
        path = "%s-%s.csv" % (prefix, kind)
        tmp = path + ".tmp"
        with open(tmp, "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(columns)
            for r in out[kind]:
                w.writerow([_bench_value(c, r.get(c, "")) for c in columns])
        os.replace(tmp, path)
        written.append((path, len(out[kind])))
    return written


# ---------------------------------------------------------------------------------------------
# Build description (on the client: the workers run the same binary).

def build_info(penumbra):
    here = os.path.dirname(os.path.realpath(penumbra))

    def git(*args):
        try:
            r = subprocess.run(["git", "-C", here] + list(args), capture_output=True, text=True, timeout=30)
            return r.returncode, r.stdout.strip()
        except (OSError, subprocess.SubprocessError):
            return 1, ""

    code, commit = git("rev-parse", "--short", "HEAD")
    if code != 0 or not commit:
        commit = "unknown"
    elif git("diff", "--quiet")[0] != 0:
        commit += "+dirty"
    try:
        r = subprocess.run([penumbra, "--version"], capture_output=True, text=True, timeout=30)
        version = r.stdout.strip().splitlines()[0] if r.returncode == 0 and r.stdout.strip() else commit
    except (OSError, subprocess.SubprocessError, IndexError):
        version = commit
    build = "unknown"
    d = here
    for _ in range(3):  # the binary's directory or a parent holds CMakeCache.txt
        cache = os.path.join(d, "CMakeCache.txt")
        if os.path.exists(cache):
            with open(cache, errors="replace") as f:
                m = re.search(r"^CMAKE_BUILD_TYPE:\w+=(.*)$", f.read(), re.M)
            t = (m.group(1).strip().lower() if m else "")
            build = "release" if t in ("release", "relwithdebinfo", "minsizerel") else "debug"
            break
        d = os.path.dirname(d)
    return {"commit": commit, "version": version, "build": build}


def default_penumbra():
    for p in ("build/penumbra",
              os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "build", "penumbra")):
        if os.path.isfile(p) and os.access(p, os.X_OK):
            return p
    return shutil.which("penumbra") or "build/penumbra"


# ---------------------------------------------------------------------------------------------
# Progress.

class Progress:
    def __init__(self, total, quiet=False):
        self.total, self.n, self.failed, self.t0 = total, 0, 0, time.monotonic()
        self.bar = None
        self.tty = sys.stderr.isatty()
        self.quiet = quiet
        if quiet or total == 0:
            return
        try:
            from tqdm import tqdm
            self.bar = tqdm(total=total, unit="task", file=sys.stderr, dynamic_ncols=True, smoothing=0.05)
        except ImportError:
            self.bar = None

    def update(self, row):
        self.n += 1
        if row["status"] != "ok":
            self.failed += 1
        if self.quiet:
            return
        what = "%s: %s" % (task_name(row), row["status"])
        if self.bar is not None:
            self.bar.set_postfix_str("not ok %d; last %s" % (self.failed, what), refresh=False)
            self.bar.update(1)
            if row["status"] != "ok":
                self.bar.write("%s: %s" % (what, row.get("message", "")), file=sys.stderr)
            return
        line = "[%d/%d, %d s, %d not ok] %s" % (self.n, self.total, time.monotonic() - self.t0,
                                                self.failed, what)
        if self.tty:
            sys.stderr.write("\r\033[K" + line + ("\n" if row["status"] != "ok" else ""))
        else:
            sys.stderr.write(line + ("  (%s)" % row.get("message", "") if row["status"] != "ok" else "") + "\n")
        sys.stderr.flush()

    def close(self):
        if self.bar is not None:
            self.bar.close()
        elif self.tty and self.n and not self.quiet:
            sys.stderr.write("\n")


# ---------------------------------------------------------------------------------------------
# The command line.

def parse_args(argv):
    ap = argparse.ArgumentParser(
        prog="sweep.py", description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="Example (the paper's protocol up to p = 16, docs/experiments.md):\n"
               "  python3 python/sweep.py --families cube:1-10 slices:1 cone:1 --k 10 30 50 --max-p 16 \\\n"
               "      --measurements classical shadows --out runs.csv --export docs/experiments/paper\n")
    g = ap.add_argument_group("grid")
    g.add_argument("--families", nargs="+", default=["cube"], metavar="F[:SEEDS]",
                   help="scene families (cube, slices, cone), each optionally with its own seeds, e.g. "
                        "cube:1-10 slices:1 (default: cube)")
    g.add_argument("--k", nargs="+", default=[], metavar="K", help="numbers of spheres (lists: 10 30 50 or 3-5)")
    g.add_argument("--p", nargs="+", default=[], metavar="P", help="points per sphere (at least 4)")
    g.add_argument("--max-p", type=int, metavar="N", help="p = 4, 8, 16, ... up to N (as bench/paper_sweep.sh)")
    g.add_argument("--min-p", type=int, default=4, metavar="N", help="with --max-p: from N (default 4)")
    g.add_argument("--seeds", default="1", metavar="SEEDS",
                   help="seeds of the families without their own (default 1; 1-10)")
    g.add_argument("--lights", nargs="+", default=["1"], metavar="L", help="lights per scene (default 1)")
    g.add_argument("--measurements", nargs="+", default=["classical", "shadows"], choices=MEASUREMENTS,
                   help="skeleton: penumbra skeleton; classical: skeleton --classical (gain1, gain2); "
                        "shadows: penumbra shadows (gain3). Default: classical shadows")
    o = ap.add_argument_group("output")
    o.add_argument("--out", required=True, metavar="TABLE.csv",
                   help="the table, appended per finished task (resumed when it exists)")
    o.add_argument("--export", metavar="PREFIX", help="then write PREFIX-skeleton.csv and PREFIX-shadows.csv "
                   "(the grid's ok rows, in bench/paper_sweep.sh's formats)")
    o.add_argument("--parquet", metavar="FILE.parquet",
                   help="then write the whole table as Parquet (typed columns; needs pandas and pyarrow)")
    o.add_argument("--retry-failed", action="store_true", help="rerun the tasks whose rows are not ok")
    o.add_argument("--fresh", action="store_true", help="start a new table (the old one is renamed TABLE.csv.old)")
    o.add_argument("--dry-run", action="store_true", help="list the tasks that would run, run nothing")
    o.add_argument("--quiet", action="store_true", help="no progress bar")
    r = ap.add_argument_group("tasks")
    r.add_argument("--penumbra", default=None, metavar="PATH", help="the penumbra binary (default build/penumbra); "
                   "the same path must work on every worker")
    r.add_argument("--threads", type=int, default=1, metavar="N", help="--threads of each penumbra process (default 1)")
    r.add_argument("--timeout", type=float, metavar="SECONDS", help="per task (generate + measurement); killed past it")
    r.add_argument("--memory-limit", metavar="SIZE", help="address space of each penumbra process (RLIMIT_AS), e.g. 4G")
    r.add_argument("--work-dir", metavar="DIR",
                   help="where the tasks write their scene and JSON (default: the temp dir)")
    c = ap.add_argument_group("cluster")
    c.add_argument("--scheduler", metavar="ADDRESS",
                   help="a running Dask scheduler (tcp://host:8786); default: a LocalCluster")
    c.add_argument("--workers", type=int, metavar="N",
                   help="LocalCluster workers, one thread each (default: every core)")
    return ap.parse_args(argv)


def make_grid(a):
    families = []
    for f in a.families:
        name, _, seeds = f.partition(":")
        if name not in FAMILIES:
            raise UsageError("unknown family '%s' (cube, slices, cone)" % name)
        families.append((name, int_list(seeds) if seeds else None))
    ks = [k for t in a.k for k in int_list(t)]
    ps = [p for t in a.p for p in int_list(t)]
    if a.max_p is not None:
        ps += powers_of_two(a.min_p, a.max_p)
    lights = [L for t in a.lights for L in int_list(t)]
    if not ks or not ps:
        raise UsageError("give --k and --p (or --max-p)")
    return build_grid(families, ks, ps, int_list(a.seeds), lights, a.measurements)


def start_client(a):
    from dask.distributed import Client, LocalCluster
    if a.scheduler:
        return Client(a.scheduler), None
    import logging
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        cores = os.cpu_count() or 1
    cluster = LocalCluster(n_workers=a.workers or cores, threads_per_worker=1, processes=True,
                           memory_limit=0, dashboard_address=None, silence_logs=logging.ERROR)
    return Client(cluster), cluster


def main(argv=None):
    try:
        a = parse_args(argv)
        tasks = make_grid(a)
        if a.threads < 1:
            raise UsageError("--threads must be at least 1")
        if a.timeout is not None and a.timeout <= 0:
            raise UsageError("--timeout must be positive")
        memory = parse_size(a.memory_limit) if a.memory_limit else None
        penumbra = os.path.abspath(a.penumbra or default_penumbra())
        if not (os.path.isfile(penumbra) and os.access(penumbra, os.X_OK)):
            raise UsageError("%s: no penumbra binary there (build it: make build; or --penumbra PATH)" % penumbra)
        if a.parquet:
            try:
                import pandas  # noqa: F401
                import pyarrow  # noqa: F401
            except ImportError as e:
                raise UsageError("--parquet needs pandas and pyarrow (%s; pip install -r python/requirements.txt)" % e)
            folder = os.path.dirname(os.path.abspath(a.parquet))
            if not os.path.isdir(folder):
                raise UsageError("--parquet %s: no folder %s" % (a.parquet, folder))
        if a.fresh and os.path.exists(a.out):
            os.replace(a.out, a.out + ".old")
        table = Table(a.out)
    except (UsageError, OSError) as e:
        print("sweep.py: error: %s" % e, file=sys.stderr)
        return 2
    if table.skipped_lines:
        print("sweep.py: %s: %d unfinished or garbled line(s) ignored" % (a.out, table.skipped_lines), file=sys.stderr)
    done = table.done()
    todo = [t for t in tasks if task_key(t) not in done or (a.retry_failed and done[task_key(t)] != "ok")]
    n_ok = sum(1 for t in tasks if done.get(task_key(t)) == "ok")
    n_failed = sum(1 for t in tasks if task_key(t) in done and done[task_key(t)] != "ok")
    print("sweep.py: %d task(s) in the grid: %d done ok, %d failed before%s; %d to run" % (
        len(tasks), n_ok, n_failed, " (rerun: --retry-failed)" if n_failed and not a.retry_failed else "",
        len(todo)), file=sys.stderr)
    if a.dry_run:
        for t in todo:
            print(task_name(t))
        return 0
    t0 = time.monotonic()
    if todo:
        cfg = {"penumbra": penumbra, "threads": a.threads, "timeout": a.timeout, "memory_bytes": memory,
               "work_dir": os.path.abspath(a.work_dir) if a.work_dir else None, "build_info": build_info(penumbra)}
        try:
            run_all(a, todo, cfg, table)
        except KeyboardInterrupt:
            print("\nsweep.py: interrupted; the finished tasks are in %s (rerun to resume)" % a.out, file=sys.stderr)
            return 130
    status = table.done()
    bad = [t for t in tasks if status.get(task_key(t)) != "ok"]
    print("sweep.py: ran %d task(s) in %.1f s; the grid: %d ok, %d not ok; table %s" % (
        len(todo), time.monotonic() - t0, len(tasks) - len(bad), len(bad), a.out), file=sys.stderr)
    last = {}
    for r in table.rows:
        last[task_key(r)] = r
    for t in bad[:20]:
        r = last.get(task_key(t), {})
        print("  %s: %s %s" % (task_name(t), r.get("status", "?"), r.get("message", "")), file=sys.stderr)
    if len(bad) > 20:
        print("  ... %d more" % (len(bad) - 20), file=sys.stderr)
    if a.export:
        for path, n in export(table, tasks, a.export):
            print("sweep.py: wrote %s (%d row(s))" % (path, n), file=sys.stderr)
    if a.parquet:
        n = write_parquet(a.out, a.parquet)
        print("sweep.py: wrote %s (%d row(s))" % (a.parquet, n), file=sys.stderr)
    return 1 if bad else 0


def write_parquet(table_csv, path):
    """The whole table (every row, every run) as Parquet: numeric columns typed (empty cells are
    missing values), the others strings; written to a temporary file, then renamed."""
    import pandas as pd
    df = pd.read_csv(table_csv, dtype=str, keep_default_na=False)
    for c in df.columns:
        if c in ("message", "hostname", "machine", "build", "commit", "version", "started", "status",
                 "measurement", "family", "skeleton_scope"):
            continue
        converted = pd.to_numeric(df[c].replace("", None), errors="coerce")
        if converted.notna().sum() == (df[c] != "").sum():  # every non-empty cell is a number
            df[c] = converted
    tmp = path + ".tmp"
    df.to_parquet(tmp, index=False)
    os.replace(tmp, path)
    return len(df)


def run_all(a, todo, cfg, table):
    from dask.distributed import as_completed
    task_fn = run_task
    if __name__ != "__main__":
        # Ship this module's code with the tasks, so that neither the scheduler nor the workers
        # need to import it (any cluster). Dask pickles functions of __main__ by value, others by
        # reference; a local function is pickled by cloudpickle, by value with what it calls from
        # a module registered so.
        import cloudpickle
        cloudpickle.register_pickle_by_value(sys.modules[__name__])

        def task_fn(task, cfg):
            return run_task(task, cfg)
    client, cluster = start_client(a)
    progress = Progress(len(todo), a.quiet)
    try:
        futures = {}
        run_id = uuid.uuid4().hex[:8]
        for i, t in enumerate(todo):
            # The biggest scenes first (Dask runs higher priorities first): a shorter makespan.
            cost = t["k"] * t["p"] * (2 if t["measurement"] == "classical" else 1)
            f = client.submit(task_fn, t, cfg, key="penumbra-%s-%d" % (run_id, i),
                              pure=False, priority=cost, retries=0)
            futures[f] = t
        for f in as_completed(futures):
            t = futures[f]
            try:
                row = f.result()
            except Exception as e:  # the worker died or the task raised: recorded, not fatal
                row = dict(t, status="lost", message="%s: %s" % (type(e).__name__, e), threads=cfg["threads"],
                           **cfg["build_info"])
            table.append(row)
            progress.update(row)
    finally:
        progress.close()
        client.close()
        if cluster is not None:
            cluster.close()


if __name__ == "__main__":
    sys.exit(main())
