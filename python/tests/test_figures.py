"""Tests of python/paper_figures.py (the paper's Figures 4 and 5) and of the arrangement curves
that `penumbra shadows --curves` writes into result.json for it.

Needs matplotlib, numpy, scipy, PIL, Mitsuba 3 and the penumbra binary: $PENUMBRA_BINARY (ctest
sets it), else build/penumbra.
"""

import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "python"))
import paper_figures  # noqa: E402

import numpy as np  # noqa: E402

PENUMBRA = os.environ.get("PENUMBRA_BINARY") or os.path.join(ROOT, "build", "penumbra")
DATA = os.path.join(ROOT, "tests", "data")


def load(path):
    with open(path) as f:
        return json.load(f) if path.endswith(".json") else f.read()


def distance_to_polyline(p, P):
    """Distance from the point p to the polyline P (n x 2)."""
    a, b = P[:-1], P[1:]
    d = b - a
    L2 = np.maximum((d * d).sum(axis=1), 1e-300)
    t = np.clip(((p - a) * d).sum(axis=1) / L2, 0, 1)
    return float(np.hypot(*(a + t[:, None] * d - p).T).min())


class ArrangementCurvesTest(unittest.TestCase):
    def test_kept_boundaries_lie_on_arrangement_edges(self):
        # The crossing filter keeps edges of the arrangements: every vertex of every boundary
        # polyline of the light lies on an edge of (a) or (b), within the polyline tolerance.
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "r.json")
            subprocess.run([PENUMBRA, "shadows", os.path.join(DATA, "four_triangles.json"), "-o", out, "--curves"],
                           check=True, capture_output=True)
            r = load(out)
        arr = {(a["light"], a["arrangement"]): a["edges"] for a in r["arrangements"]}
        self.assertEqual(set(arr), {("light", "a"), ("light", "b")})
        stats = r["stats"]["layers"][0]
        self.assertEqual(len(arr[("light", "a")]), stats["arrangement_a"]["edges"])
        self.assertEqual(len(arr[("light", "b")]), stats["arrangement_b"]["edges"])
        edges = [np.asarray(e["polyline"], dtype=float) for es in arr.values() for e in es]
        tol = r["tolerance"]
        checked = 0
        for b in r["boundaries"]:
            if b["light"] != "light":
                continue
            for c in b["curves"]:
                for p in np.asarray(c["polyline"], dtype=float):
                    self.assertLessEqual(min(distance_to_polyline(p, E) for E in edges), 2 * tol, (b["kind"], p))
                    checked += 1
        self.assertGreater(checked, 20)
        # Without --curves there is no "arrangements" member (result.json unchanged).
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "r.json")
            subprocess.run([PENUMBRA, "shadows", os.path.join(DATA, "four_triangles.json"), "-o", out],
                           check=True, capture_output=True)
            self.assertNotIn("arrangements", load(out))


class PaperFiguresTest(unittest.TestCase):
    def test_figure5_scene_is_thirty_objects_in_general_position(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "s.json")
            paper_figures.figure5_scene(path)
            s = load(path)
            self.assertEqual(len(s["objects"]), 30)
            self.assertEqual(sum(1 for o in s["objects"] if o.get("light")), 2)
            c = subprocess.run([PENUMBRA, "check", path], capture_output=True, text=True)
            self.assertEqual(c.returncode, 0, c.stderr)
            # The coplanarity check is skipped at this size (171 vertices): no other defect is named.
            for line in c.stdout.splitlines()[1:]:
                self.assertTrue(line == "general position: no defect found" or line.endswith("(limit 150)"), line)

    def test_quick_figures_agree_with_mitsuba(self):
        # Exit 0 means no pixel away from the boundaries disagrees with Mitsuba's ray casting.
        with tempfile.TemporaryDirectory() as d:
            rc = paper_figures.main(["--penumbra", PENUMBRA, "--quick", "--out", os.path.join(d, "fig"),
                                     "--work", os.path.join(d, "work")])
            self.assertEqual(rc, 0)
            for n in ("figure4", "figure5"):
                for ext in ("png", "pdf", "txt"):
                    self.assertTrue(os.path.getsize(os.path.join(d, "fig", f"{n}.{ext}")) > 0, (n, ext))
                caption = load(os.path.join(d, "fig", f"{n}.txt"))
                self.assertIn("0 away from the boundaries", caption)
            summary = load(os.path.join(d, "work", "figure4", "mitsuba", "mitsuba_summary.json"))
            s = summary["layers"]["*"]
            self.assertEqual(s["agree"] + s["disagree_near_boundary"] + s["disagree_away"], s["pixels"])

    def test_missing_binary_is_exit_2(self):
        self.assertEqual(paper_figures.main(["--penumbra", "/nonexistent/penumbra", "--quick"]), 2)


if __name__ == "__main__":
    unittest.main()
