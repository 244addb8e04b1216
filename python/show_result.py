#!/usr/bin/env python3
"""Draw one layer of penumbra's result.json (docs/shadows.md) with matplotlib.

usage: show_result.py RESULT.json [--layer NAME] [--out OUT.png] [--curves-only]

Draws the umbra, penumbra and full-light regions of the layer (default "*", the combined one)
from their GeoJSON MultiPolygons (holes included), the boundary polylines on top (umbra/penumbra
in orange, penumbra/full light in dark blue, umbra/full light in crimson), with the window as the
axis limits, equal aspect, a legend and the counts of regions and curves in the title.
--curves-only draws the boundaries alone.

On stdout: the layer's polygons, holes and area of each kind (shoelace formula on the polylines,
holes subtracted), their sum against the window's area, the boundary curve counts, and the file
written. Default OUT: RESULT with the suffix .png (RESULT_LAYER.png for a layer other than "*").

Exit status: 0 on success, 2 on bad input (missing file, not JSON, not a result, unknown layer).
"""

import argparse
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

try:  # as penumbra.show_result (the installed package), or as a script beside figure_io.py
    from .figure_io import save_png  # noqa: E402
except ImportError:
    from figure_io import save_png  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import PathPatch, Patch, Rectangle  # noqa: E402
from matplotlib.path import Path  # noqa: E402

DPI = 150
# Layout in inches: the plot is AXES_WIDTH wide (its height follows the window's aspect, within
# AXES_HEIGHT_RANGE), with fixed margins and the legend on the right. See figure_size().
AXES_WIDTH = 6.6
AXES_HEIGHT_RANGE = (2.4, 9.0)
MARGIN_LEFT, MARGIN_RIGHT, MARGIN_BOTTOM, MARGIN_TOP = 0.8, 3.6, 0.7, 0.7

KINDS = ["umbra", "penumbra", "full"]
KIND_COLOURS = {"umbra": (32, 32, 48), "penumbra": (128, 128, 150), "full": (250, 245, 220)}
KIND_LABELS = {"umbra": "umbra", "penumbra": "penumbra", "full": "full light"}
BOUNDARY_KINDS = ["umbra-penumbra", "penumbra-full", "umbra-full"]
BOUNDARY_COLOURS = {"umbra-penumbra": "darkorange", "penumbra-full": "darkblue",
                    "umbra-full": "crimson"}
BOUNDARY_LABELS = {"umbra-penumbra": "umbra / penumbra boundary",
                   "penumbra-full": "penumbra / full-light boundary",
                   "umbra-full": "umbra / full-light boundary"}


class ResultError(Exception):
    """Bad input: the message names the file and the problem."""


def rgb(c):
    return tuple(v / 255.0 for v in c)


# ---------------------------------------------------------------------------------------------
# Reading and checking.


def _point(p, where):
    if (not isinstance(p, (list, tuple)) or len(p) < 2
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in p[:2])):
        raise ResultError("%s: not a point [x, y]: %.60r" % (where, p))
    return float(p[0]), float(p[1])


def _ring(ring, where):
    if not isinstance(ring, list):
        raise ResultError("%s: not a ring (list of points)" % where)
    pts = [_point(p, "%s[%d]" % (where, i)) for i, p in enumerate(ring)]
    if len(pts) > 1 and pts[0] == pts[-1]:
        pts = pts[:-1]  # GeoJSON rings are closed: the first point repeated
    if len(pts) < 3:
        raise ResultError("%s: ring with fewer than 3 distinct points" % where)
    return pts


def polygons_of(geometry, where):
    """The polygons of a GeoJSON Polygon or MultiPolygon: [[outer ring, hole, ...], ...], each
    ring a list of (x, y) without the closing point."""
    if not isinstance(geometry, dict) or geometry.get("type") not in ("Polygon", "MultiPolygon"):
        raise ResultError("%s: not a GeoJSON Polygon or MultiPolygon" % where)
    coords = geometry.get("coordinates")
    if not isinstance(coords, list):
        raise ResultError("%s.coordinates: not a list" % where)
    if geometry["type"] == "Polygon":
        coords = [coords]
    out = []
    for i, poly in enumerate(coords):
        w = "%s.coordinates[%d]" % (where, i)
        if not isinstance(poly, list) or not poly:
            raise ResultError("%s: not a polygon (list of rings)" % w)
        out.append([_ring(r, "%s[%d]" % (w, j)) for j, r in enumerate(poly)])
    return out


def load_result(path):
    """Read and check result.json; returns the parsed dict. Raises ResultError."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except FileNotFoundError:
        raise ResultError("%s: no such file" % path)
    except (OSError, UnicodeDecodeError) as e:
        raise ResultError("%s: cannot read: %s" % (path, e))
    try:
        r = json.loads(text)
    except json.JSONDecodeError as e:
        raise ResultError("%s: not JSON: %s" % (path, e))
    if not isinstance(r, dict) or not isinstance(r.get("regions"), list):
        raise ResultError("%s: not a penumbra result (no \"regions\" list; see docs/shadows.md)"
                          % path)
    if r.get("format") not in (None, "penumbra-shadows-1"):
        print("show_result.py: warning: %s: format %r, expected \"penumbra-shadows-1\""
              % (path, r.get("format")), file=sys.stderr)
    w = r.get("window")
    if (not isinstance(w, list) or len(w) != 4
            or not all(isinstance(v, (int, float)) for v in w) or w[0] >= w[2] or w[1] >= w[3]):
        raise ResultError("%s: \"window\" is not [x0, y0, x1, y1] with x0 < x1, y0 < y1" % path)
    for i, g in enumerate(r["regions"]):
        where = "%s: regions[%d]" % (path, i)
        if not isinstance(g, dict) or not isinstance(g.get("light"), str):
            raise ResultError("%s: no \"light\" name" % where)
        if g.get("kind") not in KINDS:
            raise ResultError("%s: kind %r is not one of %s" % (where, g.get("kind"),
                                                                 ", ".join(KINDS)))
        polygons_of(g.get("geometry"), where + ".geometry")
    b = r.get("boundaries", [])
    if not isinstance(b, list):
        raise ResultError("%s: \"boundaries\" is not a list" % path)
    for i, entry in enumerate(b):
        where = "%s: boundaries[%d]" % (path, i)
        if not isinstance(entry, dict) or not isinstance(entry.get("light"), str):
            raise ResultError("%s: no \"light\" name" % where)
        if not isinstance(entry.get("curves", []), list):
            raise ResultError("%s: \"curves\" is not a list" % where)
        for j, c in enumerate(entry.get("curves", [])):
            pl = c.get("polyline") if isinstance(c, dict) else None
            if not isinstance(pl, list) or len(pl) < 2:
                raise ResultError("%s.curves[%d]: no \"polyline\" of 2 points or more"
                                  % (where, j))
            for k, p in enumerate(pl):
                _point(p, "%s.curves[%d].polyline[%d]" % (where, j, k))
    return r


def layers(result):
    """Layer names in file order (lights in scene order, then "*")."""
    names = []
    for e in result.get("regions", []) + result.get("boundaries", []):
        if e["light"] not in names:
            names.append(e["light"])
    return names


def check_layer(result, layer, path="result"):
    names = layers(result)
    if layer not in names:
        raise ResultError("%s: unknown layer %r (layers: %s)"
                          % (path, layer, ", ".join(repr(n) for n in names) or "none"))


def layer_polygons(result, layer):
    """{kind: [polygon, ...]} of one layer, every kind present (possibly empty)."""
    out = {k: [] for k in KINDS}
    for g in result["regions"]:
        if g["light"] == layer:
            out[g["kind"]] += polygons_of(g["geometry"], "region")
    return out


def layer_curves(result, layer):
    """{boundary kind: [polyline, ...]} of one layer (polylines as lists of (x, y))."""
    out = {}
    for e in result.get("boundaries", []):
        if e["light"] == layer:
            out.setdefault(e.get("kind", "?"), []).extend(
                [_point(p, "polyline") for p in c["polyline"]] for c in e.get("curves", []))
    return out


# ---------------------------------------------------------------------------------------------
# Areas.


def ring_signed_area(ring):
    """Shoelace formula: positive for a counter-clockwise ring (closing point optional)."""
    s = 0.0
    n = len(ring)
    for i in range(n):
        x0, y0 = ring[i]
        x1, y1 = ring[(i + 1) % n]
        s += x0 * y1 - x1 * y0
    return s / 2.0


def polygon_area(polygon):
    """Area of [outer, hole, ...]: |outer| minus the |holes| (whatever their orientation)."""
    return abs(ring_signed_area(polygon[0])) - sum(abs(ring_signed_area(h)) for h in polygon[1:])


def region_areas(result, layer):
    """{kind: area} of one layer."""
    return {k: sum(polygon_area(p) for p in polys)
            for k, polys in layer_polygons(result, layer).items()}


# ---------------------------------------------------------------------------------------------
# Drawing.


def polygons_path(polygons):
    """One compound Path of polygons with holes: outer rings counter-clockwise, holes clockwise
    (reoriented if needed, so that the nonzero fill rule leaves the holes empty)."""
    verts, codes = [], []
    for poly in polygons:
        for i, ring in enumerate(poly):
            ccw = ring_signed_area(ring) > 0
            if (i == 0) != ccw:
                ring = ring[::-1]
            verts += ring + [ring[0]]
            codes += [Path.MOVETO] + [Path.LINETO] * (len(ring) - 1) + [Path.CLOSEPOLY]
    return Path(verts, codes)


def summary(result, layer):
    polys = layer_polygons(result, layer)
    curves = layer_curves(result, layer)
    regions = ", ".join("%d %s" % (len(polys[k]), k) for k in KINDS)
    bounds = ", ".join("%d %s" % (len(curves.get(k, [])), k) for k in BOUNDARY_KINDS
                       if k in curves or k != "umbra-full")
    return polys, curves, "regions (polygons): %s;  boundary curves: %s" % (regions, bounds)


def figure_size(window):
    """(width, height) in inches of the figure for a window [x0, y0, x1, y1]; the height is a
    multiple of 0.2 in, so the PNG is exactly (width * DPI) x (height * DPI) pixels."""
    x0, y0, x1, y1 = window
    h = min(max(AXES_WIDTH * (y1 - y0) / (x1 - x0), AXES_HEIGHT_RANGE[0]), AXES_HEIGHT_RANGE[1])
    h = round(h / 0.2) * 0.2
    return (MARGIN_LEFT + AXES_WIDTH + MARGIN_RIGHT, MARGIN_BOTTOM + h + MARGIN_TOP)


def png_size(window):
    """(width, height) in pixels of the PNG draw() writes for this window."""
    w, h = figure_size(window)
    return int(round(w * DPI)), int(round(h * DPI))


def draw(result, layer, out, curves_only=False, title_name="result.json"):
    """Draw one layer into out (PNG, through a temporary file and a rename)."""
    check_layer(result, layer, title_name)
    polys, curves, stats = summary(result, layer)
    x0, y0, x1, y1 = result["window"]
    fw, fh = figure_size(result["window"])
    fig, ax = plt.subplots(figsize=(fw, fh), dpi=DPI)
    handles = []
    if not curves_only:
        for z, kind in enumerate(["full", "penumbra", "umbra"]):
            if polys[kind]:
                c = rgb(KIND_COLOURS[kind])
                ax.add_patch(PathPatch(polygons_path(polys[kind]), facecolor=c, edgecolor=c,
                                       linewidth=0.3, zorder=1 + z))
        handles += [Patch(facecolor=rgb(KIND_COLOURS[k]), edgecolor="0.4", linewidth=0.5,
                          label="%s (%d polygon%s)" % (KIND_LABELS[k], len(polys[k]),
                                                      "" if len(polys[k]) == 1 else "s"))
                    for k in KINDS]
    for kind in BOUNDARY_KINDS + sorted(set(curves) - set(BOUNDARY_KINDS)):
        if kind not in curves:
            continue
        colour = BOUNDARY_COLOURS.get(kind, "magenta")
        for pl in curves[kind]:
            ax.plot([p[0] for p in pl], [p[1] for p in pl], color=colour, linewidth=1.4,
                    solid_capstyle="round", zorder=10)
        n = len(curves[kind])
        handles.append(Line2D([], [], color=colour, linewidth=2,
                              label="%s (%d curve%s)" % (BOUNDARY_LABELS.get(kind, kind), n,
                                                        "" if n == 1 else "s")))
    ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, edgecolor="0.3",
                           linewidth=0.8, zorder=11))
    handles.append(Line2D([], [], color="0.3", linewidth=0.8, label="window"))
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x (plane units)")
    ax.set_ylabel("y (plane units)")
    layer_name = "combined layer \"*\"" if layer == "*" else "layer \"%s\"" % layer
    ax.set_title("%s: %s%s\n%s" % (title_name, layer_name,
                                   " (boundaries only)" if curves_only else "", stats),
                 fontsize=10)
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=9,
              borderaxespad=0)
    fig.subplots_adjust(left=MARGIN_LEFT / fw, right=1 - MARGIN_RIGHT / fw,
                        bottom=MARGIN_BOTTOM / fh, top=1 - MARGIN_TOP / fh)
    return save_png(fig, out, DPI)


def report(result, layer, title_name="result.json"):
    """The text printed on stdout: polygons, holes and area per kind, curve counts."""
    check_layer(result, layer, title_name)
    polys = layer_polygons(result, layer)
    areas = region_areas(result, layer)
    curves = layer_curves(result, layer)
    x0, y0, x1, y1 = result["window"]
    window_area = (x1 - x0) * (y1 - y0)
    lines = ["%s: layer %r (layers: %s)" % (title_name, layer,
                                             ", ".join(repr(n) for n in layers(result)))]
    for k in KINDS:
        holes = sum(len(p) - 1 for p in polys[k])
        lines.append("  %-9s %d polygon(s), %d hole(s), area = %.12g"
                     % (k + ":", len(polys[k]), holes, areas[k]))
    total = sum(areas.values())
    lines.append("  sum of areas = %.12g, window area = %.12g (relative difference %.2g)"
                 % (total, window_area, abs(total - window_area) / window_area))
    lines.append("  boundary curves: " + ", ".join(
        "%s %d" % (k, len(v)) for k, v in curves.items()) if curves else "  boundary curves: none")
    return "\n".join(lines)


def default_out(path, layer):
    stem = os.path.splitext(path)[0]
    if layer == "*":
        return stem + ".png"
    return "%s_%s.png" % (stem, re.sub(r"[^A-Za-z0-9_.-]", "_", layer))


def main(argv=None):
    ap = argparse.ArgumentParser(
        prog="show_result.py",
        description="Draw one layer of penumbra's result.json (regions and boundary curves) "
                    "and print the area of each kind.")
    ap.add_argument("result", metavar="RESULT.json")
    ap.add_argument("--layer", default="*", metavar="NAME",
                    help="a light's name, or \"*\" for the combined layer (default)")
    ap.add_argument("--out", metavar="OUT.png",
                    help="PNG to write (default: RESULT with .png, RESULT_LAYER.png for a light)")
    ap.add_argument("--curves-only", action="store_true",
                    help="draw the boundary curves only, not the regions")
    ap.add_argument("--title", metavar="TEXT",
                    help="name shown in the title and report (default: RESULT's file name)")
    args = ap.parse_args(argv)
    try:
        result = load_result(args.result)
        check_layer(result, args.layer, args.result)
        out = args.out or default_out(args.result, args.layer)
        name = args.title or os.path.basename(args.result)
        text = report(result, args.layer, name)
        draw(result, args.layer, out, args.curves_only, name)
    except ResultError as e:
        print("show_result.py: error: %s" % e, file=sys.stderr)
        return 2
    except OSError as e:
        print("show_result.py: error: %s" % e, file=sys.stderr)
        return 2
    print(text)
    print("wrote %s" % out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
