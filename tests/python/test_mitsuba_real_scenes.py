"""Mitsuba's ray tracer against penumbra's exact regions on real scenes (issue 13, "the Mitsuba
cross-check on a table scene and on a city scene"): python/mitsuba/render_scene.py samples each
light per pixel centre and tests the shadow rays with Mitsuba's Scene.ray_test (an independent
computation: floating-point rays against triangle meshes), and compares its class (0 visible:
umbra, all visible: full, else penumbra) with the exact regions of result.json. The table
(tests/data/degenerate/table.json: a top touching four legs that stand on the floor) and a
generated city (`penumbra generate city --k 6 --seed 1`: buildings on the floor, shared walls,
a sky light) must show no disagreement farther than 2 pixels from a boundary, with every class
present. A wrong result must be caught: the table's scene checked against the result of the
table with its light moved by 2 along x (every shadow shifted by about 1) disagrees away
from the boundaries.

Run by ctest (python_module); skipped when mitsuba (pip install mitsuba scipy) is missing.
The pictures of docs/figures/mitsuba_table.png and mitsuba_city.png are the same command at
400 x 400 and 600 x 280 pixels, 1024 samples (docs/shadows.md, "Real scenes and Mitsuba").
"""

import fractions
import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.environ.get("PENUMBRA_TEST_DATA", os.path.join(HERE, "..", "data"))
BINARY = os.environ.get("PENUMBRA_BINARY", os.path.join(HERE, "..", "..", "build", "penumbra"))
RENDER = os.path.join(HERE, "..", "..", "python", "mitsuba", "render_scene.py")

try:
    import mitsuba  # noqa: F401
    import scipy  # noqa: F401
    WHY = None
except Exception as e:
    WHY = f"mitsuba not usable: {e}"


def run(args):
    p = subprocess.run(args, capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


@unittest.skipIf(WHY is not None, WHY or "")
class MitsubaRealScenes(unittest.TestCase):
    def check(self, scene, result_scene, d, size=64, spp=128):
        result = os.path.join(d, "result.json")
        rc, _, err = run([BINARY, "shadows", result_scene, "-o", result])
        self.assertEqual(rc, 0, err)
        summary = os.path.join(d, "summary.json")
        rc, out, err = run([sys.executable, RENDER, scene, result, "--out", os.path.join(d, "mitsuba"),
                            "--spp", str(spp), "--size", str(size), "--summary", summary])
        self.assertIn(rc, (0, 1), err)
        with open(summary) as f:
            return rc, json.load(f)

    def test_table_and_city_agree_with_mitsuba(self):
        with tempfile.TemporaryDirectory() as d:
            city = os.path.join(d, "city.json")
            rc, _, err = run([BINARY, "generate", "city", "--k", "6", "--seed", "1", "-o", city])
            self.assertEqual(rc, 0, err)
            for scene in (os.path.join(DATA, "degenerate", "table.json"), city):
                rc, s = self.check(scene, scene, d)
                self.assertEqual(rc, 0, scene)
                self.assertEqual(s["disagree_away_total"], 0, scene)
                for name, layer in s["layers"].items():
                    self.assertEqual(layer["disagree_away"], 0, (scene, name))
                    for kind in ("umbra", "penumbra", "full"):
                        self.assertGreater(layer["exact"][kind], 0, (scene, name, kind))

    def test_a_wrong_result_is_caught(self):
        table = os.path.join(DATA, "degenerate", "table.json")
        with open(table) as f:
            scene = json.load(f)
        for o in scene["objects"]:
            if o.get("light"):
                o["vertices"] = [[str(fractions.Fraction(str(v[0])) + 2), v[1], v[2]]
                                 for v in o["vertices"]]
        with tempfile.TemporaryDirectory() as d:
            moved = os.path.join(d, "moved.json")
            with open(moved, "w") as f:
                json.dump(scene, f)
            rc, s = self.check(table, moved, d)
            self.assertEqual(rc, 1)
            self.assertGreater(s["disagree_away_total"], 0)


if __name__ == "__main__":
    unittest.main()
