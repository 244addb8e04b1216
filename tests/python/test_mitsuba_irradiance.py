"""Mitsuba's Monte Carlo irradiance converges to penumbra's exact one (issue 16, "Mitsuba converges
to it"), on tiny cases: python/mitsuba/irradiance_convergence.py's estimator (independent light
samples, Mitsuba's ray_test for the shadow rays) against Scene.irradiance_image, 8 x 8 pixels,
64 and 4096 samples per pixel and light.

For an unbiased estimator the error d_i of pixel i is about normal with standard deviation SE_i
(estimated from the sample variance), so the MAE has mean sqrt(2/pi) mean(SE_i) and standard
deviation sqrt((1 - 2/pi) sum SE_i^2) / n: the MAE at 4096 must lie below that mean plus 5
standard deviations, and MAE(64) / MAE(4096) must be about sqrt(4096/64) = 8 (accepted: 4 to 16).
A convention different from docs/irradiance.md (a flat light counted twice, or from one side only;
a solid light's back faces counted; the emitter's cosine left out) gives a bias that does not fall
with the sample count: the same check must then fail, which the last tests verify.

Run by ctest (python_module: PYTHONPATH = build/python); skipped when mitsuba (pip install mitsuba
scipy) or its llvm_ad_rgb / scalar_rgb variant is missing.
"""

import json
import math
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.environ.get("PENUMBRA_TEST_DATA", os.path.join(HERE, "..", "data"))
sys.path.insert(0, os.path.join(HERE, "..", "..", "python", "mitsuba"))

try:
    import numpy as np
    import mitsuba  # noqa: F401
    import scipy  # noqa: F401
    import irradiance_convergence as ic
    MI = ic.setup_mitsuba()
    WHY = None
except Exception as e:  # ImportError, or no usable variant (RuntimeError)
    MI = None
    WHY = f"mitsuba not usable: {e}"

# A solid box light [-1, 1]^2 x [3, 4] over a flat occluder: points to the side see its side faces
# (only the faces facing q emit towards q, each with its own cosine).
BOX = {"objects": [
    {"name": "B", "light": True, "vertices": [[x, y, z] for x in (-1, 1) for y in (-1, 1)
                                              for z in (3, 4)]},
    {"name": "O", "vertices": [["-1/2", "-3/2", 2], ["3/2", "-3/2", 2], ["3/2", "1/2", 2],
                               ["-1/2", "1/2", 2]]}]}
# A vertical flat light in the plane x = 0: points with x < 0 see one side, x > 0 the other (a
# flat light emits from both sides); a small occluder on one side.
WALL = {"objects": [
    {"name": "W", "light": True, "vertices": [[0, -1, 1], [0, 1, 1], [0, 1, 3], [0, -1, 3]]},
    {"name": "O", "vertices": [[1, "-1/2", 1], [1, "1/2", 1], [1, "1/2", 2], [1, "-1/2", 2]]}]}


@unittest.skipIf(MI is None, WHY)
class MitsubaConvergesTest(unittest.TestCase):
    SIZE = 8
    SPP = (64, 4096)

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.scenes = {
            "square_light": (os.path.join(DATA, "irradiance", "square_light.json"), [-3, -3, 3, 3]),
            "single_occluder": (os.path.join(DATA, "single_occluder.json"), [-4, -4, 4, 4]),
            "box": (cls.write("box.json", BOX), [-4, -4, 4, 4]),
            "wall": (cls.write("wall.json", WALL), [-3, -3, 3, 3]),
        }
        cls.exact = {}
        for name, (path, window) in cls.scenes.items():
            img, _ = ic.exact_image(path, window, cls.SIZE, cls.SIZE, threads=2)
            cls.exact[name] = img.ravel()

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    @classmethod
    def write(cls, fn, scene):
        path = os.path.join(cls.tmp.name, fn)
        with open(path, "w") as f:
            json.dump(scene, f)
        return path

    def check(self, name, convention="docs", seed=7):
        """(passed, message) of the convergence check on one scene."""
        path, window = self.scenes[name]
        est = ic.Estimator(MI, path, convention)
        qx, qy = ic.pixel_centres(window, self.SIZE, self.SIZE)
        exact = self.exact[name]
        mae, bound = {}, None
        for spp in self.SPP:
            e, se = est.estimate(qx, qy, spp, seed=[seed, spp])
            d = np.abs(e - exact)
            mae[spp] = d.mean()
            if spp == self.SPP[-1]:
                n = len(d)
                bound = (math.sqrt(2 / math.pi) * se.mean()
                         + 5 * math.sqrt((1 - 2 / math.pi) * (se ** 2).sum()) / n)
        lo, hi = self.SPP
        ratio = mae[lo] / mae[hi] if mae[hi] > 0 else math.inf
        msg = (f"{name} ({convention}): MAE {mae[lo]:.3e} at {lo} spp, {mae[hi]:.3e} at {hi} "
               f"(bound {bound:.3e}), ratio {ratio:.2f} (mean exact E {exact.mean():.4f})")
        ok = mae[hi] <= bound and 4 <= ratio <= 16
        return ok, msg

    def test_exact_image_matches_points(self):
        # The pixel centres of the exact image are those the estimator uses.
        import penumbra
        path, window = self.scenes["single_occluder"]
        sc = penumbra.read_scene(path)
        qx, qy = ic.pixel_centres(window, self.SIZE, self.SIZE)
        for k in (0, 9, 27, 63):
            v = sc.irradiance(float(qx[k]), float(qy[k]))["*"]
            self.assertAlmostEqual(v, self.exact["single_occluder"][k], delta=1e-6 * max(v, 1e-3))
        # square_light.json: E = 4 c atan c, c = 1/sqrt(5) at the origin; a pixel centre is
        # not at the origin, but every value lies between the far corner's and the centre's.
        self.assertTrue((self.exact["square_light"] <= 4 / math.sqrt(5) * math.atan(1 / math.sqrt(5))).all())
        self.assertTrue((self.exact["single_occluder"] == 0).any())  # umbra pixels: exactly 0

    def test_flat_light_unoccluded(self):
        ok, msg = self.check("square_light")
        self.assertTrue(ok, msg)

    def test_flat_light_occluded(self):
        ok, msg = self.check("single_occluder")
        self.assertTrue(ok, msg)

    def test_solid_light(self):
        ok, msg = self.check("box")
        self.assertTrue(ok, msg)

    def test_flat_light_both_sides(self):
        ok, msg = self.check("wall")
        self.assertTrue(ok, msg)

    def test_wrong_conventions_fail(self):
        # The check has the power to see a convention mismatch.
        for name, convention in [("square_light", "flat-both-faces"),
                                 ("single_occluder", "no-light-cosine"),
                                 ("wall", "flat-one-side"),
                                 ("box", "solid-all-faces")]:
            ok, msg = self.check(name, convention)
            self.assertFalse(ok, "a wrong convention passed: " + msg)


if __name__ == "__main__":
    unittest.main()
