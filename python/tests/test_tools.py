"""Tests of python/plot_benchmarks.py and python/show_result.py on small synthetic inputs.

Run from the repository root with either of
    python3 -m unittest discover -s python/tests -v
    python3 python/tests/test_tools.py
"""

import contextlib
import io
import json
import os
import re
import struct
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
PYDIR = os.path.dirname(HERE)
sys.path.insert(0, PYDIR)

import plot_benchmarks  # noqa: E402
import plot_experiments  # noqa: E402
import show_result  # noqa: E402

PLOT = os.path.join(PYDIR, "plot_benchmarks.py")
SHOW = os.path.join(PYDIR, "show_result.py")
EXPERIMENTS = os.path.join(PYDIR, "plot_experiments.py")

SHADOWS_CSV = """\
machine,cores,build,commit,family,k,p,seed,lights,threads,skeleton_s,traces_s,arrangement_a_s,filter_a_s,arrangement_b_s,filter_b_s,map_s,verify_s,combined_s,output_s,shadows_s,total_s,raster_px,raster_s,peak_mb,skeleton_arcs,traces_a,edges_a,kept_a,traces_b,edges_b,kept_b,boundary_curves,gain3_a,gain3_b
Test CPU,2,release,abc1234,cube,10,4,1,1,2,0.102,0.027,0.095,0.035,0.044,0.022,0.018,0.355,0.014,0.111,0.734,0.836,0,0.000,27,751,45,127,18,67,94,57,75,0.8583,0.3936
Test CPU,2,release,abc1234,cube,10,8,1,1,2,0.163,0.018,0.048,0.023,0.041,0.021,0.020,0.256,0.016,0.107,0.564,0.727,1024,1.125,31,1165,60,167,20,93,126,87,107,0.8802,0.3095
"""

SKELETON_CSV = """\
machine,cores,build,commit,algorithm,family,k,p,seed,threads,generate_s,nodes_s,ev_arcs_s,eee_arcs_s,germs_s,classical_s,skeleton_s,peak_mb,nodes,vv,vee,eeee,arcs,ev,eee,relevant_a,relevant_b,degeneracies,classical_nodes,classical_vv,fve,fee,ff,gain1,gain2
Test CPU,2,release,abc1234,product,cube,5,4,1,2,0.003,0.002,0.003,0.010,0.015,0.000,0.030,6,150,140,10,0,160,150,10,20,40,0,0,0,0,0,0,-1.0000,0.7000
Test CPU,2,release,abc1234,product,cube,5,8,1,2,0.005,0.004,0.005,0.014,0.023,0.000,0.046,6,252,233,19,0,265,246,19,28,50,0,0,0,0,0,0,-1.0000,0.7057
"""

CLASSIFY_CSV = """\
machine,cores,build,commit,family,k,p,seed,points,threads,generate_s,precompute_s,classify_s,us_per_point_per_thread,umbra,penumbra,full,penumbra_full
Test CPU,2,release,abc1234,cube,30,32,1,1000,2,0.195,0.674,5.152,10.30,132,643,224,0
"""

SHADOWS_FIGURES = ["shadows_time", "shadows_phases", "shadows_memory", "gain3",
                   "arrangement_sizes"]


def square(x0, y0, x1, y1, ccw=True):
    ring = [[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]
    return ring if ccw else ring[::-1]


def synthetic_result():
    """Window [0, 10]^2; umbra [4, 6]^2; penumbra [2, 8]^2 minus the umbra (one hole); full light
    the window minus [2, 8]^2 (one hole). Holes clockwise, as GeoJSON wants. Two layers: "L" and
    "*". By hand: umbra 2 * 2 = 4, penumbra 6 * 6 - 4 = 32, full 10 * 10 - 36 = 64."""
    regions = []
    boundaries = []
    for layer in ["L", "*"]:
        regions += [
            {"light": layer, "kind": "umbra",
             "geometry": {"type": "MultiPolygon", "coordinates": [[square(4, 4, 6, 6)]]}},
            {"light": layer, "kind": "penumbra",
             "geometry": {"type": "MultiPolygon",
                          "coordinates": [[square(2, 2, 8, 8), square(4, 4, 6, 6, ccw=False)]]}},
            {"light": layer, "kind": "full",
             "geometry": {"type": "MultiPolygon",
                          "coordinates": [[square(0, 0, 10, 10), square(2, 2, 8, 8, ccw=False)]]}},
        ]
        boundaries += [
            {"light": layer, "kind": "umbra-penumbra",
             "curves": [{"type": "segment", "polyline": square(4, 4, 6, 6)}]},
            {"light": layer, "kind": "penumbra-full",
             "curves": [{"type": "segment", "polyline": square(2, 2, 8, 8)[:3]},
                        {"type": "segment", "polyline": square(2, 2, 8, 8)[2:]}]},
        ]
    return {"format": "penumbra-shadows-1", "window": [0, 0, 10, 10],
            "window_exact": ["0", "0", "10", "10"], "tolerance": 0.01,
            "regions": regions, "boundaries": boundaries, "stats": {}}


EXPECTED_AREAS = {"umbra": 4.0, "penumbra": 32.0, "full": 64.0}


def png_size(path):
    """(width, height) of a PNG file; fails the caller's assertion if it is not a PNG."""
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        raise AssertionError("%s is not a PNG" % path)
    return struct.unpack(">II", head[16:24])


def run(*args):
    return subprocess.run([sys.executable] + list(args), capture_output=True, text=True,
                          timeout=300)


def parse_areas(stdout):
    areas = {}
    for m in re.finditer(r"^\s*(umbra|penumbra|full):\s+(\d+) polygon\(s\), (\d+) hole\(s\), "
                         r"area = (\S+)$", stdout, re.M):
        areas[m.group(1)] = float(m.group(4))
    return areas


class TempDirTest(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="penumbra_py_test_")
        self.dir = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    def write(self, name, text):
        path = os.path.join(self.dir, name)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        return path

    def assert_png(self, path, size):
        self.assertTrue(os.path.isfile(path), path)
        self.assertEqual(png_size(path), size, path)

    def assert_mode(self, path):
        mask = os.umask(0)
        os.umask(mask)
        self.assertEqual(os.stat(path).st_mode & 0o777, 0o666 & ~mask, path)

    def assert_no_temp_files(self, d):
        self.assertEqual([f for f in os.listdir(d) if f.startswith(".tmp-")], [])


def figure_px(name):
    w, h = plot_benchmarks.FIGSIZE[name]
    return int(round(w * plot_benchmarks.DPI)), int(round(h * plot_benchmarks.DPI))


class PlotBenchmarksTest(TempDirTest):
    def test_csv_files_of_both_kinds(self):
        sh = self.write("shadows.csv", SHADOWS_CSV)
        sk = self.write("skeleton.csv", SKELETON_CSV)
        out = os.path.join(self.dir, "figs")
        r = run(PLOT, sh, sk, "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in SHADOWS_FIGURES + ["skeleton_time"]:
            self.assert_png(os.path.join(out, name + ".png"), figure_px(name))
            self.assertIn(os.path.join(out, name + ".png"), r.stdout)
        self.assertEqual(sorted(os.listdir(out)),
                         sorted(n + ".png" for n in SHADOWS_FIGURES + ["skeleton_time"]))
        self.assertIn("shadows table, 2 row(s)", r.stderr)
        self.assertIn("skeleton table, 2 row(s)", r.stderr)

    def test_commit_filter(self):
        # Two commits in one table: --commits keeps one of them; an unknown one is an error.
        other = SHADOWS_CSV.replace("abc1234", "def5678").split("\n", 1)[1]
        sh = self.write("shadows.csv", SHADOWS_CSV + other)
        rows = plot_benchmarks.read_inputs([sh])
        kept = plot_benchmarks.keep_commits(rows, ["def"])
        self.assertEqual(len(rows["shadows"]), 4)
        self.assertEqual([r["commit"] for r in kept["shadows"]], ["def5678", "def5678"])
        out = os.path.join(self.dir, "figs")
        r = run(PLOT, sh, "--out", out, "--commits", "abc1234")
        self.assertEqual(r.returncode, 0, r.stderr)
        r = run(PLOT, sh, "--out", os.path.join(self.dir, "none"), "--commits", "zzz")
        self.assertEqual(r.returncode, 2)
        self.assertIn("no rows of commit zzz", r.stderr)
        self.assertIn("abc1234, def5678", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.dir, "none")))

    def test_commit_that_looks_like_a_number(self):
        # "5e19864" is a commit, not 5 x 10^19864: it must stay text and be selectable.
        sh = self.write("shadows.csv", SHADOWS_CSV.replace("abc1234", "5e19864"))
        rows = plot_benchmarks.read_inputs([sh])
        self.assertEqual({r["commit"] for r in rows["shadows"]}, {"5e19864"})
        self.assertEqual(len(plot_benchmarks.keep_commits(rows, ["5e19864"])["shadows"]), 2)

    def test_expected_pixel_sizes(self):
        # 150 dpi: e.g. the 8 x 5.5 in figures are 1200 x 825 pixels.
        self.assertEqual(plot_benchmarks.DPI, 150)
        self.assertEqual(figure_px("shadows_memory"), (1200, 825))
        self.assertEqual(figure_px("shadows_time"), (1500, 975))

    def test_header_detection(self):
        self.assertEqual(plot_benchmarks.classify_header(SHADOWS_CSV.split("\n")[0].split(","))[0],
                         "shadows")
        self.assertEqual(plot_benchmarks.classify_header(SKELETON_CSV.split("\n")[0].split(","))[0],
                         "skeleton")
        kind, reason = plot_benchmarks.classify_header(CLASSIFY_CSV.split("\n")[0].split(","))
        self.assertIsNone(kind)
        self.assertIn("unknown", reason)

    def test_unknown_csv_is_ignored_with_a_message(self):
        cl = self.write("classify.csv", CLASSIFY_CSV)
        sk = self.write("skeleton.csv", SKELETON_CSV)
        out = os.path.join(self.dir, "figs")
        r = run(PLOT, cl, sk, "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertRegex(r.stderr, r"classify\.csv:1: ignored: unknown benchmark header")
        self.assertEqual(os.listdir(out), ["skeleton_time.png"])

    def test_only_unknown_input_fails(self):
        cl = self.write("classify.csv", CLASSIFY_CSV)
        out = os.path.join(self.dir, "figs")
        r = run(PLOT, cl, "--out", out)
        self.assertEqual(r.returncode, 2)
        self.assertIn("error", r.stderr)
        self.assertFalse(os.path.exists(out))

    def test_missing_file_fails(self):
        r = run(PLOT, os.path.join(self.dir, "nope.csv"), "--out", self.dir)
        self.assertEqual(r.returncode, 2)
        self.assertIn("nope.csv: no such file", r.stderr)

    def test_markdown_blocks(self):
        md = self.write("bench.md", "# Benchmarks\n\nSome text.\n\n```sh\nbash bench/x.sh\n```\n\n"
                        "```\n" + CLASSIFY_CSV + "```\n\nMore text.\n\n```\n" + SHADOWS_CSV
                        + "```\n\n```csv\n" + SKELETON_CSV + "```\n")
        tables, messages = plot_benchmarks.read_input(md)
        self.assertEqual([(t.kind, len(t.rows)) for t in tables], [("shadows", 2), ("skeleton", 2)])
        self.assertEqual(len(messages), 1)
        self.assertIn("ignored fenced block", messages[0])
        row = tables[0].rows[1]
        self.assertEqual((row["k"], row["p"], row["raster_px"], row["commit"]),
                         (10, 8, 1024, "abc1234"))
        self.assertAlmostEqual(row["total_s"], 0.727)
        out = os.path.join(self.dir, "figs")
        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            written = plot_benchmarks.plot_all([md], out)
        self.assertIn("bench.md:17: shadows table, 2 row(s)", err.getvalue())
        self.assertEqual(len(written), len(SHADOWS_FIGURES) + 1)
        for w in written:
            name = os.path.splitext(os.path.basename(w))[0]
            self.assert_png(w, figure_px(name))
            self.assert_mode(w)
        self.assert_no_temp_files(out)

    def test_concatenated_csv(self):
        # Two runs' outputs in one file: a repeated header is skipped, a different one starts a
        # new table, rows of the wrong width are skipped with a message.
        lines = SHADOWS_CSV.splitlines()
        text = "\n".join(lines[:2] + [lines[0], lines[2], "a,b,c"]) + "\n" + SKELETON_CSV
        tables, messages = plot_benchmarks.parse_lines(text.splitlines(), "x.csv")
        self.assertEqual([(t.kind, len(t.rows)) for t in tables], [("shadows", 2), ("skeleton", 2)])
        self.assertEqual(len(messages), 1)
        self.assertIn("x.csv:5: ignored row with 3 fields", messages[0])


def experiment_csvs():
    """Skeleton and shadows CSV rows of the paper's protocol in miniature: the cube family with two
    seeds of (k=10, p=4) whose gains average by hand (gain1 0.2 and 0.4 -> 0.3; gain2 0.8 and 0.9
    -> 0.85; gain3_a 0.6 and 0.8 -> 0.7; gain3_b 0.1 and 0.3 -> 0.2), one slices scene, and one
    cone scene without the classical count (gain1 = -1: no value)."""
    sk_head, sk_row = SKELETON_CSV.splitlines()[0], SKELETON_CSV.splitlines()[1].split(",")
    sh_head, sh_row = SHADOWS_CSV.splitlines()[0], SHADOWS_CSV.splitlines()[1].split(",")
    skc, shc = sk_head.split(","), sh_head.split(",")

    def sk(family, k, p, seed, g1, g2):
        r = list(sk_row)
        for c, v in (("family", family), ("k", k), ("p", p), ("seed", seed), ("gain1", g1), ("gain2", g2)):
            r[skc.index(c)] = str(v)
        return ",".join(r)

    def sh(family, k, p, seed, ga, gb):
        r = list(sh_row)
        for c, v in (("family", family), ("k", k), ("p", p), ("seed", seed), ("gain3_a", ga), ("gain3_b", gb)):
            r[shc.index(c)] = str(v)
        return ",".join(r)
    skeleton = "\n".join([sk_head, sk("cube", 10, 4, 1, 0.2, 0.8), sk("cube", 10, 4, 2, 0.4, 0.9),
                          sk("slices", 10, 4, 1, 0.5, 0.95), sk("cone", 10, 4, 1, -1, 0.9)]) + "\n"
    shadows = "\n".join([sh_head, sh("cube", 10, 4, 1, 0.6, 0.1), sh("cube", 10, 4, 2, 0.8, 0.3),
                         sh("slices", 10, 4, 1, 0.75, 0.25), sh("cone", 10, 4, 1, 0.7, 0.05)]) + "\n"
    return skeleton, shadows


class PlotExperimentsTest(TempDirTest):
    def test_gains_averaged_per_family_k_p(self):
        skeleton, shadows = experiment_csvs()
        sk, sh = self.write("paper-skeleton.csv", skeleton), self.write("paper-shadows.csv", shadows)
        table = os.path.join(self.dir, "gains.md")
        r = run(EXPERIMENTS, sk, sh, "--out", self.dir, "--table", table)
        self.assertEqual(r.returncode, 0, r.stderr)
        w, h = plot_experiments.FIGSIZE
        self.assert_png(os.path.join(self.dir, "paper_gains.png"),
                        (int(round(w * plot_benchmarks.DPI)), int(round(h * plot_benchmarks.DPI))))
        with open(table, encoding="utf-8") as f:
            lines = f.read().splitlines()
        rows = {tuple(c.strip() for c in l.strip("|").split("|"))[:3]: [c.strip() for c in l.strip("|").split("|")]
                for l in lines[2:]}
        self.assertEqual(rows[("cube", "10", "4")][3:], ["2", "0.300", "0.850", "0.700", "0.200"])
        self.assertEqual(rows[("slices", "10", "4")][3:], ["1", "0.500", "0.950", "0.750", "0.250"])
        self.assertEqual(rows[("cone", "10", "4")][3:], ["1", "–", "0.900", "0.700", "0.050"])
        self.assertEqual(len(lines), 2 + 3)  # families in the paper's order, one row each
        self.assertEqual([l.split("|")[1].strip() for l in lines[2:]], ["cube", "slices", "cone"])
        self.assert_no_temp_files(self.dir)

    def test_wrong_csv_fails_without_output(self):
        skeleton, shadows = experiment_csvs()
        sk, sh = self.write("paper-skeleton.csv", skeleton), self.write("paper-shadows.csv", shadows)
        r = run(EXPERIMENTS, sh, sk, "--out", self.dir)  # swapped
        self.assertEqual(r.returncode, 2)
        self.assertIn("no skeleton_bench table", r.stderr)
        r = run(EXPERIMENTS, sk, os.path.join(self.dir, "missing.csv"), "--out", self.dir)
        self.assertEqual(r.returncode, 2)
        self.assertIn("missing.csv: no such file", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.dir, "paper_gains.png")))


class ShowResultTest(TempDirTest):
    def setUp(self):
        super().setUp()
        self.result = synthetic_result()
        self.path = self.write("result.json", json.dumps(self.result))

    def test_areas_by_hand(self):
        for layer in ["*", "L"]:
            areas = show_result.region_areas(self.result, layer)
            for kind, a in EXPECTED_AREAS.items():
                self.assertAlmostEqual(areas[kind], a, places=12)

    def test_shoelace(self):
        self.assertAlmostEqual(show_result.ring_signed_area(square(0, 0, 3, 2)), 6.0)
        self.assertAlmostEqual(show_result.ring_signed_area(square(0, 0, 3, 2, ccw=False)), -6.0)
        # A triangle without its closing point, and a hole given counter-clockwise.
        self.assertAlmostEqual(show_result.ring_signed_area([(0, 0), (4, 0), (0, 3)]), 6.0)
        self.assertAlmostEqual(show_result.polygon_area([square(0, 0, 4, 4), square(1, 1, 2, 2)]),
                               15.0)

    def test_default_layer_png_and_stdout(self):
        out = os.path.join(self.dir, "out.png")
        r = run(SHOW, self.path, "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assert_png(out, show_result.png_size(self.result["window"]))
        # Square window: 6.6 in of plot + margins = 11 x 8 in at 150 dpi.
        self.assertEqual(png_size(out), (1650, 1200))
        areas = parse_areas(r.stdout)
        self.assertEqual(set(areas), set(EXPECTED_AREAS))
        for kind, a in EXPECTED_AREAS.items():
            self.assertAlmostEqual(areas[kind], a, places=9, msg=kind)
        self.assertIn("layer '*'", r.stdout)
        self.assertRegex(r.stdout, r"penumbra:\s+1 polygon\(s\), 1 hole\(s\)")
        self.assertIn("umbra-penumbra 1, penumbra-full 2", r.stdout)
        self.assertIn("wrote " + out, r.stdout)
        self.assert_mode(out)
        self.assert_no_temp_files(self.dir)

    def test_layer_curves_only_and_default_out(self):
        r = run(SHOW, self.path, "--layer", "L", "--curves-only")
        self.assertEqual(r.returncode, 0, r.stderr)
        out = os.path.join(self.dir, "result_L.png")
        self.assert_png(out, (1650, 1200))
        self.assertEqual(parse_areas(r.stdout), EXPECTED_AREAS)

    def test_unknown_layer(self):
        out = os.path.join(self.dir, "out.png")
        r = run(SHOW, self.path, "--layer", "nope", "--out", out)
        self.assertEqual(r.returncode, 2)
        self.assertIn("unknown layer 'nope'", r.stderr)
        self.assertIn("'L', '*'", r.stderr)
        self.assertFalse(os.path.exists(out))

    def test_missing_file(self):
        r = run(SHOW, os.path.join(self.dir, "missing.json"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("missing.json: no such file", r.stderr)

    def test_not_json(self):
        bad = self.write("bad.json", "{not json")
        r = run(SHOW, bad, "--out", os.path.join(self.dir, "bad.png"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("bad.json: not JSON", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.dir, "bad.png")))

    def test_not_a_result(self):
        other = self.write("other.json", json.dumps({"objects": []}))
        r = run(SHOW, other)
        self.assertEqual(r.returncode, 2)
        self.assertIn("not a penumbra result", r.stderr)
        broken = dict(self.result)
        broken["regions"] = [{"light": "*", "kind": "umbra",
                              "geometry": {"type": "MultiPolygon",
                                           "coordinates": [[[[0, 0], [1, 0], [0, 0]]]]}}]
        path = self.write("broken.json", json.dumps(broken))
        with self.assertRaises(show_result.ResultError) as cm:
            show_result.load_result(path)
        self.assertIn("regions[0].geometry.coordinates[0][0]", str(cm.exception))

    def test_draw_function(self):
        out = os.path.join(self.dir, "f.png")
        self.assertEqual(show_result.draw(self.result, "*", out), out)
        self.assert_png(out, (1650, 1200))
        with self.assertRaises(show_result.ResultError):
            show_result.draw(self.result, "nope", out)


if __name__ == "__main__":
    unittest.main()
