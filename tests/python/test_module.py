"""Tests of the Python module `penumbra` (src/python/module.cpp), run by ctest (python_module) with
PYTHONPATH set to the built module, PENUMBRA_BINARY to the CLI and PENUMBRA_TEST_DATA to tests/data.
"""

import fractions
import json
import math
import os
import random
import subprocess
import tempfile
import unittest

import penumbra

DATA = os.environ.get("PENUMBRA_TEST_DATA", os.path.join(os.path.dirname(__file__), "..", "data"))
CLI = os.environ.get("PENUMBRA_BINARY", "penumbra")


def data(name):
    return os.path.join(DATA, name)


def inside_ring(ring, x, y):
    """Even-odd point in polygon (the ring closed or not)."""
    c = False
    n = len(ring)
    for i in range(n):
        (x0, y0), (x1, y1) = ring[i], ring[(i + 1) % n]
        if (y0 > y) != (y1 > y) and x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
            c = not c
    return c


def region_at(result, layer, x, y):
    """The kind of the region of `layer` containing (x, y) in a result dict, or None."""
    for r in result["regions"]:
        if r["light"] != layer:
            continue
        for poly in r["geometry"]["coordinates"]:
            if inside_ring(poly[0], x, y) and not any(inside_ring(h, x, y) for h in poly[1:]):
                return r["kind"]
    return None


def distance_to_boundaries(result, layer, x, y):
    best = math.inf
    for b in result["boundaries"]:
        if b["light"] != layer:
            continue
        for c in b["curves"]:
            pl = c["polyline"]
            for (x0, y0), (x1, y1) in zip(pl, pl[1:]):
                dx, dy = x1 - x0, y1 - y0
                L = dx * dx + dy * dy
                t = 0 if L == 0 else max(0.0, min(1.0, ((x - x0) * dx + (y - y0) * dy) / L))
                best = min(best, math.hypot(x - x0 - t * dx, y - y0 - t * dy))
    return best


def regions_against_classifier(test, scene, result, layers, n, seed):
    """At n random points of the window, away from the boundaries (3 tolerances), the region of
    `result` containing the point has the classifier's label, per layer; returns the checks made."""
    x0, y0, x1, y1 = result["window"]
    rng = random.Random(seed)
    checked = 0
    for _ in range(n):
        x, y = rng.uniform(x0, x1), rng.uniform(y0, y1)
        labels = scene.classify(x, y)
        for layer in layers:
            if distance_to_boundaries(result, layer, x, y) < 3 * result["tolerance"]:
                continue
            test.assertEqual(region_at(result, layer, x, y), labels[layer], (layer, x, y))
            checked += 1
    return checked


class ClassifyTest(unittest.TestCase):
    # single_occluder.json: umbra max(|x|, |y|) <= 1 (closed), penumbra up to 3, the penumbra/full
    # boundary max(|x|, |y|) = 3, full light beyond.
    def setUp(self):
        self.scene = penumbra.read_scene(data("single_occluder.json"))

    def test_scene(self):
        self.assertEqual(self.scene.objects, ["L", "O"])
        self.assertEqual(self.scene.lights, ["L"])
        self.assertTrue(self.scene.source.endswith("single_occluder.json"))

    def test_exact_coordinates(self):
        c = self.scene.classify
        for three in (3, "3", fractions.Fraction(6, 2), 3.0, "3/1", "0.3e1"):
            self.assertEqual(c(three, 0), {"L": "penumbra/full", "*": "penumbra/full"}, repr(three))
        # A decimal closer to 3 than any double other than 3.0 is still not 3.
        self.assertEqual(c("2.99999999999999999999", 0)["L"], "penumbra")
        self.assertEqual(float("2.99999999999999999999"), 3.0)
        self.assertEqual(c("3.00000000000000000001", 0)["L"], "full")
        # The next double above 3 is exactly what it holds, not 3.
        self.assertEqual(c(math.nextafter(3.0, 4.0), 0)["L"], "full")
        self.assertEqual(c(fractions.Fraction(2999999999999, 1000000000000), 0)["L"], "penumbra")
        # The umbra is closed: its boundary is umbra, just outside is penumbra.
        self.assertEqual(c(1, "-1/2")["L"], "umbra")
        self.assertEqual(c("1.00000000000000000001", 0)["L"], "penumbra")
        self.assertEqual(c(0, 0)["*"], "umbra")
        self.assertEqual(c(-10, 7)["*"], "full")

    def test_classify_points(self):
        # Many points at once: the same dicts as classify, in order, whatever the method.
        scene = penumbra.read_scene(data("three_occluder_window.json"))
        pts = [(fractions.Fraction(i, 4), fractions.Fraction(j, 3)) for i in range(-20, 21) for j in range(-15, 16)]
        pts += [("1/3", 0.25), (0, 0)]
        want = [scene.classify(x, y) for x, y in pts]
        for method in ("classifier", "map", "auto"):
            self.assertEqual(scene.classify_points(pts, method=method, threads=2), want, method)
        self.assertEqual(self.scene.classify_points([(3, 0), (0, 0)], method="classifier"),
                         [{"L": "penumbra/full", "*": "penumbra/full"}, {"L": "umbra", "*": "umbra"}])
        with self.assertRaises(ValueError) as e:
            self.scene.classify_points([(0, 0)], method="grid")
        self.assertIn("not auto, classifier or map", str(e.exception))
        with self.assertRaises(ValueError):
            self.scene.classify_points([(0, "x")])
        touching = penumbra.read_scene(data("touching/squares_edge.json"))
        with self.assertRaises(ValueError):
            touching.classify_points([(0, 0)], method="map")
        self.assertEqual(touching.classify_points([(0, 0)], method="auto"), [touching.classify(0, 0)])

    def test_bad_coordinates(self):
        with self.assertRaises(ValueError) as e:
            self.scene.classify("three", 0)
        self.assertIn("x: 'three'", str(e.exception))
        with self.assertRaises(ValueError):
            self.scene.classify(0, math.inf)
        with self.assertRaises(TypeError):
            self.scene.classify([1], 0)
        with self.assertRaises(TypeError):
            self.scene.classify(True, 0)


class ShadowsTest(unittest.TestCase):
    def test_same_result_as_the_cli(self):
        # The module and `penumbra shadows` give the same regions and boundaries (the options are
        # passed through: window, tolerance, light).
        path = data("three_occluder_window.json")
        scene = penumbra.read_scene(path)
        light = scene.lights[0]
        got = scene.shadows(window=["-6", -6, 6, "13/2"], tolerance=0.01, light=light)
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "r.json")
            subprocess.run([CLI, "shadows", path, "--window", "-6", "-6", "6", "13/2", "--tolerance", "0.01",
                            "--light", light, "-o", out], check=True, capture_output=True)
            with open(out) as f:
                want = json.load(f)
        self.assertEqual(got["window_exact"], ["-6", "-6", "6", "13/2"])
        for key in ("window", "tolerance", "regions", "boundaries"):
            self.assertEqual(got[key], want[key], key)
        self.assertEqual({layer["light"] for layer in got["stats"]["layers"]}, {light, "*"})

    def test_regions_agree_with_the_classifier(self):
        # Random points away from the boundaries: the region of result.json that contains the
        # point has the classifier's label, for each light and combined.
        scene = penumbra.generate("cube", k=6, p=6, seed=3, lights=2)
        self.assertEqual(len(scene.lights), 2)
        checked = regions_against_classifier(self, scene, scene.shadows(), scene.lights + ["*"], 400, 7)
        self.assertGreater(checked, 900)

    def test_generate_boxes_and_city(self):
        # The degenerate families (include/penumbra/generate.h): no p, k non-light boxes plus
        # the lights; the same scene for the same seed; p refused.
        boxes = penumbra.generate("boxes", k=5, seed=3, lights=2)
        self.assertEqual(len(boxes.lights), 2)
        self.assertEqual(boxes.to_json(), penumbra.generate("boxes", 5, seed=3, lights=2).to_json())
        self.assertTrue(boxes.resting or boxes.contacts)
        city = penumbra.generate("city", k=4, seed=1)
        self.assertEqual(city.lights, ["L0"])
        with self.assertRaises(ValueError) as e:
            penumbra.generate("boxes", 5, 8)
        self.assertIn("p has no meaning", str(e.exception))
        with self.assertRaises(ValueError) as e:
            penumbra.generate("cube", 5)
        self.assertIn("needs p", str(e.exception))
        with self.assertRaises(ValueError):
            penumbra.generate("city", 4, lights=2)

    def test_skeleton(self):
        scene = penumbra.generate("cone", k=5, p=5, seed=2)
        sk = scene.skeleton()
        self.assertEqual(sk["stats"]["nodes"], len(sk["nodes"]))
        self.assertEqual(sk["stats"]["arcs"], len(sk["arcs"]))
        self.assertEqual(sk["stats"]["vv"] + sk["stats"]["vee"] + sk["stats"]["eeee"], sk["stats"]["nodes"])

    def test_bad_input(self):
        with self.assertRaises(ValueError) as e:
            penumbra.read_scene(data(os.path.join("invalid", "no_such_file.json")))
        self.assertIn("no_such_file.json", str(e.exception))
        text = '{"objects": [{"name": "A", "vertices": [[0, 0, 1], [1, 0, 1], [2, 0, 1]]}]}'
        with self.assertRaises(ValueError) as e:
            penumbra.parse_scene(text, "flat.json")
        self.assertIn("flat.json:1: object 'A'", str(e.exception))
        with self.assertRaises(ValueError):
            penumbra.generate("sphere", 5, 4)
        scene = penumbra.read_scene(data("single_occluder.json"))
        with self.assertRaises(ValueError) as e:
            scene.shadows(light="nope")
        self.assertIn("no light named 'nope'", str(e.exception))
        with self.assertRaises(ValueError):
            scene.shadows(window=[1, 0, 0, 1])
        with self.assertRaises(ValueError):
            scene.shadows(window=[0, 0, 1])

    def test_touching_objects(self):
        # Two squares sharing a side (the scene's comment gives the labels): classified exactly,
        # listed as a contact; shadows gives the union's umbra |x| <= 5, |y| <= 3 (tests/cli_test.cpp
        # derives it), with no boundary on the shared side x = 0.
        scene = penumbra.read_scene(data(os.path.join("touching", "squares_edge.json")))
        self.assertEqual(scene.contacts, [("A", "B")])
        self.assertEqual(scene.classify(0, 0)["*"], "umbra")
        self.assertEqual(scene.classify("1/2", 0)["L"], "umbra")
        self.assertEqual(scene.classify(10, 0)["*"], "full")
        result = scene.shadows()
        xs = {(b["kind"], c["source"]["x"]["interval"][0], c["target"]["x"]["interval"][0])
              for b in result["boundaries"] if b["light"] == "L" for c in b["curves"]}
        self.assertIn(("umbra-penumbra", "5", "5"), xs)
        self.assertIn(("penumbra-full", "-7", "-7"), xs)
        self.assertFalse([x for x in xs if x[1] == "0" and x[2] == "0"])
        self.assertIn("nodes", scene.skeleton())
        self.assertEqual(penumbra.read_scene(data("single_occluder.json")).contacts, [])

    def test_irradiance(self):
        # A lone square light [-1,1]^2 at height 2: E(0, 0) = 4 c atan(c), c = 1/sqrt(5)
        # (tests/data/irradiance/square_light.json's comment).
        scene = penumbra.read_scene(data(os.path.join("irradiance", "square_light.json")))
        c = 1 / math.sqrt(5)
        e = scene.irradiance(0, 0)
        self.assertAlmostEqual(e["*"], 4 * c * math.atan(c), places=12)
        self.assertEqual(e["L"], e["*"])
        self.assertLessEqual(e["error_bound"], 1e-9 * e["*"])
        # Zero exactly in the umbra of tests/data/single_occluder.json (|x|, |y| <= 1).
        umbra = penumbra.read_scene(data("single_occluder.json"))
        self.assertEqual(umbra.irradiance("1/2", 0)["*"], 0.0)
        # The image: shape (height, width), row 0 at the top, the pixel nearest (0, 0) brightest.
        img = scene.irradiance_image([-3, -1, 5, 4], [9, 7])
        self.assertEqual(img.shape, (7, 9))
        j, i = divmod(int(img.argmax()), 9)
        self.assertEqual((i, j), (3, 5))
        self.assertAlmostEqual(float(img[5, 3]), scene.irradiance(-3 + 3.5 * 8 / 9, 4 - 5.5 * 5 / 7)["*"], places=6)
        with self.assertRaises(ValueError):
            scene.irradiance_image([0, 0, 1], [4])
        with self.assertRaises(ValueError):
            scene.irradiance_image([0, 0, 1, 1], [0])

    def test_resting_objects(self):
        # A unit cube on the floor under a small light (the scene's comment derives the labels):
        # listed as resting, its footprint is umbra.
        scene = penumbra.read_scene(data(os.path.join("resting", "cube_small_light.json")))
        self.assertEqual(scene.resting, ["cube"])
        self.assertEqual(scene.contacts, [])
        self.assertEqual(scene.classify("1/2", "1/2")["*"], "umbra")
        self.assertEqual(scene.classify(1, "1/2")["L"], "umbra")
        self.assertEqual(scene.classify("-3/5", "1/2")["L"], "penumbra")
        self.assertEqual(scene.classify("101/100", "1/2")["L"], "full")
        # shadows: the umbra's left side x = -5/9 and the penumbra/full side x = -2/3 that the
        # comment derives; the footprint's edges are skeleton candidates.
        result = scene.shadows()
        ends = {(b["kind"], c["source"]["x"]["interval"][0], c["target"]["x"]["interval"][0])
                for b in result["boundaries"] if b["light"] == "L" for c in b["curves"]}
        self.assertIn(("umbra-penumbra", "-5/9", "-5/9"), ends)
        self.assertIn(("penumbra-full", "-2/3", "-2/3"), ends)
        self.assertIn("footprint", [c["kind"] for c in scene.skeleton().get("candidates", [])])
        table = penumbra.read_scene(data(os.path.join("degenerate", "table.json")))
        self.assertEqual(table.resting, ["leg0", "leg1", "leg2", "leg3"])
        self.assertEqual(penumbra.read_scene(data("single_occluder.json")).resting, [])

    def test_formerly_refused_packed_boxes_agree_with_the_classifier(self):
        # degenerate/packed_boxes.json: seven packed boxes, many touching, four on the floor; the
        # tests' example of a refused scene until 2026-12-22 (the rules window-plane and
        # contact-fan-window). Answered now, and its regions have the classifier's labels at
        # random points away from the boundaries.
        scene = penumbra.read_scene(data(os.path.join("degenerate", "packed_boxes.json")))
        checked = regions_against_classifier(self, scene, scene.shadows(), ["L"], 300, 11)
        self.assertGreater(checked, 250)


class OptionsTest(unittest.TestCase):
    """The options of `shadows` are checked once, by the library's pipeline (pipeline.h): bad ones
    raise ValueError naming the option, before any computation."""

    @classmethod
    def setUpClass(cls):
        cls.scene = penumbra.read_scene(data("four_triangles.json"))

    def assertBad(self, words, **kw):
        with self.assertRaises(ValueError) as e:
            self.scene.shadows(**kw)
        self.assertIn(words, str(e.exception))

    def test_threads(self):
        self.assertBad("threads: -1", threads=-1)
        self.assertBad("threads: 100000", threads=100000)
        with self.assertRaises(ValueError):
            self.scene.skeleton(threads=-1)
        self.assertEqual(self.scene.shadows(threads=1)["format"], "penumbra-shadows-1")

    def test_tolerance(self):
        self.assertBad("tolerance", tolerance=float("nan"))
        self.assertBad("tolerance", tolerance=float("inf"))
        self.assertBad("tolerance", tolerance=-1.0)
        # A floor relative to the window's diagonal (1e-7 of it).
        self.assertBad("below 1e-07 of the window's diagonal", window=[-1, -1, 1, 1], tolerance=1e-12)
        self.assertBad("below 1e-07 of the window's diagonal", tolerance=1e-300)  # the default window
        r = self.scene.shadows(window=[-8, -8, 8, 8], tolerance=1e-4)
        self.assertEqual(r["tolerance"], 1e-4)

    def test_window(self):
        self.assertBad("outside the coordinate range", window=[0, 0, 1e30, 1])
        self.assertBad("outside the coordinate range", window=[0, 0, 1e308, 1])
        self.assertBad("the height", window=[0, 0, 1, "1e-7"])
        self.assertBad("window: y1", window=[0, 0, 1, "1e-400"])
        self.assertBad("x0 < x1", window=[1, 0, 0, 1])
        with self.assertRaises(ValueError):
            self.scene.shadows(window=[0, 0, float("nan"), 1])


class ErrorKindsTest(unittest.TestCase):
    def test_readme_example_runs(self):
        # The README's example scene (degenerate at the ev level, resolved: issue 13 step 4):
        # the exact squares of its comment, umbra max(|x|, |y|) <= 1, penumbra up to 3.
        scene = penumbra.read_scene(data("single_occluder.json"))
        result = scene.shadows(window=[-6, -6, 6, 6], light="L")
        umbra = [r for r in result["regions"] if r["light"] == "L" and r["kind"] == "umbra"][0]
        ring = umbra["geometry"]["coordinates"][0][0]
        self.assertEqual(sorted({(x, y) for x, y in ring}), [(-1, -1), (-1, 1), (1, -1), (1, 1)])
        curves = [b for b in result["boundaries"] if b["light"] == "L"]
        self.assertEqual(sum(len(b["curves"]) for b in curves), 8)

    def test_lower_dimensional_point_umbra(self):
        # tests/data/degenerate/point_umbra.json (its comment): the umbra is the point (0, 0),
        # listed in result.json's "lower_dimensional" for L and "*"; the classifier agrees there
        # and not 1/1000 away. A generic scene has no such key.
        scene = penumbra.read_scene(data(os.path.join("degenerate", "point_umbra.json")))
        r = scene.shadows()
        got = sorted(e["light"] for e in r["lower_dimensional"]
                     if e["kind"] == "umbra" and e["geometry"]["coordinates"] == [[0, 0]])
        self.assertEqual(got, ["*", "L"])
        self.assertEqual(scene.classify(0, 0)["L"], "umbra")
        self.assertNotEqual(scene.classify(0.001, 0)["L"], "umbra")
        self.assertNotIn("lower_dimensional", penumbra.read_scene(data("four_triangles.json")).shadows())

    def test_scene_the_library_refuses_raises_value_error(self):
        # Scenes penumbra does not support raise ValueError with the CLI's message, naming the
        # file: here a scene without a light (no scene of tests/data is refused by the self-check any more; that
        # refusal is tested in C++: Pipeline.AnIncompleteSkeletonIsRefusedNamingWhatItSkipped).
        text = '{"objects": [{"name": "A", "vertices": [[0, 0, 1], [1, 0, 1], [0, 1, 1], [0, 0, 2]]}]}'
        with self.assertRaises(ValueError) as e:
            penumbra.parse_scene(text, "dark.json").shadows()
        self.assertIn("dark.json", str(e.exception))
        self.assertIn("no light", str(e.exception))


if __name__ == "__main__":
    unittest.main()
