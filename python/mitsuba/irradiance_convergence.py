#!/usr/bin/env python3
"""Mitsuba's Monte Carlo irradiance converging to penumbra's exact irradiance (issue 16).

usage: irradiance_convergence.py SCENE.json --window X0 Y0 X1 Y1 --size W [H] --out DIR
                                 [--spp-list 16,64,...,65536] [--seed S] [--variant V]
                                 [--threads N] [--convention C] [--name NAME]
       irradiance_convergence.py SCENE.json --out DIR --replot

The exact image: penumbra's Python module, `Scene.irradiance_image(window, [W, H])` (the total
irradiance, certified to 1e-9 relative, docs/irradiance.md) at the pixel centres
x = x0 + (i + 1/2)(x1 - x0)/W, y = y1 - (j + 1/2)(y1 - y0)/H (row 0 at the top). The window is
passed to penumbra as the exact decimals given on the command line.

The Monte Carlo estimate at the same pixel centres, for each spp N of the list: for each light L
and each pixel q, N points p are drawn area-uniformly on L's triangulated surface with
INDEPENDENT uniform random numbers (numpy's PCG64, a fresh stream per (spp, light); a fresh set of
points for every pixel), with render_scene.py's scene construction (convex hulls, Mitsuba meshes
of every other object as blockers) and its estimator (`shadow_terms`): a shadow ray q -> p with
Mitsuba's `Scene.ray_test`, and

    E_L(q) ~ area(L) / N * sum_i [p_i emits towards q] [unblocked] cos(q) |cos(p_i)| / r_i^2,

with the emission rule of docs/irradiance.md: a flat light emits from both sides (every sample
counts, |cos(p)|), a solid light from its whole surface, so q receives from the faces facing it
(the samples with cos(p) > 0; the others are hidden by the light itself). This is an unbiased
estimator of E_L(q) = int cos(theta) d(omega) over the visible part (d(omega) = |cos p| dA / r^2),
so the error falls like 1/sqrt(N). The total is the sum over lights; its standard error is
estimated from the per-pixel sample variance.

--convention (default `docs`) swaps in a deliberately wrong rule, to see that a mismatch shows as
an error that stops falling: `flat-both-faces` (a flat light's two faces both counted: x2),
`flat-one-side` (a flat light emits from one side only, that of its hull's normal),
`solid-all-faces` (a solid light's back faces counted too), `no-light-cosine` (the emitter's
cos(p) left out).

Written to DIR: convergence.csv (comment lines with the machine, the penumbra commit, Mitsuba's
version and variant, the exact image's time; then one line per spp: spp, mae, rms, seconds,
mean relative error where E > 0, rms / mean(E), mean standard error, mean of (error / standard
error)^2 over the pixels with a positive standard error: about 1 when unbiased), convergence.png (log-log
MAE and RMS vs spp, the fitted slope of log MAE vs log spp, a 1/sqrt(spp) reference line),
side_by_side.png (exact | Mitsuba at the highest spp | |difference|, one colour scale; then the
difference magnified by a power of ten),
exact.npy and mitsuba.npy (float64 images). Prints the table and the fitted slope (which should
be close to -0.5). Exit status 0, 2 on bad input.
"""

import argparse
import os
import platform
import subprocess
import sys
import time
from fractions import Fraction

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)
import render_scene as rs  # noqa: E402  (scene reading, hulls, Mitsuba meshes, the estimator)

CONVENTIONS = ["docs", "flat-both-faces", "flat-one-side", "solid-all-faces", "no-light-cosine"]


def import_penumbra():
    try:
        import penumbra
    except ImportError:
        sys.path.insert(0, os.path.join(REPO, "build", "python"))
        import penumbra
    return penumbra


def setup_mitsuba(variant=None):
    import mitsuba as mi
    variants = [variant] if variant else ["llvm_ad_rgb", "scalar_rgb"]
    for v in variants:
        if v in mi.variants():
            mi.set_variant(v)
            return mi
    raise RuntimeError(f"none of the Mitsuba variants {variants} is available")


def image_height(window, W):
    x0, y0, x1, y1 = (float(Fraction(str(c))) for c in window)
    return max(1, int(round(W * (y1 - y0) / (x1 - x0))))


def pixel_centres(window, W, H):
    """Pixel centres (row-major, row 0 at the top = y1) as float64 arrays qx, qy."""
    x0, y0, x1, y1 = (Fraction(str(c)) for c in window)
    xs = np.array([float(x0 + (Fraction(2 * i + 1, 2)) * (x1 - x0) / W) for i in range(W)])
    ys = np.array([float(y1 - (Fraction(2 * j + 1, 2)) * (y1 - y0) / H) for j in range(H)])
    qx, qy = np.meshgrid(xs, ys)
    return qx.ravel(), qy.ravel()


def exact_image(scene_path, window, W, H, threads=0):
    """penumbra's certified total irradiance at the pixel centres: (float64 (H, W), seconds)."""
    penumbra = import_penumbra()
    scene = penumbra.read_scene(scene_path)
    t0 = time.time()
    img = scene.irradiance_image([str(c) for c in window], [W, H], threads=threads)
    return np.asarray(img, dtype=np.float64), time.time() - t0


class Estimator:
    """Mitsuba Monte Carlo irradiance of a scene at given points of the plane z = 0."""

    def __init__(self, mi, scene_path, convention="docs"):
        if convention not in CONVENTIONS:
            raise ValueError(f"unknown convention {convention!r}")
        self.mi = mi
        self.convention = convention
        self.objects = rs.read_scene(scene_path)
        self.lights = [o for o in self.objects if o["light"]]
        self.blockers = [rs.blocker_scene(mi, self.objects, L) for L in self.lights]

    def light_terms(self, k, q, u):
        """Per-sample estimator terms area * [emits] [unblocked] g for light k, points q (m, 3),
        uniform numbers u (m, S, 3)."""
        L = self.lights[k]
        P, Nrm, area = rs.points_on_light(L, u)
        if self.convention == "flat-one-side":
            flat = False  # a flat light emits only towards its (arbitrary) hull normal
        else:
            flat = L["flat"] or (self.convention == "solid-all-faces")
        _, unb, g = rs.shadow_terms(self.mi, self.blockers[k], q, P, Nrm, flat)
        f = area * unb * g
        if self.convention == "flat-both-faces" and L["flat"]:
            f = 2 * f
        elif self.convention == "no-light-cosine":
            d = P - q[:, None, :]
            r = np.linalg.norm(d, axis=2)
            cos_p = np.abs(np.einsum("msk,msk->ms", d, Nrm)) / r
            f = np.where(cos_p > 0, f / np.maximum(cos_p, 1e-300), 0.0)
        return f

    def estimate(self, qx, qy, spp, seed, batch_rays=1 << 21):
        """Total irradiance estimate and its standard error at the points (qx, qy, 0) with spp
        independent samples per pixel and light. seed: an int or a sequence of ints (numpy
        SeedSequence entropy); light k uses the stream spawned as child k."""
        M = len(qx)
        est = np.zeros(M)
        var = np.zeros(M)
        children = np.random.SeedSequence(seed).spawn(len(self.lights))
        per = max(1, batch_rays // spp)
        for k in range(len(self.lights)):
            rng = np.random.Generator(np.random.PCG64(children[k]))
            for start in range(0, M, per):
                sl = slice(start, min(M, start + per))
                m = sl.stop - sl.start
                q = np.stack([qx[sl], qy[sl], np.zeros(m)], axis=1)
                f = self.light_terms(k, q, rng.random((m, spp, 3)))
                est[sl] += f.mean(axis=1)
                if spp > 1:
                    var[sl] += f.var(axis=1, ddof=1) / spp
        return est, np.sqrt(var)


def errors(est, exact, se=None):
    d = est - exact
    lit = exact > 0
    out = {"mae": float(np.abs(d).mean()), "rms": float(np.sqrt((d * d).mean())),
           "rel": float((np.abs(d[lit]) / exact[lit]).mean()) if lit.any() else float("nan"),
           "nrms": float(np.sqrt((d * d).mean()) / max(exact.mean(), 1e-300))}
    if se is not None:
        out["se"] = float(se.mean())
        # mean squared standardised error: about 1 for an unbiased estimator (pixels with a
        # positive standard error; a biased one grows like spp)
        ok = se > 0
        out["z2"] = float(((d[ok] / se[ok]) ** 2).mean()) if ok.any() else float("nan")
    return out


def fit_slope(spp, y):
    ls, ly = np.log(np.asarray(spp, float)), np.log(np.asarray(y, float))
    slope, icpt = np.polyfit(ls, ly, 1)
    return float(slope), float(icpt)


def machine():
    cpu = platform.processor() or "?"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return f"{platform.node()}, {cpu}, {os.cpu_count()} cores, Python {platform.python_version()}"


def penumbra_commit():
    try:
        c = subprocess.run(["git", "-C", REPO, "rev-parse", "--short", "HEAD"], capture_output=True,
                           text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", REPO, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True).stdout.strip()
        return c + ("+dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "?"


def plot_convergence(fn, rows, slope, icpt, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    spp = np.array([r["spp"] for r in rows], float)
    mae = np.array([r["mae"] for r in rows])
    rms = np.array([r["rms"] for r in rows])
    fig, ax = plt.subplots(figsize=(4.6, 3.4), dpi=100)
    ax.loglog(spp, mae, "o-", color="C0", label=f"MAE (fitted slope {slope:.3f})")
    ax.loglog(spp, rms, "s--", color="C1", ms=4, label="RMS error")
    ax.loglog(spp, np.exp(icpt) * spp ** slope, ":", color="C0", lw=1)
    ref = mae[0] * (spp / spp[0]) ** -0.5
    ax.loglog(spp, ref, "-", color="0.5", lw=1, label=r"$\propto 1/\sqrt{\mathrm{spp}}$")
    ax.set_xlabel("light samples per pixel and light (spp)")
    ax.set_ylabel("error against the exact irradiance")
    ax.set_title(title, fontsize=9)
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(fn)
    plt.close(fig)


def plot_side_by_side(fn, window, exact, mitsuba, spp, title):
    """exact | Mitsuba | |difference| on one colour scale, and |difference| magnified by a power
    of ten (same colour map) so that its pattern shows."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x0, y0, x1, y1 = (float(Fraction(str(c))) for c in window)
    vmax = float(max(exact.max(), mitsuba.max(), 1e-300))
    diff = np.abs(mitsuba - exact)
    k = 10 ** max(0, int(np.floor(np.log10(vmax / max(4 * diff.mean(), 1e-300)))))
    fig, axs = plt.subplots(1, 4, figsize=(10.0, 2.9), dpi=90, layout="constrained")
    panels = [(exact, "penumbra (exact)"), (mitsuba, f"Mitsuba, {spp} spp"),
              (diff, f"|difference|, max {diff.max():.2g}"), (k * diff, f"|difference| x {k}")]
    for ax, (img, name) in zip(axs, panels):
        im = ax.imshow(img, extent=(x0, x1, y0, y1), origin="upper", cmap="inferno", vmin=0,
                       vmax=vmax, interpolation="nearest")
        ax.set_title(name, fontsize=9)
        ax.tick_params(labelsize=7)
    fig.colorbar(im, ax=axs, shrink=0.9, label="E (radiance 1)")
    fig.suptitle(title, fontsize=9)
    fig.savefig(fn)
    plt.close(fig)


def replot(out):
    """Redraw convergence.png and side_by_side.png from DIR's convergence.csv and .npy files."""
    rows, head = [], {}
    with open(os.path.join(out, "convergence.csv")) as f:
        for line in f:
            if line.startswith("# scene "):
                a, b, c = line[len("# scene "):].strip().split("; ")
                head["name"], head["window"] = a, b.split()[1:]
                W, _, H = c.split()[:3]
                head["size"] = (int(W), int(H))
            elif line.startswith("# Mitsuba "):
                head["convention"] = line.split("convention ")[1].split(";")[0]
            elif line[0].isdigit():
                v = line.strip().split(",")
                rows.append({"spp": int(v[0]), "mae": float(v[1]), "rms": float(v[2])})
    W, H = head["size"]
    slope, icpt = fit_slope([r["spp"] for r in rows], [r["mae"] for r in rows])
    title = f"{head['name']}, {W}x{H} px" + ("" if head["convention"] == "docs"
                                              else f", convention {head['convention']}")
    plot_convergence(os.path.join(out, "convergence.png"), rows, slope, icpt, title)
    plot_side_by_side(os.path.join(out, "side_by_side.png"), head["window"],
                      np.load(os.path.join(out, "exact.npy")),
                      np.load(os.path.join(out, "mitsuba.npy")), rows[-1]["spp"], title)
    print(f"redrew {out}/convergence.png and side_by_side.png (fitted slope {slope:.4f})")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scene")
    ap.add_argument("--window", nargs=4, metavar=("X0", "Y0", "X1", "Y1"))
    ap.add_argument("--size", nargs="+", type=int, metavar="W [H]")
    ap.add_argument("--spp-list", default="16,64,256,1024,4096,16384,65536")
    ap.add_argument("--out", required=True)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--variant", default=None)
    ap.add_argument("--threads", type=int, default=0, help="penumbra's threads (0: all cores)")
    ap.add_argument("--convention", default="docs", choices=CONVENTIONS)
    ap.add_argument("--name", default=None, help="title of the plots (default: the scene's file)")
    ap.add_argument("--replot", action="store_true",
                    help="only redraw the two pictures from --out's CSV and .npy files")
    args = ap.parse_args(argv)
    if args.replot:
        replot(args.out)
        return 0
    if not args.window or not args.size:
        ap.error("--window and --size are required")
    try:
        window = [c.strip() for c in args.window]
        x0, y0, x1, y1 = (Fraction(c) for c in window)  # exact decimals or p/q
        if not (x0 < x1 and y0 < y1):
            raise ValueError("empty window")
        spps = [int(s) for s in args.spp_list.split(",") if s.strip()]
        if not spps or min(spps) < 2 or len(args.size) > 2 or min(args.size) < 1:
            raise ValueError("bad --spp-list or --size")
    except (ValueError, ZeroDivisionError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    W = args.size[0]
    H = args.size[1] if len(args.size) > 1 else image_height(window, W)
    name = args.name or os.path.basename(args.scene)
    os.makedirs(args.out, exist_ok=True)

    mi = setup_mitsuba(args.variant)
    try:
        est = Estimator(mi, args.scene, args.convention)
    except (OSError, rs.InputError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    exact, t_exact = exact_image(args.scene, window, W, H, args.threads)
    qx, qy = pixel_centres(window, W, H)
    commit = penumbra_commit()
    print(f"{name}: {W} x {H} pixel centres over [{window[0]}, {window[2]}] x [{window[1]}, "
          f"{window[3]}]; {len(est.lights)} light(s) "
          f"({', '.join(L['name'] + (' flat' if L['flat'] else ' solid') for L in est.lights)})")
    print(f"exact image (penumbra {commit}, Scene.irradiance_image): {t_exact:.2f} s; "
          f"mean E {exact.mean():.6g}, max {exact.max():.6g}")
    print(f"Mitsuba {mi.__version__} variant {mi.variant()}, convention {args.convention}, "
          f"seed {args.seed}")
    print(f"{'spp':>7} {'MAE':>11} {'RMS':>11} {'mean rel':>10} {'RMS/mean':>10} "
          f"{'mean SE':>11} {'(d/SE)^2':>9} {'seconds':>8}")
    rows = []
    last = None
    for n, spp in enumerate(spps):
        t0 = time.time()
        e, se = est.estimate(qx, qy, spp, seed=[args.seed, n, spp])
        dt = time.time() - t0
        r = errors(e, exact.ravel(), se)
        r.update(spp=spp, seconds=dt)
        rows.append(r)
        last = e
        print(f"{spp:7d} {r['mae']:11.4e} {r['rms']:11.4e} {r['rel']:10.4e} {r['nrms']:10.4e} "
              f"{r['se']:11.4e} {r['z2']:9.3f} {dt:8.2f}", flush=True)
    slope, icpt = fit_slope([r["spp"] for r in rows], [r["mae"] for r in rows])
    rslope, _ = fit_slope([r["spp"] for r in rows], [r["rms"] for r in rows])
    print(f"fitted slope of log MAE vs log spp: {slope:.4f} (RMS: {rslope:.4f}; "
          f"plain Monte Carlo: -0.5)")

    # 1 % RMS error (RMS / mean exact E): from the highest spp, with RMS ~ 1/sqrt(spp) and the
    # time linear in spp.
    top = rows[-1]
    spp1 = top["spp"] * (top["nrms"] / 0.01) ** 2
    t1 = top["seconds"] * spp1 / top["spp"]
    reached = [r for r in rows if r["nrms"] <= 0.01]
    msg = (f"first measured at {reached[0]['spp']} spp, {reached[0]['seconds']:.2f} s"
           if reached else "not reached in the list")
    print(f"1 % RMS error (RMS <= 0.01 mean E): about {spp1:.0f} spp, about {t1:.2f} s of Mitsuba "
          f"({msg}); exact image {t_exact:.2f} s")

    with open(os.path.join(args.out, "convergence.csv"), "w") as f:
        f.write(f"# scene {name}; window {' '.join(window)}; {W} x {H} pixel centres\n")
        f.write(f"# machine: {machine()}\n")
        f.write(f"# penumbra commit {commit}; exact image (Scene.irradiance_image, threads "
                f"{args.threads or 'all'}) {t_exact:.3f} s\n")
        f.write(f"# Mitsuba {mi.__version__} {mi.variant()}; convention {args.convention}; seed "
                f"{args.seed}; fitted slope of log MAE vs log spp {slope:.4f} (RMS {rslope:.4f}); "
                f"1 % RMS error at about {spp1:.0f} spp, {t1:.2f} s\n")
        f.write("spp,mae,rms,seconds,mean_rel,rms_over_mean,mean_se,mean_z2\n")
        for r in rows:
            f.write(f"{r['spp']},{r['mae']:.6e},{r['rms']:.6e},{r['seconds']:.3f},"
                    f"{r['rel']:.6e},{r['nrms']:.6e},{r['se']:.6e},{r['z2']:.4f}\n")
    np.save(os.path.join(args.out, "exact.npy"), exact)
    np.save(os.path.join(args.out, "mitsuba.npy"), last.reshape(H, W))
    title = f"{name}, {W}x{H} px" + ("" if args.convention == "docs"
                                     else f", convention {args.convention}")
    plot_convergence(os.path.join(args.out, "convergence.png"), rows, slope, icpt, title)
    plot_side_by_side(os.path.join(args.out, "side_by_side.png"), window, exact,
                      last.reshape(H, W), spps[-1], title)
    for w in ["convergence.csv", "convergence.png", "side_by_side.png", "exact.npy",
              "mitsuba.npy"]:
        print(f"wrote {os.path.join(args.out, w)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
