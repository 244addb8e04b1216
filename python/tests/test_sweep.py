"""Tests of python/sweep.py, the Dask sweep runner: a tiny grid on a 2-worker LocalCluster checked
against the penumbra CLI run directly (its JSON read here, not by the runner), failing tasks
(exit status, crash, timeout, memory limit) recorded while the others succeed, a resumed run that
runs nothing, and --retry-failed rerunning only the failed tasks.

Needs dask.distributed and the penumbra binary: $PENUMBRA_BINARY (ctest sets it), else
build/penumbra. Run from the repository root with
    python3 -m unittest discover -s python/tests -p test_sweep.py -v
"""

import contextlib
import csv
import io
import json
import logging
import os
import stat
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
PYDIR = os.path.dirname(HERE)
ROOT = os.path.dirname(PYDIR)
sys.path.insert(0, PYDIR)

import sweep  # noqa: E402

try:
    import dask.distributed  # noqa: F401
    HAVE_DASK = True
except ImportError:
    HAVE_DASK = False

PENUMBRA = os.environ.get("PENUMBRA_BINARY") or os.path.join(ROOT, "build", "penumbra")
HAVE_PENUMBRA = os.path.isfile(PENUMBRA) and os.access(PENUMBRA, os.X_OK)
SWEEP = os.path.join(PYDIR, "sweep.py")


def run_sweep(*args):
    """sweep.main in this process: (exit status, stderr)."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        code = sweep.main([str(a) for a in args])
    return code, err.getvalue()


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def cli(*args, cwd):
    r = subprocess.run([PENUMBRA] + [str(a) for a in args], cwd=cwd, capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        raise AssertionError("penumbra %s: %s" % (" ".join(map(str, args)), r.stderr))
    return r


class TempDirTest(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="penumbra_sweep_test_")
        self.dir = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    def path(self, name):
        return os.path.join(self.dir, name)


class GridAndTable(TempDirTest):
    """No Dask, no binary: the grid, sizes, the table's resume bookkeeping."""

    def test_int_lists_and_sizes(self):
        self.assertEqual(sweep.int_list("1-4"), [1, 2, 3, 4])
        self.assertEqual(sweep.int_list("3,7"), [3, 7])
        self.assertEqual(sweep.powers_of_two(4, 40), [4, 8, 16, 32])
        self.assertEqual(sweep.powers_of_two(16, 64), [16, 32, 64])
        self.assertEqual(sweep.parse_size("4G"), 4 << 30)
        self.assertEqual(sweep.parse_size("512M"), 512 << 20)
        with self.assertRaises(sweep.UsageError):
            sweep.int_list("5-2")
        with self.assertRaises(sweep.UsageError):
            sweep.parse_size("lots")

    def test_grid_with_family_seeds(self):
        a = sweep.parse_args(["--out", "x.csv", "--families", "cube:1-3", "cone", "--seeds", "7",
                              "--k", "10", "30", "--max-p", "8", "--measurements", "classical", "shadows"])
        tasks = sweep.make_grid(a)
        # cube: 3 seeds, cone: seed 7; 2 k, 2 p, 2 measurements
        self.assertEqual(len(tasks), (3 + 1) * 2 * 2 * 2)
        self.assertEqual({t["seed"] for t in tasks if t["family"] == "cone"}, {7})
        self.assertEqual({t["p"] for t in tasks}, {4, 8})
        self.assertEqual(tasks[0], {"measurement": "classical", "family": "cube", "k": 10, "p": 4,
                                    "seed": 1, "lights": 1})

    def test_table_skips_a_cut_line_and_appends_after_it(self):
        t = sweep.Table(self.path("t.csv"))
        row = {"measurement": "skeleton", "family": "cube", "k": 3, "p": 4, "seed": 1, "lights": 1,
               "status": "ok", "nodes": 43}
        t.append(row)
        t.append(dict(row, p=5, status="timeout", message="killed"))
        with open(self.path("t.csv"), "a") as f:
            f.write("skeleton,cube,3,6,1,1,1,o")       # a run killed while writing this row
        t2 = sweep.Table(self.path("t.csv"))
        self.assertEqual(t2.skipped_lines, 1)
        self.assertEqual(t2.done(), {("skeleton", "cube", "3", "4", "1", "1"): "ok",
                                     ("skeleton", "cube", "3", "5", "1", "1"): "timeout"})
        t2.append(dict(row, p=6))
        t3 = sweep.Table(self.path("t.csv"))
        self.assertEqual(t3.skipped_lines, 1)
        self.assertEqual(t3.done()[("skeleton", "cube", "3", "6", "1", "1")], "ok")
        self.assertEqual(t3.rows[-1]["nodes"], "43")

    def test_help_and_usage_errors(self):
        r = subprocess.run([sys.executable, SWEEP, "--help"], capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 0)
        self.assertIn("--scheduler", r.stdout)
        self.assertIn("--retry-failed", r.stdout)
        r = subprocess.run([sys.executable, SWEEP, "--out", self.path("t.csv"), "--families", "sphere",
                            "--k", "3", "--p", "4"], capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 2)
        self.assertIn("unknown family 'sphere'", r.stderr)
        self.assertFalse(os.path.exists(self.path("t.csv")))
        # --parquet into a missing folder: refused before anything runs or is written.
        r = subprocess.run([sys.executable, SWEEP, "--out", self.path("t.csv"), "--k", "3", "--p", "4",
                            "--parquet", self.path("no/such/t.parquet"), "--penumbra", PENUMBRA],
                           capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("--parquet", r.stderr)
        self.assertFalse(os.path.exists(self.path("t.csv")))


# One 2-worker LocalCluster for the tests below (started once: it takes seconds), given to the
# runner as a running cluster (--scheduler ADDRESS).
CLUSTER = None


def scheduler():
    global CLUSTER
    if CLUSTER is None:
        from dask.distributed import LocalCluster
        CLUSTER = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, memory_limit=0,
                               dashboard_address=None, silence_logs=logging.ERROR)
    return CLUSTER.scheduler_address


def tearDownModule():
    if CLUSTER is not None:
        CLUSTER.close()


@unittest.skipUnless(HAVE_DASK, "dask.distributed not installed (pip install -r python/requirements.txt)")
@unittest.skipUnless(HAVE_PENUMBRA, "no penumbra binary at %s (make build)" % PENUMBRA)
class TinyGrid(TempDirTest):
    def test_rows_equal_the_cli(self):
        out = self.path("runs.csv")
        code, err = run_sweep("--penumbra", PENUMBRA, "--scheduler", scheduler(), "--families", "cube", "--k", 3, 4,
                              "--p", 4, 5, "--seeds", 1, "--measurements", "skeleton", "classical", "shadows",
                              "--out", out, "--export", self.path("paper"), "--parquet", self.path("runs.parquet"),
                              "--quiet")
        self.assertEqual(code, 0, err)
        rows = read_rows(out)
        self.assertEqual(len(rows), 12)
        # The Parquet copy: the same rows, the counts typed as numbers.
        import pandas as pd
        pq = pd.read_parquet(self.path("runs.parquet"))
        self.assertEqual(len(pq), 12)
        self.assertEqual(sorted(zip(pq["measurement"], pq["k"].astype(int), pq["p"].astype(int))),
                         sorted((r["measurement"], int(r["k"]), int(r["p"])) for r in rows))
        self.assertTrue(pd.api.types.is_numeric_dtype(pq["wall_s"]))
        for r in rows:
            if r["measurement"] == "classical":
                got = pq[(pq["measurement"] == "classical") & (pq["k"] == int(r["k"])) & (pq["p"] == int(r["p"]))]
                self.assertEqual(int(got["nodes"].iloc[0]), int(r["nodes"]))
        by = {(r["measurement"], int(r["k"]), int(r["p"])): r for r in rows}
        self.assertEqual(len(by), 12)
        for r in rows:
            self.assertEqual(r["status"], "ok", r)
            self.assertEqual(r["message"], "")
            self.assertGreater(float(r["wall_s"]), 0)
            self.assertGreater(float(r["peak_rss_mb"]), 0.5)
            self.assertLess(float(r["peak_rss_mb"]), 2000)
            self.assertTrue(r["hostname"] and r["machine"] and int(r["cores"]) >= 1)
            self.assertTrue(r["commit"] and r["version"])
        for k in (3, 4):
            for p in (4, 5):
                d = os.path.join(self.dir, "k%dp%d" % (k, p))
                os.mkdir(d)
                cli("generate", "cube", "--k", k, "--p", p, "--seed", 1, "-o", "scene.json", cwd=d)
                cli("skeleton", "scene.json", "--classical", "-o", "sk.json", cwd=d)
                cli("shadows", "scene.json", "-o", "sh.json", cwd=d)
                with open(os.path.join(d, "sk.json")) as f:
                    sk = json.load(f)
                with open(os.path.join(d, "sh.json")) as f:
                    sh = json.load(f)
                st = sk["stats"]
                for m in ("skeleton", "classical"):
                    r = by[(m, k, p)]
                    self.assertEqual(int(r["nodes"]), len(sk["nodes"]))
                    self.assertEqual(int(r["arcs"]), len(sk["arcs"]))
                    self.assertEqual(int(r["degeneracies"]), len(sk["degeneracies"]))
                    for c in ("vv", "vee", "eeee", "ev", "eee", "relevant_a", "relevant_b"):
                        self.assertEqual(int(r[c]), st[c], (m, k, p, c))
                    self.assertEqual(int(r["vv"]), sum(1 for n in sk["nodes"] if n["kind"] == "vv"))
                    gain2 = 1 - (st["relevant_a"] + st["relevant_b"]) / len(sk["arcs"])
                    self.assertAlmostEqual(float(r["gain2"]), gain2, places=8)
                r = by[("classical", k, p)]
                c = st["classical"]
                for col, key in (("classical_nodes", "nodes"), ("classical_vv", "vv"), ("fve", "fve"),
                                 ("fee", "fee"), ("ff", "ff")):
                    self.assertEqual(int(r[col]), c[key], (k, p, col))
                self.assertAlmostEqual(float(r["gain1"]), 1 - len(sk["nodes"]) / c["nodes"], places=8)
                self.assertEqual(float(by[("skeleton", k, p)]["gain1"]), -1.0)
                self.assertEqual(int(by[("skeleton", k, p)]["classical_nodes"]), 0)
                r = by[("shadows", k, p)]
                lights = [L for L in sh["stats"]["layers"] if L["light"] != "*"]
                self.assertEqual(len(lights), 1)
                a, b = lights[0]["arrangement_a"], lights[0]["arrangement_b"]
                self.assertEqual([int(r[c]) for c in ("traces_a", "edges_a", "kept_a", "traces_b", "edges_b", "kept_b")],
                                 [a["traces"], a["edges"], a["kept_edges"], b["traces"], b["edges"], b["kept_edges"]])
                self.assertEqual(int(r["skeleton_arcs"]), sh["stats"]["skeleton_arcs"])
                self.assertEqual(r["skeleton_scope"], "shadows")
        # The export: bench/paper_sweep.sh's two formats, which plot_experiments reads.
        with open(self.path("paper-skeleton.csv")) as f:
            self.assertEqual(f.readline().strip().split(","), sweep.SKELETON_BENCH)
        with open(self.path("paper-shadows.csv")) as f:
            self.assertEqual(f.readline().strip().split(","), sweep.SHADOWS_BENCH)
        exported = read_rows(self.path("paper-skeleton.csv"))
        self.assertEqual(len(exported), 4)  # the classical rows: the skeleton rows say nothing more
        self.assertEqual(len(read_rows(self.path("paper-shadows.csv"))), 4)
        try:
            import plot_experiments
        except ImportError:
            self.skipTest("matplotlib not installed: the export not drawn")
        with contextlib.redirect_stderr(io.StringIO()), contextlib.redirect_stdout(io.StringIO()):
            code = plot_experiments.main([self.path("paper-skeleton.csv"), self.path("paper-shadows.csv"),
                                          "--out", self.dir, "--table", self.path("gains.md")])
        self.assertEqual(code, 0)
        with open(self.path("gains.md")) as f:
            table = f.read()
        r = next(r for r in exported if (r["k"], r["p"]) == ("3", "4"))
        self.assertEqual(r["gain1"], "%.4f" % float(by[("classical", 3, 4)]["gain1"]))
        self.assertIn("| cube | 3 | 4 | 1 | %.3f | %.3f |" % (float(r["gain1"]), float(r["gain2"])), table)


WRAPPER = """#!/usr/bin/env bash
# penumbra, counted (one line per call in LOG); until OFF exists, p = 5 sleeps past any timeout,
# p = 6 crashes (SIGSEGV) and p = 7 allocates 8 GB.
echo "$*" >> '{log}'
if [ ! -e '{off}' ] && [ "$1" = generate ]; then
  case " $* " in
    *" --p 5 "*) sleep 60 ;;
    *" --p 6 "*) kill -SEGV $$ ;;
    *" --p 7 "*) exec '{python}' -c 'bytearray(8 << 30)' ;;
  esac
fi
exec '{penumbra}' "$@"
"""


@unittest.skipUnless(HAVE_DASK, "dask.distributed not installed (pip install -r python/requirements.txt)")
@unittest.skipUnless(HAVE_PENUMBRA, "no penumbra binary at %s (make build)" % PENUMBRA)
class FailuresAndResume(TempDirTest):

    def calls(self):
        if not os.path.exists(self.log):
            return []
        with open(self.log) as f:   # not the --version call that names the build
            return [c for c in f.read().splitlines() if c.split()[0] in ("generate", "skeleton")]

    def test_failures_resume_and_retry(self):
        self.log, off = self.path("calls.log"), self.path("OFF")
        wrapper = self.path("penumbra")
        with open(wrapper, "w") as f:
            f.write(WRAPPER.format(log=self.log, off=off, python=sys.executable, penumbra=PENUMBRA))
        os.chmod(wrapper, os.stat(wrapper).st_mode | stat.S_IXUSR)
        out = self.path("runs.csv")
        args = ["--scheduler", scheduler(), "--penumbra", wrapper, "--k", 3,
                "--p", 1, 4, 5, 6, 7, "--measurements", "skeleton", "--timeout", 4, "--memory-limit", "1G",
                "--out", out, "--quiet"]
        code, err = run_sweep(*args)
        self.assertEqual(code, 1, err)
        rows = read_rows(out)
        self.assertEqual(len(rows), 5)
        by = {int(r["p"]): r for r in rows}
        expected = {1: ("error", "p must be at least 4"), 4: ("ok", ""), 5: ("timeout", "timed out after"),
                    6: ("crash", "SIGSEGV"), 7: ("memory", "MemoryError")}
        for p, (status, message) in expected.items():
            self.assertEqual(by[p]["status"], status, by[p])
            self.assertIn(message, by[p]["message"], by[p])
        self.assertEqual(int(by[4]["nodes"]), 43)
        self.assertLess(float(by[5]["wall_s"]), 30)
        self.assertGreaterEqual(float(by[5]["wall_s"]), 4)
        self.assertIn("5 to run", err)
        first = len(self.calls())
        self.assertEqual(first, 6)   # 5 generate, 1 skeleton

        # Resumed: every task has its row, none runs (the wrapper is never called).
        code, err = run_sweep(*args)
        self.assertEqual(code, 1, err)
        self.assertIn("1 done ok, 4 failed before (rerun: --retry-failed); 0 to run", err)
        self.assertEqual(len(self.calls()), first)
        self.assertEqual(len(read_rows(out)), 5)

        # --retry-failed, the fakes off: only the 4 failed tasks run; p = 1 fails again.
        open(off, "w").close()
        code, err = run_sweep(*(args + ["--retry-failed"]))
        self.assertEqual(code, 1, err)
        self.assertIn("4 to run", err)
        new = self.calls()[first:]
        generated = sorted(int(c.split("--p ")[1].split()[0]) for c in new if c.startswith("generate"))
        self.assertEqual(generated, [1, 5, 6, 7])
        self.assertEqual(sum(1 for c in new if c.startswith("skeleton")), 3)
        rows = read_rows(out)
        self.assertEqual(len(rows), 9)
        status = sweep.Table(out).done()
        self.assertEqual({int(k[3]): s for k, s in status.items()},
                         {1: "error", 4: "ok", 5: "ok", 6: "ok", 7: "ok"})
        self.assertTrue(all(int(r["nodes"]) > 0 for r in rows[5:] if r["status"] == "ok"))


if __name__ == "__main__":
    unittest.main()
