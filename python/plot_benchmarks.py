#!/usr/bin/env python3
"""Draw the benchmark CSVs of penumbra (bench/shadows_bench, bench/skeleton_bench).

The benchmark binaries measure and print CSV (one header, one line per run); this script only
reads that CSV and draws PNGs, in the manner of Manifold's benchmark scripts.

usage: plot_benchmarks.py CSV_OR_MD [CSV_OR_MD ...] --out DIR

Inputs are CSV files (the output of bench/shadows_sweep.sh, bench/skeleton_sweep.sh, or of one
run of a binary) or Markdown files such as docs/benchmarks.md, from which every ``` fenced block
whose first line is a known header is read. The kind of each table is told by its header:

  shadows   machine,cores,build,commit,family,k,p,seed,lights,...   (bench/shadows_bench)
  skeleton  machine,cores,build,commit,algorithm,family,k,p,...     (bench/skeleton_bench)

Tables of any other kind (e.g. bench/classify_bench) are ignored with a message on stderr.

Figures written into DIR (PNG, 150 dpi), when the inputs hold the data:
  shadows_time.png, shadows_phases.png, shadows_memory.png, gain3.png, arrangement_sizes.png
  (shadows tables) and skeleton_time.png (skeleton tables with a skeleton_s or total_s column).

Exit status: 0 on success, 2 on bad input (missing or unreadable file, no known table).
"""

import argparse
import csv
import math
import os
import sys
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

try:  # as penumbra.plot_benchmarks (the installed package), or as a script
    from .figure_io import save_png  # noqa: E402
except ImportError:
    from figure_io import save_png  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import FixedLocator, NullLocator, FuncFormatter  # noqa: E402

DPI = 150
# Figure sizes in inches; at DPI the PNGs are exactly (w * DPI) x (h * DPI) pixels.
FIGSIZE = {
    "shadows_time": (10, 6.5),
    "shadows_phases": (12, 9),
    "shadows_memory": (8, 5.5),
    "gain3": (8, 5.5),
    "arrangement_sizes": (12, 5.5),
    "skeleton_time": (8, 5.5),
}

SHADOWS_PREFIX = ["machine", "cores", "build", "commit", "family", "k", "p", "seed", "lights"]
SHADOWS_COLUMNS = (
    "machine,cores,build,commit,family,k,p,seed,lights,threads,skeleton_s,traces_s,"
    "arrangement_a_s,filter_a_s,arrangement_b_s,filter_b_s,map_s,verify_s,combined_s,output_s,"
    "shadows_s,total_s,raster_px,raster_s,peak_mb,skeleton_arcs,traces_a,edges_a,kept_a,traces_b,"
    "edges_b,kept_b,boundary_curves,gain3_a,gain3_b"
).split(",")
SKELETON_PREFIX = ["machine", "cores", "build", "commit", "algorithm", "family", "k", "p"]
SKELETON_TIME_COLUMNS = ["skeleton_s", "total_s"]  # the first one present is the total time

# The phases of compute_shadows, in pipeline order (columns NAME_s of the shadows CSV).
SHADOWS_PHASES = ["traces", "trim", "arrangement_a", "filter_a", "arrangement_b", "filter_b", "map",
                  "verify", "combined", "output"]

# Fields that identify a series besides k: rows differing in one of them are never joined.
SHADOWS_GROUP_FIELDS = ["machine", "cores", "build", "commit", "family", "seed", "lights", "threads",
                        "skeleton_scope"]
SKELETON_GROUP_FIELDS = ["machine", "cores", "build", "commit", "algorithm", "family", "seed",
                         "threads", "classical"]

MARKERS = ["o", "s", "^", "D", "v", "P", "X", "*"]


class InputError(Exception):
    """Bad input: the message names the file (and line) and the problem."""


class Table:
    """One CSV table: its kind, its columns and its rows (dicts of parsed values)."""

    def __init__(self, kind, columns, source):
        self.kind = kind
        self.columns = columns
        self.source = source
        self.rows = []


def log(msg):
    print(msg, file=sys.stderr)


def classify_header(fields):
    """Return (kind, reason): kind is "shadows", "skeleton" or None (then reason says why)."""
    fields = [f.strip() for f in fields]
    if fields[:len(SHADOWS_PREFIX)] == SHADOWS_PREFIX:
        missing = [c for c in SHADOWS_COLUMNS if c not in fields]
        if missing:
            return None, "shadows_bench header without column(s) " + ", ".join(missing)
        return "shadows", ""
    if fields[:len(SKELETON_PREFIX)] == SKELETON_PREFIX:
        return "skeleton", ""
    shown = ",".join(fields)
    if len(shown) > 70:
        shown = shown[:67] + "..."
    if fields and fields[0] == "machine":
        return None, "unknown benchmark header '%s'" % shown
    return None, "not a benchmark CSV header ('%s')" % shown


# Columns that are names, never numbers (a commit like 5e19864 would read as a float).
TEXT_COLUMNS = {"machine", "build", "commit", "family", "skeleton_scope", "algorithm"}


def parse_value(text, column=None):
    t = text.strip()
    if column in TEXT_COLUMNS:
        return t
    try:
        v = float(t)
    except ValueError:
        return t
    if math.isfinite(v) and v == int(v) and "." not in t and "e" not in t.lower():
        return int(v)
    return v


def parse_lines(lines, source, first_lineno=1):
    """Parse CSV lines (a header, rows; a later line starting with "machine," begins a new
    table, as when several runs' outputs are concatenated). Returns (tables, messages)."""
    tables, messages = [], []
    table = None          # the table rows are added to
    skipping = False      # inside a table of an unknown kind
    for i, line in enumerate(lines):
        lineno = first_lineno + i
        if not line.strip():
            continue
        fields = [f.strip() for f in next(csv.reader([line]))]
        if table is not None and fields == table.columns:  # the same header repeated
            continue
        if (table is None and not skipping) or fields[0] == "machine":
            kind, reason = classify_header(fields)
            if kind is None:
                messages.append("%s:%d: ignored: %s" % (source, lineno, reason))
                table, skipping = None, True
            else:
                table = Table(kind, fields, "%s:%d" % (source, lineno))
                tables.append(table)
                skipping = False
            continue
        if skipping:
            continue
        if len(fields) != len(table.columns):
            messages.append("%s:%d: ignored row with %d fields (header has %d)"
                            % (source, lineno, len(fields), len(table.columns)))
            continue
        row = {c: parse_value(v, c) for c, v in zip(table.columns, fields)}
        bad = [c for c in ("k", "p") if not isinstance(row[c], (int, float))]
        if bad:
            messages.append("%s:%d: ignored row: %s not a number" % (source, lineno, ", ".join(bad)))
            continue
        row["_source"] = "%s:%d" % (source, lineno)
        table.rows.append(row)
    return tables, messages


def markdown_blocks(text):
    """Yield (first line number, lines) of every ``` fenced block of a Markdown text."""
    lines = text.splitlines()
    inside, start, block = False, 0, []
    for i, line in enumerate(lines, 1):
        if line.lstrip().startswith("```"):
            if inside:
                yield start, block
                inside = False
            else:
                inside, start, block = True, i + 1, []
        elif inside:
            block.append(line)


def read_input(path):
    """Read one CSV or Markdown file. Returns (tables, messages); raises InputError."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except FileNotFoundError:
        raise InputError("%s: no such file" % path)
    except (OSError, UnicodeDecodeError) as e:
        raise InputError("%s: cannot read: %s" % (path, e))
    if path.lower().endswith((".md", ".markdown")) or "```" in text:
        tables, messages = [], []
        for start, block in markdown_blocks(text):
            body = [b for b in block if b.strip()]
            if not body:
                continue
            kind, reason = classify_header(next(csv.reader([body[0]])))
            if kind is None:
                if body[0].startswith("machine,"):
                    messages.append("%s:%d: ignored fenced block: %s" % (path, start, reason))
                continue
            t, m = parse_lines(block, path, start)
            tables += t
            messages += m
        return tables, messages
    return parse_lines(text.splitlines(), path)


def read_inputs(paths):
    """Read every input; returns {kind: [rows]} of the known tables. Messages go to stderr."""
    rows = {"shadows": [], "skeleton": []}
    for path in paths:
        tables, messages = read_input(path)
        for m in messages:
            log(m)
        for t in tables:
            log("%s: %s table, %d row(s)" % (t.source, t.kind, len(t.rows)))
            for r in t.rows:
                if t.kind == "skeleton":
                    r["classical"] = "with classical count" if _num(r.get("classical_s", 0)) > 0 else ""
                    r["_time_column"] = next((c for c in SKELETON_TIME_COLUMNS if c in t.columns),
                                             None)
            rows[t.kind] += t.rows
    return rows


def _num(v):
    return v if isinstance(v, (int, float)) else float("nan")


# ---------------------------------------------------------------------------------------------
# Series: rows grouped by (metadata group, k), sorted by p.


def series(rows, group_fields):
    """Return (list of (label, group index, k, rows sorted by p), groups). The label names the
    group fields that differ between groups (only k when there is one group)."""
    groups = OrderedDict()
    for r in rows:
        groups.setdefault(tuple(str(r.get(f, "")) for f in group_fields), []).append(r)
    varying = [i for i, _ in enumerate(group_fields)
               if len({g[i] for g in groups}) > 1]
    out = []
    for gi, (g, grows) in enumerate(groups.items()):
        suffix = ", ".join("%s" % g[i] if group_fields[i] in ("commit", "machine", "build", "skeleton_scope",
                                                              "classical", "algorithm", "family")
                           else "%s=%s" % (group_fields[i], g[i]) for i in varying if g[i])
        for k in sorted({r["k"] for r in grows}):
            krows = sorted((r for r in grows if r["k"] == k), key=lambda r: r["p"])
            label = "k = %g" % k + (" (%s)" % suffix if suffix else "")
            out.append((label, gi, k, krows))
    return out, list(groups)


def mean_by_p(rows, column, where=None):
    """[(p, mean of column)] over the rows with a finite value (duplicated runs are averaged)."""
    acc = OrderedDict()
    for r in rows:
        if where is not None and not where(r):
            continue
        v = _num(r.get(column))
        if math.isfinite(v):
            acc.setdefault(r["p"], []).append(v)
    return [(p, sum(v) / len(v)) for p, v in acc.items()]


def k_colours(ks):
    cmap = plt.get_cmap("tab10")
    return {k: cmap(i % 10) for i, k in enumerate(sorted(set(ks)))}


def describe(rows):
    """Subtitle: machine(s), build(s), commit(s) and the other fixed parameters of the rows."""
    def values(field):
        seen = OrderedDict()
        for r in rows:
            if field in r and str(r[field]) != "":
                seen[str(r[field])] = True
        return list(seen)
    machines = []
    for r in rows:
        m = "%s (%s cores)" % (r.get("machine", "?"), r.get("cores", "?"))
        if m not in machines:
            machines.append(m)
    parts = ["machine: " + ", ".join(machines),
             "build: " + ", ".join(values("build")),
             "commit%s: %s" % ("s" if len(values("commit")) > 1 else "", ", ".join(values("commit")))]
    extra = []
    for f, name in (("family", "scene"), ("seed", "seed"), ("lights", "lights"),
                    ("threads", "threads")):
        v = values(f)
        if v:
            extra.append("%s %s" % (name, "/".join(v)))
    return "   ".join(parts) + ("   (" + ", ".join(extra) + ")" if extra else "")


def setup_p_axis(ax, ps):
    ax.set_xscale("log", base=2)
    ps = sorted(set(ps))
    ax.xaxis.set_major_locator(FixedLocator(ps))
    ax.xaxis.set_minor_locator(NullLocator())
    ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: "%g" % v))
    if ps:
        ax.set_xlim(ps[0] / 2 ** 0.3, ps[-1] * 2 ** 0.3)
    ax.set_xlabel("p (points per sphere, log\u2082 scale)")
    ax.grid(True, which="major", alpha=0.3)


def new_figure(name, title, subtitle, nrows=1, ncols=1, **kw):
    fig, axes = plt.subplots(nrows, ncols, figsize=FIGSIZE[name], dpi=DPI, **kw)
    fig.text(0.5, 0.985, title, ha="center", va="top", fontsize=13, fontweight="bold")
    fig.text(0.5, 0.945, subtitle, ha="center", va="top", fontsize=8.5, color="0.3")
    return fig, axes


def save(fig, path):
    """Write the figure through a temporary file in the same directory and a rename."""
    fig.tight_layout(rect=(0, 0, 1, 0.925))
    return save_png(fig, path, DPI)


# ---------------------------------------------------------------------------------------------
# Figures of the shadows benchmark.


def plot_shadows_time(rows, path):
    ser, groups = series(rows, SHADOWS_GROUP_FIELDS)
    colours = k_colours(r["k"] for r in rows)
    fig, ax = new_figure("shadows_time", "Exact shadows end to end: time per run", describe(rows))
    phases = [("total_s", "-", "total (skeleton + shadows)"), ("skeleton_s", "--", "skeleton"),
              ("shadows_s", ":", "shadows (compute_shadows)")]
    raster_sizes = set()
    for label, gi, k, krows in ser:
        marker = MARKERS[gi % len(MARKERS)] if len(groups) > 1 else "o"
        for col, style, _ in phases:
            pts = mean_by_p(krows, col)
            if pts:
                ax.plot([p for p, _ in pts], [v for _, v in pts], linestyle=style, marker=marker,
                        markersize=3.5, color=colours[k], linewidth=1.6)
        rpts = mean_by_p(krows, "raster_s", lambda r: _num(r.get("raster_px", 0)) > 0)
        if rpts:
            raster_sizes |= {int(r["raster_px"]) for r in krows if _num(r["raster_px"]) > 0}
            ax.plot([p for p, _ in rpts], [v for _, v in rpts], linestyle="none", marker="X",
                    markersize=9, markeredgecolor="black", markeredgewidth=0.6, color=colours[k])
    ax.set_yscale("log")
    ax.set_ylabel("wall-clock time (s, log scale)")
    setup_p_axis(ax, [r["p"] for r in rows])
    k_handles = [Line2D([], [], color=colours[k], linewidth=3, label=label,
                        marker=MARKERS[gi % len(MARKERS)] if len(groups) > 1 else None, markersize=6)
                 for label, gi, k, _ in ser]
    phase_handles = [Line2D([], [], color="0.2", linestyle=s, linewidth=1.6, label=lab)
                     for _, s, lab in phases]
    if raster_sizes:
        size = "/".join("%d\u00b2" % s for s in sorted(raster_sizes))
        phase_handles.append(Line2D([], [], color="0.6", marker="X", markersize=9,
                                    markeredgecolor="black", linestyle="none",
                                    label="penumbra raster %s px (same window)" % size))
    leg1 = ax.legend(handles=k_handles, title="k (spheres)", loc="upper left", fontsize=8.5)
    ax.add_artist(leg1)
    ax.legend(handles=phase_handles, title="phase", loc="lower right", fontsize=8.5)
    return save(fig, path)


def plot_shadows_phases(rows, path):
    # One bar per (group, k, p), grouped by k.
    ser, groups = series(rows, SHADOWS_GROUP_FIELDS)
    bars = []  # (x, label, {phase: seconds}, shadows_s)
    x = 0.0
    group_centres = []
    for label, gi, k, krows in ser:
        xs = []
        for p in sorted({r["p"] for r in krows}):
            vals = {ph: dict(mean_by_p(krows, ph + "_s")).get(p, 0.0) for ph in SHADOWS_PHASES}
            total = dict(mean_by_p(krows, "shadows_s")).get(p, float("nan"))
            bars.append((x, "%g" % p, vals, total))
            xs.append(x)
            x += 1
        group_centres.append(((xs[0] + xs[-1]) / 2 if xs else x, label))
        x += 0.8
    fig, (ax, axf) = new_figure("shadows_phases", "Exact shadows: time of each phase of "
                                "compute_shadows", describe(rows), nrows=2, ncols=1, sharex=True)
    cmap = plt.get_cmap("tab10")
    colours = {ph: cmap(i % 10) for i, ph in enumerate(SHADOWS_PHASES)}
    xs = [b[0] for b in bars]
    bottoms = [0.0] * len(bars)
    fbottoms = [0.0] * len(bars)
    for ph in SHADOWS_PHASES:
        vals = [b[2][ph] for b in bars]
        ax.bar(xs, vals, bottom=bottoms, color=colours[ph], width=0.8, label=ph)
        fr = [v / b[3] * 100 if b[3] and math.isfinite(b[3]) else 0 for v, b in zip(vals, bars)]
        axf.bar(xs, fr, bottom=fbottoms, color=colours[ph], width=0.8)
        bottoms = [a + v for a, v in zip(bottoms, vals)]
        fbottoms = [a + v for a, v in zip(fbottoms, fr)]
    # What shadows_s holds beyond the listed phases (setup, bookkeeping).
    other = [max(0.0, b[3] - s) if math.isfinite(b[3]) else 0 for b, s in zip(bars, bottoms)]
    if any(o > 0 for o in other):
        ax.bar(xs, other, bottom=bottoms, color="white", edgecolor="0.5", hatch="///",
               linewidth=0.5, width=0.8, label="other (shadows_s \u2212 sum)")
        axf.bar(xs, [o / b[3] * 100 if b[3] else 0 for o, b in zip(other, bars)],
                bottom=fbottoms, color="white", edgecolor="0.5", hatch="///", linewidth=0.5,
                width=0.8)
    ax.set_ylabel("time (s)")
    ax.set_title("seconds per phase (bar height = shadows_s)", fontsize=10)
    axf.set_ylabel("share of shadows_s (%)")
    axf.set_ylim(0, 100)
    axf.set_title("share of each phase", fontsize=10)
    axf.set_xticks(xs)
    axf.set_xticklabels([b[1] for b in bars], fontsize=8)
    axf.set_xlabel("p (points per sphere), grouped by k", labelpad=30)
    for centre, label in group_centres:
        # "k = 30 (270f8d2, shadows)" on two lines, so that neighbouring groups do not overlap.
        label = label.replace(" (", "\n(", 1)
        axf.annotate(label, xy=(centre, 0), xycoords=("data", "axes fraction"),
                     xytext=(0, -17), textcoords="offset points", ha="center", va="top",
                     fontsize=9, fontweight="bold")
    for a in (ax, axf):
        a.grid(True, axis="y", alpha=0.3)
        a.set_axisbelow(True)
    ax.legend(loc="upper left", fontsize=8.5, ncol=2, title="phase")
    return save(fig, path)


def plot_per_k(rows, path, name, title, columns, ylabel, logy, ylim=None, panels=None):
    """Lines of columns vs p, one colour per k; columns = [(column, linestyle, label)].
    panels = [(panel title, columns)] draws side-by-side panels sharing y instead."""
    ser, groups = series(rows, SHADOWS_GROUP_FIELDS)
    colours = k_colours(r["k"] for r in rows)
    panels = panels or [(None, columns)]
    fig, axes = new_figure(name, title, describe(rows), ncols=len(panels), sharey=True,
                           squeeze=False)
    axes = list(axes[0])
    for ax, (ptitle, cols) in zip(axes, panels):
        for label, gi, k, krows in ser:
            marker = MARKERS[gi % len(MARKERS)] if len(groups) > 1 else "o"
            for col, style, _ in cols:
                pts = mean_by_p(krows, col)
                if pts:
                    ax.plot([p for p, _ in pts], [v for _, v in pts], linestyle=style,
                            marker=marker, markersize=3.5, color=colours[k], linewidth=1.6)
        if logy:
            ax.set_yscale("log")
        if ylim:
            ax.set_ylim(*ylim)
        setup_p_axis(ax, [r["p"] for r in rows])
        if ptitle:
            ax.set_title(ptitle, fontsize=10)
        handles = [Line2D([], [], color=colours[k], linewidth=3, label=label)
                   for label, gi, k, _ in ser]
        if len(cols) > 1:
            handles += [Line2D([], [], color="0.2", linestyle=s, linewidth=1.6, label=lab)
                        for _, s, lab in cols]
        ax.legend(handles=handles, fontsize=8.5, loc="best")
    axes[0].set_ylabel(ylabel)
    return save(fig, path)


def plot_shadows(rows, out):
    written = [plot_shadows_time(rows, os.path.join(out, "shadows_time.png")),
               plot_shadows_phases(rows, os.path.join(out, "shadows_phases.png"))]
    written.append(plot_per_k(rows, os.path.join(out, "shadows_memory.png"), "shadows_memory",
                              "Exact shadows end to end: peak memory",
                              [("peak_mb", "-", "peak_mb")],
                              "peak resident memory (MB, log scale)", logy=True))
    written.append(plot_per_k(
        rows, os.path.join(out, "gain3.png"), "gain3",
        "gain3 = (edges \u2212 kept) / edges of each arrangement",
        [("gain3_a", "-", "gain3_a (arrangement (a), umbra/penumbra)"),
         ("gain3_b", "--", "gain3_b (arrangement (b), penumbra/full)")],
        "gain3 (fraction of edges the filter deletes)", logy=False, ylim=(0, 1.02)))
    written.append(plot_per_k(
        rows, os.path.join(out, "arrangement_sizes.png"), "arrangement_sizes",
        "Arrangement sizes: edges before the filter, edges kept after it", None,
        "edges (log scale)", logy=True,
        panels=[("arrangement (a): umbra / penumbra",
                 [("edges_a", "-", "edges_a (before the filter)"),
                  ("kept_a", "--", "kept_a (after the filter)")]),
                ("arrangement (b): penumbra / full light",
                 [("edges_b", "-", "edges_b (before the filter)"),
                  ("kept_b", "--", "kept_b (after the filter)")])]))
    return written


# ---------------------------------------------------------------------------------------------
# Figures of the skeleton benchmark.


def plot_skeleton_time(rows, path):
    rows = [r for r in rows if r.get("_time_column")]
    ser, groups = series(rows, SKELETON_GROUP_FIELDS)
    colours = k_colours(r["k"] for r in rows)
    fig, ax = new_figure("skeleton_time", "Topological visibility skeleton: time per run",
                         describe(rows))
    cols = sorted({r["_time_column"] for r in rows})
    for label, gi, k, krows in ser:
        marker = MARKERS[gi % len(MARKERS)]
        style = "-" if gi == 0 else "--"
        pts = OrderedDict()
        for r in krows:
            v = _num(r[r["_time_column"]])
            if math.isfinite(v):
                pts.setdefault(r["p"], []).append(v)
        ps = list(pts)
        ax.plot(ps, [sum(pts[p]) / len(pts[p]) for p in ps], linestyle=style, marker=marker,
                markersize=5 if len(ps) == 1 else 3.5, color=colours[k], linewidth=1.6,
                label=label)
    ax.set_yscale("log")
    ax.set_ylabel("%s: total wall-clock time (s, log scale)" % "/".join(cols))
    setup_p_axis(ax, [r["p"] for r in rows])
    ax.legend(fontsize=8.5, loc="upper left")
    return save(fig, path)


# ---------------------------------------------------------------------------------------------


def keep_commits(rows, commits):
    """Only the rows whose commit starts with one of the given prefixes (all rows when None).
    Raises InputError when a prefix matches no row."""
    if not commits:
        return rows
    kept = {}
    for kind, rs in rows.items():
        kept[kind] = [r for r in rs if any(str(r.get("commit", "")).startswith(c) for c in commits)]
    for c in commits:
        if not any(str(r.get("commit", "")).startswith(c) for rs in rows.values() for r in rs):
            present = sorted({str(r.get("commit", "")) for rs in rows.values() for r in rs})
            raise InputError("no rows of commit %s (the inputs have: %s)" % (c, ", ".join(present)))
    return kept


def plot_all(paths, out, commits=None):
    """Read the inputs and write every figure they allow into out; returns the paths written.
    With commits (a list of prefixes), only the rows of those commits are drawn.
    Raises InputError on bad input."""
    rows = keep_commits(read_inputs(paths), commits)
    if not rows["shadows"] and not rows["skeleton"]:
        raise InputError("no shadows_bench or skeleton_bench table (with rows) in "
                         + ", ".join(paths))
    os.makedirs(out, exist_ok=True)
    written = []
    if rows["shadows"]:
        written += plot_shadows(rows["shadows"], out)
    if rows["skeleton"]:
        if any(r.get("_time_column") for r in rows["skeleton"]):
            written.append(plot_skeleton_time(rows["skeleton"],
                                              os.path.join(out, "skeleton_time.png")))
        else:
            log("skeleton tables have no %s column: skeleton_time.png not drawn"
                % " or ".join(SKELETON_TIME_COLUMNS))
    return written


def main(argv=None):
    ap = argparse.ArgumentParser(
        prog="plot_benchmarks.py",
        description="Draw PNG figures from penumbra's benchmark CSVs (bench/shadows_bench, "
                    "bench/skeleton_bench), given as CSV files or Markdown files with CSV blocks.")
    ap.add_argument("inputs", nargs="+", metavar="CSV", help="CSV or Markdown (.md) files")
    ap.add_argument("--out", required=True, metavar="DIR", help="directory for the PNGs")
    ap.add_argument("--commits", metavar="C1,C2", default=None,
                    help="draw only the rows of these commits (comma-separated prefixes)")
    args = ap.parse_args(argv)
    commits = [c.strip() for c in args.commits.split(",") if c.strip()] if args.commits else None
    try:
        written = plot_all(args.inputs, args.out, commits)
    except InputError as e:
        print("plot_benchmarks.py: error: %s" % e, file=sys.stderr)
        return 2
    except OSError as e:
        print("plot_benchmarks.py: error: %s" % e, file=sys.stderr)
        return 2
    for w in written:
        print("wrote %s" % w)
    return 0


if __name__ == "__main__":
    sys.exit(main())
