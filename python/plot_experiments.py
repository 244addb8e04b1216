#!/usr/bin/env python3
"""Draw the paper's experiments: the gains gain1, gain2 and gain3 of penumbra on the three random
scene families, from the CSVs that python/sweep.py --export or bench/paper_sweep.sh writes (the
formats of skeleton_bench --classical and shadows_bench; see docs/experiments.md).

usage: plot_experiments.py SKELETON_CSV SHADOWS_CSV --out DIR [--table FILE.md]

  gain1 = 1 - nodes / classical nodes          (skeleton CSV, column gain1)
  gain2 = 1 - arcs used in step 2 / arcs       (skeleton CSV, column gain2; the full skeleton)
  gain3 = 1 - kept edges / edges, per arrangement (a) and (b)   (shadows CSV, gain3_a, gain3_b)

Writes DIR/paper_gains.png (150 dpi): one row of panels per gain, one column per family, one line
per k: the mean over the scenes of that (family, k, p) (ten seeds of the cube family in the
paper's protocol), with a band from the smallest to the largest value when there are several.
With --table, also a Markdown table of the means (and the number of scenes) into FILE.md.

Exit status: 0 on success, 2 on bad input (missing file, not the expected CSV, no gain values).
"""

import argparse
import math
import os
import sys
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

try:  # as penumbra.plot_experiments (the installed package), or as a script
    from . import plot_benchmarks as pb  # noqa: E402
    from .figure_io import save_png, write_text  # noqa: E402
except ImportError:
    import plot_benchmarks as pb  # noqa: E402
    from figure_io import save_png, write_text  # noqa: E402

FAMILIES = ["cube", "slices", "cone"]
FAMILY_TITLES = {"cube": "(i) centres in a cube", "slices": "(ii) centres on slices of a cube",
                 "cone": "(iii) centres on slices of a cone, light at its apex"}
# (label, kind of table, column)
GAINS = [("gain1 (nodes vs classical skeleton)", "skeleton", "gain1"),
         ("gain2 (arcs not used in step 2)", "skeleton", "gain2"),
         ("gain3 (a) (umbra/penumbra edges removed)", "shadows", "gain3_a"),
         ("gain3 (b) (penumbra/full edges removed)", "shadows", "gain3_b")]
FIGSIZE = (13, 13)
# What the paper reports (its text, "Implementation and experimental results"), drawn in grey:
# points (p, gain) and bounds ("above" / "below" a value for all scenes).
PAPER_POINTS = {"gain1": [(16, 0.50), (64, 0.75)]}
PAPER_BOUNDS = {"gain2": ("above", 0.85), "gain3_a": ("above", 0.70), "gain3_b": ("below", 0.10)}


def read(path, kind):
    """The rows of the `kind` tables of one CSV (InputError when there are none)."""
    rows = pb.read_inputs([path]).get(kind, [])
    if not rows:
        raise pb.InputError("%s: no %s_bench table in it" % (path, kind))
    return rows


def gain_stats(rows, column):
    """{(family, k, p): (mean, min, max, n)} over the rows with a value in [0, 1] (gain1 is -1
    when the classical count was not computed)."""
    acc = OrderedDict()
    for r in rows:
        v = pb._num(r.get(column))
        if not math.isfinite(v) or v < 0 or v > 1:
            continue
        acc.setdefault((r.get("family"), r.get("k"), r.get("p")), []).append(v)
    return {key: (sum(v) / len(v), min(v), max(v), len(v)) for key, v in acc.items()}


def plot(stats, subtitle, path):
    fig, axes = plt.subplots(len(GAINS), len(FAMILIES), figsize=FIGSIZE, squeeze=False, sharex=True)
    fig.subplots_adjust(left=0.07, right=0.98, top=0.91, bottom=0.05, hspace=0.28, wspace=0.18)
    fig.text(0.5, 0.975, "The paper's experiments: gains of the topological approach", ha="center",
             va="top", fontsize=14, fontweight="bold")
    fig.text(0.5, 0.948, subtitle, ha="center", va="top", fontsize=9, color="0.3")
    ks = sorted({key[1] for s in stats.values() for key in s})
    colours = pb.k_colours(ks)
    all_ps = sorted({key[2] for s in stats.values() for key in s} |
                    {p for pts in PAPER_POINTS.values() for p, _ in pts})
    for row, (label, _, column) in enumerate(GAINS):
        for col, fam in enumerate(FAMILIES):
            ax = axes[row][col]
            s = stats[column]
            for k in ks:
                pts = sorted((key[2], v) for key, v in s.items() if key[0] == fam and key[1] == k)
                if not pts:
                    continue
                ps = [p for p, _ in pts]
                mean = [v[0] for _, v in pts]
                ax.plot(ps, mean, marker="o", color=colours[k], label="k = %g" % k)
                if any(v[3] > 1 for _, v in pts):
                    ax.fill_between(ps, [v[1] for _, v in pts], [v[2] for _, v in pts], color=colours[k],
                                    alpha=0.15, linewidth=0)
            for p, v in PAPER_POINTS.get(column, []):
                ax.plot([p], [v], marker="X", markersize=9, color="0.45", linestyle="none",
                        label="paper (all k)" if p == PAPER_POINTS[column][0][0] else None)
            if column in PAPER_BOUNDS:
                side, v = PAPER_BOUNDS[column]
                ax.axhline(v, color="0.45", linestyle="--", linewidth=1)
                ax.annotate("paper: %s %.0f %%" % (side, 100 * v), xy=(0.01, v), xycoords=("axes fraction", "data"),
                            xytext=(2, 3 if side == "above" else -11), textcoords="offset points", fontsize=8,
                            color="0.35")
            ax.set_ylim(0, 1.02)
            ax.grid(True, alpha=0.3)
            if all_ps:
                pb.setup_p_axis(ax, all_ps)
            ax.set_xlabel("")
            if row == 0:
                ax.set_title(FAMILY_TITLES[fam], fontsize=10)
            if col == 0:
                ax.set_ylabel(label, fontsize=9)
            if row == len(GAINS) - 1:
                ax.set_xlabel("p (points per sphere)")
            if col == 0 and row == 0:
                ax.legend(loc="lower right", fontsize=8, title="k (spheres)")
    return save_png(fig, path, pb.DPI)


def table(stats):
    keys = sorted({key for s in stats.values() for key in s},
                  key=lambda t: (FAMILIES.index(t[0]) if t[0] in FAMILIES else 9, t[1], t[2]))
    lines = ["| family | k | p | scenes | gain1 | gain2 | gain3 (a) | gain3 (b) |",
             "|---|---|---|---|---|---|---|---|"]
    for key in keys:
        cells = []
        n = 0
        for _, _, column in GAINS:
            v = stats[column].get(key)
            cells.append("%.3f" % v[0] if v else "–")
            if v:
                n = max(n, v[3])
        lines.append("| %s | %s | %s | %d | %s |" % (key[0], key[1], key[2], n, " | ".join(cells)))
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("skeleton_csv")
    ap.add_argument("shadows_csv")
    ap.add_argument("--out", required=True, help="directory for paper_gains.png")
    ap.add_argument("--table", help="also write a Markdown table of the mean gains here")
    a = ap.parse_args(argv)
    try:
        rows = {"skeleton": read(a.skeleton_csv, "skeleton"), "shadows": read(a.shadows_csv, "shadows")}
        stats = {column: gain_stats(rows[kind], column) for _, kind, column in GAINS}
        if not any(stats.values()):
            raise pb.InputError("%s, %s: no gain values" % (a.skeleton_csv, a.shadows_csv))
        if not os.path.isdir(a.out):
            raise pb.InputError("%s: not a directory" % a.out)
    except pb.InputError as e:
        print("plot_experiments.py: error: %s" % e, file=sys.stderr)
        return 2
    subtitle = pb.describe(rows["skeleton"] + rows["shadows"])
    print("wrote %s" % plot(stats, subtitle, os.path.join(a.out, "paper_gains.png")))
    if a.table:
        write_text(a.table, table(stats))
        print("wrote %s" % a.table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
