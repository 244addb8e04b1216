#!/usr/bin/env python3
"""The paper's Figures 4 and 5, composed as in the paper, from penumbra's output and Mitsuba.

usage: paper_figures.py [--penumbra BIN] [--out DIR] [--work DIR] [--figure 4|5|all]
                        [--spp N] [--size W] [--render-spp M] [--quick]

Figure 4: four triangles, one of which is the light (tests/data/four_triangles.json).
  top:    (a) our output, the boundaries of the umbra and the penumbra with ticks on the side where
          the light is locally more visible; (b) the arrangements (a) (red) and (b) (blue) after
          step 2, with the kept boundaries in black;
  middle: (c), (d) zooms on details of the arrangements (each recomputed exactly by
          `penumbra shadows --window ZOOM --curves`, so the zoom is as sharp as the full view);
  bottom: (e) the three regions; (f) the same scene path-traced by Mitsuba 3 from a perspective
          camera above the plane (the paper used PBRT).
Figure 5: thirty convex polyhedra, two of which are lights (28 random convex polyhedra under two
  tetrahedral lights, rational coordinates, in general position: figure5_scene).
  top:    (a) our output (regions and boundaries of the combined layer); (b) a zoom on a detail;
  bottom: (c) the regions; (d) the Mitsuba render.
Each caption gives the pixel agreement measured by python/mitsuba/render_scene.py on that scene:
the share of pixel centres of a W x H grid over the window whose Mitsuba class (visible fraction 0,
1, or between, from N shadow rays per light) equals the exact label, and the disagreements away
from boundaries (more than 2 pixels from a boundary curve), which must be 0.

Written to OUT (default docs/figures): figure4.png, figure4.pdf, figure5.png, figure5.pdf and
figure4.txt, figure5.txt (the captions). Intermediate files (result.json, Mitsuba images, summary)
go to WORK (default build/paper-figures). --quick: small images and few samples (for the test).
Exit status 0; 1 when Mitsuba disagrees away from boundaries; 2 on bad input or a failing step.
"""

import argparse
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import PathPatch, Rectangle  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from figure_io import write_text  # noqa: E402
from show_result import layer_polygons, polygons_path  # noqa: E402

KIND_COLOURS = {"umbra": "#202030", "penumbra": "#808096", "full": "#faf5dc"}
BOUNDARY_COLOURS = {"umbra-penumbra": "#e07b00", "penumbra-full": "#1a2a6c", "umbra-full": "#b0102a"}
ARRANGEMENT_COLOURS = {"a": "#dc2828", "b": "#285ae6"}


class StepError(Exception):
    pass


def run(cmd, what):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode not in (0, 1) or (p.returncode == 1 and "render_scene" not in " ".join(cmd)):
        raise StepError(f"{what} failed (exit {p.returncode}): {' '.join(cmd)}\n{p.stderr.strip()}")
    return p


def shadows(penumbra, scene, out, window=None):
    cmd = [penumbra, "shadows", scene, "-o", out, "--curves"]
    if window is not None:
        cmd += ["--window"] + [repr(float(v)) for v in window]
    run(cmd, "penumbra shadows")
    with open(out) as f:
        return json.load(f)


def mitsuba(scene, result_path, work, spp, size, render_spp):
    """render_scene.py on the scene: the pixel summary and the perspective render's file."""
    summary = os.path.join(work, "mitsuba_summary.json")
    cmd = [sys.executable, os.path.join(HERE, "mitsuba", "render_scene.py"), scene, result_path,
           "--out", work, "--spp", str(spp), "--size", str(size), "--summary", summary,
           "--perspective-spp", str(render_spp)]
    p = run(cmd, "python/mitsuba/render_scene.py")
    with open(summary) as f:
        s = json.load(f)
    s["exit"] = p.returncode
    return s, os.path.join(work, "mitsuba_perspective.png")


# ----------------------------------------------------------------------------------------------
# Drawing


def setup(ax, window, title):
    x0, y0, x1, y1 = window
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=9, loc="left")
    ax.tick_params(labelsize=7)


def draw_regions(ax, result, layer="*"):
    for kind in ("full", "penumbra", "umbra"):
        polys = layer_polygons(result, layer).get(kind, [])
        if polys:
            ax.add_patch(PathPatch(polygons_path(polys), facecolor=KIND_COLOURS[kind], edgecolor="none",
                                   linewidth=0))


def draw_boundaries(ax, result, layer="*", width=1.2, colour=None, ticks=False):
    diag = np.hypot(result["window"][2] - result["window"][0], result["window"][3] - result["window"][1])
    for b in result["boundaries"]:
        if b["light"] != layer:
            continue
        c = colour or BOUNDARY_COLOURS[b["kind"]]
        for cv in b["curves"]:
            P = np.asarray(cv["polyline"], dtype=float)
            ax.plot(P[:, 0], P[:, 1], color=c, linewidth=width, solid_capstyle="round")
            if ticks and cv.get("lit_side") in ("+", "-"):
                draw_ticks(ax, P, cv["conic"], 1 if cv["lit_side"] == "+" else -1, 0.006 * diag, c)


def draw_ticks(ax, P, conic, side, tick, colour):
    """Short ticks on the side where the light is locally more visible (the paper's shading)."""
    r, s, t, u, v, _ = (float(c) for c in conic)
    seg = np.diff(P, axis=0)
    length = np.hypot(seg[:, 0], seg[:, 1])
    acc = np.concatenate([[0], np.cumsum(length)])
    for at in np.arange(1.5 * tick, acc[-1], 3 * tick):
        k = min(np.searchsorted(acc, at, side="right") - 1, len(seg) - 1)
        f = (at - acc[k]) / max(length[k], 1e-300)
        x, y = P[k] + f * seg[k]
        gx, gy = 2 * r * x + t * y + u, 2 * s * y + t * x + v
        g = np.hypot(gx, gy)
        if g > 0:
            ax.plot([x, x + side * tick * gx / g], [y, y + side * tick * gy / g], color=colour, linewidth=0.6)


def draw_arrangements(ax, result, lights=None):
    for a in result.get("arrangements", []):
        if lights is not None and a["light"] not in lights:
            continue
        for e in a["edges"]:
            P = np.asarray(e["polyline"], dtype=float)
            ax.plot(P[:, 0], P[:, 1], color=ARRANGEMENT_COLOURS[a["arrangement"]], linewidth=0.7, alpha=0.9)


def zoom_box(ax, window, label):
    x0, y0, x1, y1 = window
    ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, edgecolor="#10a040", linewidth=1.2))
    ax.text(x1, y1, f" {label}", color="#10a040", fontsize=8, va="bottom")


def pick_zooms(result, count, frac):
    """Square windows (side frac of the window's larger side) around the places where most
    arrangement edges end, apart from each other: the details worth a zoom."""
    x0, y0, x1, y1 = result["window"]
    side = frac * max(x1 - x0, y1 - y0)
    ends = []
    for a in result.get("arrangements", []):
        for e in a["edges"]:
            ends += [e["polyline"][0], e["polyline"][-1]]
    E = np.asarray(ends, dtype=float).reshape(-1, 2)
    inside = (E[:, 0] > x0 + side) & (E[:, 0] < x1 - side) & (E[:, 1] > y0 + side) & (E[:, 1] < y1 - side)
    E = E[inside] if inside.any() else E
    zooms = []
    for _ in range(count):
        if len(E) == 0:
            break
        d = np.abs(E[:, None, :] - E[None, :, :]).max(axis=2)
        score = (d < side / 2).sum(axis=1)
        c = E[int(score.argmax())]
        zooms.append([c[0] - side / 2, c[1] - side / 2, c[0] + side / 2, c[1] + side / 2])
        E = E[np.abs(E - c).max(axis=1) > 1.5 * side]
    return zooms


def show_image(ax, path, title):
    from PIL import Image

    img = np.asarray(Image.open(path))
    ax.imshow(img, cmap="gray" if img.ndim == 2 else None, vmin=0, vmax=255)
    ax.set_axis_off()
    ax.set_title(title, fontsize=9, loc="left")


def agreement_text(summary):
    s = summary["layers"]["*"]
    share = 100.0 * s["agree"] / s["pixels"]
    W, H = summary["size"]
    return (f"Pixel agreement with Mitsuba {summary['mitsuba']} ({W} x {H} pixel centres, {summary['spp']} "
            f"shadow rays per pixel and light, combined layer): {share:.2f} % of the pixels; "
            f"{s['disagree_near_boundary']} disagree within {summary['boundary_pixels']:g} pixels of a "
            f"boundary (finite sampling), {summary['disagree_away_total']} away from the boundaries.")


def save(fig, out, name, caption):
    os.makedirs(out, exist_ok=True)
    fig.text(0.01, 0.005, caption, fontsize=7, wrap=True, va="bottom", ha="left")
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(out, f"{name}.{ext}"), dpi=150)
    plt.close(fig)
    write_text(os.path.join(out, f"{name}.txt"), caption + "\n")
    print(f"wrote {os.path.join(out, name)}.png, .pdf, .txt")


# ----------------------------------------------------------------------------------------------
# The figures


def figure4(args):
    scene = os.path.join(ROOT, "tests", "data", "four_triangles.json")
    work = os.path.join(args.work, "figure4")
    os.makedirs(work, exist_ok=True)
    rpath = os.path.join(work, "result.json")
    result = shadows(args.penumbra, scene, rpath)
    zooms = pick_zooms(result, 2, 0.12)
    zoomed = [shadows(args.penumbra, scene, os.path.join(work, f"zoom{i}.json"), z) for i, z in enumerate(zooms)]
    summary, render = mitsuba(scene, rpath, os.path.join(work, "mitsuba"), args.spp, args.size, args.render_spp)

    fig, axes = plt.subplots(3, 2, figsize=(9.5, 13.5))
    w = result["window"]
    setup(axes[0, 0], w, "(a) our output: the boundaries of the umbra and the penumbra")
    draw_boundaries(axes[0, 0], result, ticks=True)
    setup(axes[0, 1], w, "(b) arrangements (a) (red) and (b) (blue) after step 2; kept: grey")
    draw_boundaries(axes[0, 1], result, width=3.0, colour="#b8b8b8")
    draw_arrangements(axes[0, 1], result)
    for i, (z, r) in enumerate(zip(zooms, zoomed)):
        zoom_box(axes[0, 1], z, "cd"[i])
        ax = axes[1, i]
        setup(ax, z, f"({'cd'[i]}) zoom on a detail of (b)")
        draw_boundaries(ax, r, width=3.0, colour="#b8b8b8")
        draw_arrangements(ax, r)
    for i in range(len(zooms), 2):
        axes[1, i].set_axis_off()
    setup(axes[2, 0], w, "(e) the umbra, the penumbra and the fully lit region")
    draw_regions(axes[2, 0], result)
    draw_boundaries(axes[2, 0], result, width=0.8)
    show_image(axes[2, 1], render, f"(f) Mitsuba path tracer, perspective ({args.render_spp} spp)")
    fig.suptitle("Figure 4: four triangles, one of which is the light", fontsize=11)
    fig.tight_layout(rect=(0, 0.04, 1, 0.97))
    caption = ("Figure 4. Four triangles, one of which is the light (tests/data/four_triangles.json). "
               "(a) penumbra's exact boundaries (umbra/penumbra orange, penumbra/full light dark blue), ticks "
               "on the side where the light is more visible; (b) the arrangements after step 2 (the edges the "
               "crossing filter keeps underlaid in grey), (c), (d) "
               "zooms on the green boxes, each recomputed exactly in its window; (e) the regions; (f) Mitsuba's "
               "path tracer. " + agreement_text(summary))
    save(fig, args.out, "figure4", caption)
    return summary


def figure5_scene(path, seed=5):
    """Twenty-eight convex polyhedra (hulls of 6 random points within 0.8 of centres on a jittered
    7 x 4 grid, heights 2.5 to 6) under two lights (tetrahedra near z = 11 and z = 15: lights are opaque for each other, and two at one height would cast each other's shadows far away), with rational
    coordinates of denominator 97: in general position (penumbra check says so) and written with
    exact fractions."""
    import random
    from fractions import Fraction

    rng = random.Random(seed)

    def q(v):
        f = Fraction(round(v * 97), 97)
        return f"{f.numerator}/{f.denominator}" if f.denominator != 1 else str(f.numerator)

    def blob(cx, cy, cz, r, n):
        pts = []
        while len(pts) < n:
            d = [rng.uniform(-1, 1) for _ in range(3)]
            if sum(c * c for c in d) <= 1:
                pts.append([q(cx + r * d[0]), q(cy + r * d[1]), q(cz + r * d[2])])
        return pts

    objects = [{"name": "sun1", "light": True, "vertices": blob(-1.0, 0.5, 11.0, 0.9, 4)},
               {"name": "sun2", "light": True, "vertices": blob(1.5, -0.5, 15.0, 0.9, 4)}]
    for i in range(7):
        for j in range(4):
            cx = -6 + 2 * i + rng.uniform(-0.25, 0.25)
            cy = -3 + 2 * j + rng.uniform(-0.25, 0.25)
            objects.append({"name": f"p{i}{j}", "vertices": blob(cx, cy, rng.uniform(2.5, 6.0), 0.8, 6)})
    scene = {"comment": "The paper's Figure 5 setting (python/paper_figures.py, seed %d): 28 convex polyhedra "
             "under two lights, rational coordinates of denominator 97, in general position." % seed,
             "objects": objects}
    write_text(path, json.dumps(scene, indent=1) + "\n")


def figure5(args):
    work = os.path.join(args.work, "figure5")
    os.makedirs(work, exist_ok=True)
    scene = os.path.join(work, "scene.json")
    figure5_scene(scene)
    run([args.penumbra, "check", scene], "penumbra check")
    rpath = os.path.join(work, "result.json")
    result = shadows(args.penumbra, scene, rpath)
    zooms = pick_zooms(result, 1, 0.15)
    zoomed = [shadows(args.penumbra, scene, os.path.join(work, "zoom.json"), z) for z in zooms]
    summary, render = mitsuba(scene, rpath, os.path.join(work, "mitsuba"), args.spp, args.size, args.render_spp)

    fig, axes = plt.subplots(2, 2, figsize=(10, 10))
    w = result["window"]
    setup(axes[0, 0], w, "(a) our output: regions and boundaries of both lights")
    draw_regions(axes[0, 0], result)
    draw_boundaries(axes[0, 0], result, width=0.7)
    if zooms:
        zoom_box(axes[0, 0], zooms[0], "b")
        setup(axes[0, 1], zooms[0], "(b) zoom on a detail, with the arrangements after step 2")
        draw_regions(axes[0, 1], zoomed[0])
        draw_boundaries(axes[0, 1], zoomed[0], width=3.0, colour="#b8b8b8")
        draw_arrangements(axes[0, 1], zoomed[0])
    else:
        axes[0, 1].set_axis_off()
    setup(axes[1, 0], w, "(c) the umbra, the penumbra and the fully lit region")
    draw_regions(axes[1, 0], result)
    show_image(axes[1, 1], render, f"(d) Mitsuba path tracer, perspective ({args.render_spp} spp)")
    fig.suptitle("Figure 5: thirty convex polyhedra, two of which are lights", fontsize=11)
    fig.tight_layout(rect=(0, 0.04, 1, 0.97))
    caption = ("Figure 5. Thirty convex polyhedra, two of which are lights (28 random convex polyhedra under two "
               "tetrahedral lights, python/paper_figures.py's figure5_scene). (a) the exact regions of the combined layer (umbra where both lights are "
               "hidden, full light where both are seen) and their boundaries; (b) a zoom (green box) with the "
               "arrangements after step 2 (red (a), blue (b); kept edges underlaid in grey); (c) the regions; (d) Mitsuba's path tracer. "
               + agreement_text(summary))
    save(fig, args.out, "figure5", caption)
    return summary


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--penumbra", default=os.path.join(ROOT, "build", "penumbra"))
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "figures"))
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "paper-figures"))
    ap.add_argument("--figure", choices=["4", "5", "all"], default="all")
    ap.add_argument("--spp", type=int, default=256, help="shadow rays per pixel and light (pixel agreement)")
    ap.add_argument("--size", type=int, default=320, help="width of the pixel grid of the agreement")
    ap.add_argument("--render-spp", type=int, default=64, help="samples per pixel of the path-traced render")
    ap.add_argument("--quick", action="store_true", help="small images and few samples (tests)")
    args = ap.parse_args(argv)
    if args.quick:
        args.spp, args.size, args.render_spp = 32, 48, 4
    if not os.access(args.penumbra, os.X_OK):
        print(f"error: {args.penumbra}: no penumbra binary (build it, or give --penumbra)", file=sys.stderr)
        return 2
    try:
        import mitsuba  # noqa: F401
    except ImportError:
        print("error: Mitsuba 3 is not installed (pip install -r python/mitsuba/requirements.txt)", file=sys.stderr)
        return 2
    bad = 0
    try:
        if args.figure in ("4", "all"):
            bad += figure4(args)["disagree_away_total"]
        if args.figure in ("5", "all"):
            bad += figure5(args)["disagree_away_total"]
    except StepError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
