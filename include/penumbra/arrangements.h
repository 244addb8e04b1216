// penumbra/arrangements.h -- exact arrangements in the plane of trace curves, with labelled faces.
//
// Concept: a Plane_arrangement is the planar map cut out of a Window by a set of curves: the four
// window sides and the x-monotone pieces, inside the window, of traces (traces.h) or of the kept
// edges of other arrangements. Its faces inside the window are labelled by a caller-given exact
// point function (the classifier); `remove_unlabelled_edges` then deletes every edge whose two
// sides carry the same label. What remains are the boundaries between differently labelled
// regions, and each face is one connected region of one label (docs/method.md section 7: the exact
// counterpart of the crossing filter and of the loop test, one classifier point per face).
//
// Exact: CGAL's Arrangement_2 with our traits for parametrised arcs (src/arc_traits.h): every
// curve piece is part of a line or conic with a proper rational parametrisation of degree <= 2
// (the trace's), points have exact algebraic coordinates (rational, or a parameter that is a
// root of an integer polynomial), and every predicate is the exact sign of a univariate
// polynomial at such a root, filtered by interval arithmetic. (CGAL 5.5.1's Arr_conic_traits_2
// builds wrong data for rotated hyperbolic arcs; Arr_algebraic_segment_traits_2, used before, is
// exact but analyses each whole conic's topology, about 2.6 ms per conic.) Every input point of a
// curve piece is rational or a vertical tangency point of its conic; window crossings in
// Q(sqrt d) are rounded outward, which can only add edges that the labelling removes. Face sample
// points are rational and proved to lie in their face (the vertical segment from the face's edge
// to the point meets no other edge, an exact test of the edges whose boxes meet the segment's,
// found in a box index). Doubles appear only in polylines (drawing),
// in interval filters and in choosing candidate sample points.
//
// Not thread-safe: points cache refinements of their algebraic numbers. Use an arrangement and
// everything taken from it in one thread (parallelise around it, per scene or per process).
#pragma once

#include "penumbra/kernel.h"
#include "penumbra/window.h"

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace penumbra {

struct Trace;  // traces.h
class Plane_arrangement;
namespace detail {
struct Arrangement_test_access;  // src/arrangements_detail.h (tests only)
}

// The supporting curve of a set of edges: r x^2 + s y^2 + t xy + u x + v y + w = 0.
struct Curve_info {
  bool window_side = false;  // one of the window's four sides
  bool linear = true;
  std::array<Rational, 6> conic;
  int trace = -1;            // index of the trace it came from in the inserting call, -1 otherwise
  int lit_side = 0;          // Trace::lit_side of that trace
};

struct Arrangement_stats {
  std::size_t vertices = 0, edges = 0, faces = 0;  // faces inside the window (the bounded ones)
  std::size_t curves = 0;                           // x-monotone pieces inserted (window sides excluded)
};

// An algebraic number: the root of `polynomial` (integer coefficients, constant term first) in the
// isolating interval [lo, hi] (rationals as strings); `approx` is a double close to it.
struct Exact_coordinate {
  std::vector<std::string> polynomial;
  std::string lo, hi;
  double approx = 0;
};

using Polyline_2 = std::vector<std::array<double, 2>>;
using Ring_2 = Polyline_2;                     // closed implicitly
using Polygon_rings = std::vector<Ring_2>;     // outer ring counter-clockwise, then holes clockwise

struct Boundary_edge {
  int curve = -1;                 // index into Plane_arrangement::curves()
  int label_left = -1, label_right = -1;  // labels of the faces left / right of source -> target
  std::array<Exact_coordinate, 2> source, target;  // x, y
  Polyline_2 polyline;            // from source to target, within the tolerance of the exact curve
};

// The coefficients c divided, exactly, by one power of two that brings the largest magnitude
// into (1/2, 2), then rounded to doubles: the same curve (a positive scale does not change it or
// the signs of c), and no coefficient of a scene's curve, however many digits it has, overflows
// to infinity or turns a double computation into NaN (coefficients below about 2^-1074 of the
// largest become 0). Rounding commutes with powers of two: for coefficients within the range of
// doubles, the ratios of the results are those of plain to_double. For drawing only.
std::array<double, 6> conic_doubles(const std::array<Rational, 6>& c);

// The own labels of an arrangement's edges and vertices (Plane_arrangement::lower_dimensional):
// the edges and rational vertices whose label, read by the classifier ON them, is not the one
// their faces imply (a point or a segment of umbra inside a penumbra face, say).
struct Lower_dimensional_parts {
  std::vector<Boundary_edge> edges;  // exact end points and polylines, as edges() gives them
  std::vector<int> edge_labels;      // the label at a rational point strictly inside each edge
  std::vector<std::pair<Rational, Rational>> points;  // rational vertices
  std::vector<int> point_labels;
  // Vertices that would have been classified but are not rational (the classifier takes rational
  // points only): a documented limitation, counted.
  std::size_t algebraic_vertices_skipped = 0;
};

class Plane_arrangement {
 public:
  // Throws a bad-input Error for an empty window.
  explicit Plane_arrangement(const Window& window);
  ~Plane_arrangement();
  Plane_arrangement(Plane_arrangement&&) noexcept;
  Plane_arrangement& operator=(Plane_arrangement&&) noexcept;

  const Window& window() const;

  // Inserts the part of each trace inside the window (every piece is cut at its vertical
  // tangents, at its points at infinity and where it crosses the window). Throws a
  // not_supported Error (error.h) naming the trace for a degenerate trace it cannot represent.
  void insert_traces(const std::vector<Trace>& traces);
  // Inserts the edges of `other` that are not window sides (its boundaries after filtering).
  void insert_edges_of(const Plane_arrangement& other);

  Arrangement_stats stats() const;

  // Labels each face inside the window with label(x, y) (>= 0) at one rational point strictly
  // inside it; faces outside the window get -1. The point is found for every face, however thin:
  // cheap candidates first, then an exact construction (between an edge of the face and the
  // nearest edge above or below it on one vertical line).
  void label_faces(const std::function<int(const Rational&, const Rational&)>& label);
  // Deletes the edges whose two faces carry the same label, then joins the two edges at each
  // vertex of degree 2 that lie on one curve (with the same curve data); returns how many edges
  // were deleted.
  std::size_t remove_unlabelled_edges();

  // After label_faces, before any removal: the edges and vertices with a label of their own.
  //   - Every edge that is not a window side gets label(x, y) at one rational point strictly
  //     inside it (on a line: a rational x between its ends; on a conic: P(t) for a rational
  //     parameter t near a root of X - x W, certified exactly to lie on the edge's x-monotone
  //     piece, strictly between its ends); it is listed when that differs from
  //     expected(label of its left face, label of its right face).
  //   - Every vertex off the window's sides whose incident edges all have one label on both
  //     sides (the edges the filter deletes; the faces around it then share one label f) and
  //     that is rational gets label(x, y) at it; it is listed when that differs from f and from
  //     the label of every listed incident edge. An algebraic vertex is counted, not classified.
  // `label` may return any int (the caller's classes, e.g. Label values including penumbra_full).
  Lower_dimensional_parts lower_dimensional(const std::function<int(const Rational&, const Rational&)>& label,
                                            const std::function<int(int, int)>& expected, double tolerance) const;

  // Label of the face containing (x, y): -1 outside the window, -2 on an edge or a vertex.
  std::vector<int> labels_at(const std::vector<std::pair<Rational, Rational>>& points) const;

  // After label_faces: exact rational points just inside the faces inside the window, near their
  // boundaries, each with its face's label (the per-face self-check of compute_shadows, which
  // compares them with the classifier). For every halfedge of a face inside the window (its outer
  // boundary and its holes, window sides included), at three rational x inside the halfedge's
  // x-range (1/16, 1/2 and 15/16 of the way, plus a jitter with the prime denominator 1009, so
  // that no point falls on the scene's simple rational lines), the point at a small vertical
  // distance d from the curve, on the face's side: d = (x-extent / 1024) times 1/2 .. 1 (jittered),
  // divided by 8 until the vertical segment from the curve to the point is proved (exactly, as in
  // label_faces) to meet no other edge, at most 5 times; a probe that is still blocked is dropped.
  // The points near the ends sit in the corner of the face at each vertex, those at the middle
  // beside the edge. On a vertical halfedge the points are offset horizontally (y at 1/16, 1/2,
  // 15/16 of its y-range) and their face is found by point location. At most 3 points per
  // halfedge, so at most 6 per edge (window sides included); a face's label is its face data.
  struct Face_probe {
    Rational x, y;
    int label;
  };
  std::vector<Face_probe> face_probes() const;

  const std::vector<Curve_info>& curves() const;
  // Faces by label: for each face inside the window, its label and rings (polylines within
  // `tolerance`; an edge's polyline is shared by both faces, so the rings of all faces tile the window).
  std::vector<std::pair<int, Polygon_rings>> faces(double tolerance) const;
  // The edges that are not window sides; without `exact`, the end points' Exact_coordinate
  // fields are left empty (computing them costs more than the polylines).
  std::vector<Boundary_edge> edges(double tolerance, bool exact = true) const;
  std::size_t edge_count() const;  // edges that are not window sides
  // Boxes enclosing the edges that are not window sides (each edge's x-monotone curve: its end
  // points and the horizontal tangents of its curve within its x-range; interval bounds, so
  // conservative), with the index of a supporting curve in curves(): for spatial indexes over the
  // map (locate.h). Cheap: no exact coordinates, no polylines.
  struct Edge_box {
    double x0, x1, y0, y1;
    int curve;
  };
  std::vector<Edge_box> edge_boxes() const;

 private:
  friend struct detail::Arrangement_test_access;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace penumbra
