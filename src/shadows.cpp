// compute_shadows (shadows.h): steps 2 and 3 as named stages, each a function below, called in
// this order by compute_shadows at the end of the file (docs/architecture.md):
//
//   traces        traces_stage        the skeleton's arcs as plane curves, split by light (traces.h)
//   trim          trim_stage          per light: split into (a) and (b), cut by the light's vertices
//   side marks    side_marks_stage    (--curves only) which side of each trace is lit
//   arrangements  arrangement_stage   the exact arrangements (a) and (b) of the traces (arrangements.h)
//   filter        crossing_filter     the one crossing filter: label faces, drop same-label edges
//   map           map_stage           the light's map: kept edges of (a) and (b), filtered again
//   verify        verify_stage        the self-check of a map against the classifier on a grid,
//                                     and (degenerate scenes) beside the boundary of every face
//   output        output_stage        regions and boundary curves of a layer, as polylines
//   combine       combine_stage       the combined map "*" of every light's map
//   lower dim.    lower_dimensional_stage  (degenerate scenes only) points and curve pieces whose
//                                     own label differs from their faces' (result.json
//                                     "lower_dimensional"), after "output" of each layer
//
// Each stage's seconds are recorded by a detail::Phase_timer under the names result.json's
// "seconds" has always used ("traces", "trim", "side_marks", "arrangement_a", "filter_a",
// "arrangement_b", "filter_b", "map", "verify", "output", "combined"; "lower_dimensional" only for
// degenerate scenes), in the order they first run.
// result.json: src/shadows_json.cpp; pictures: src/shadows_drawing.cpp.
#include "penumbra/shadows.h"

#include "penumbra/error.h"
#include "penumbra/half_planes.h"
#include "penumbra/traces.h"

#include "parallel.h"
#include "phase_timer.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

namespace penumbra {


namespace {

constexpr int kUmbra = static_cast<int>(Label::umbra);
constexpr int kPenumbra = static_cast<int>(Label::penumbra);
constexpr int kFull = static_cast<int>(Label::full);

// floor(x d) / d - 1 / d (ceil(x d) / d + 1 / d): a multiple of 1 / d one step beyond x, exactly
// (integer division of x d's numerator by its denominator: no double, at any magnitude).
Rational floor_to(const Rational& x, int denominator) {
  const Rational y = x * denominator;
  CGAL::Gmpz q;
  mpz_fdiv_q(q.mpz(), y.numerator().mpz(), y.denominator().mpz());
  return Rational(q - 1, CGAL::Gmpz(denominator));
}
Rational ceil_to(const Rational& x, int denominator) {
  const Rational y = x * denominator;
  CGAL::Gmpz q;
  mpz_cdiv_q(q.mpz(), y.numerator().mpz(), y.denominator().mpz());
  return Rational(q + 1, CGAL::Gmpz(denominator));
}

std::string point_text(const Rational& x, const Rational& y) {
  std::ostringstream os;
  os << "(" << CGAL::to_double(x) << ", " << CGAL::to_double(y) << ")";
  return os.str();
}

// A face sample must not lie on a boundary the arrangement lacks: the boundary is missing, as
// when the self-check fails (a degenerate input the skeleton does not handle, or a bug), so it
// is reported the same way, as Inconsistent_shadows.
int checked(Label l, const Rational& x, const Rational& y, const char* what) {
  if (l == Label::penumbra_full)
    throw Inconsistent_shadows(std::string("shadows: the sample point ") + point_text(x, y) + " of a face of " + what +
                               " lies on a penumbra/full-light boundary that is not in the arrangement");
  return static_cast<int>(l);
}

Arrangement_counts counts(const Plane_arrangement& arr, std::size_t traces) {
  const Arrangement_stats s = arr.stats();
  Arrangement_counts c;
  c.traces = traces;
  c.vertices = s.vertices;
  c.edges = arr.edge_count();  // the curves' edges: the window's sides are not part of the arrangement
  c.faces = s.faces;
  return c;
}

std::vector<Shadow_layer::Marked_curve> edge_polylines(const Plane_arrangement& arr, double tol) {
  std::vector<Shadow_layer::Marked_curve> out;
  for (const Boundary_edge& e : arr.edges(tol, false)) {
    Shadow_layer::Marked_curve m;
    m.polyline = e.polyline;
    const Curve_info& c = arr.curves().at(e.curve);
    m.conic = conic_doubles(c.conic);  // scaled by a power of two: finite for any coefficients
    m.lit_side = c.lit_side;
    out.push_back(std::move(m));
  }
  return out;
}

// Side marks from the exact local view (the germ made visible): at the trace q0 of an arc's
// sample line, from q0 +- delta grad F(q0), the part of the light near the ray's direction is
// compared (View_classifier::local_visibility); the side that sees more of it is the lit side.
// An arc with a feature on the plane (a vertex of a resting object, or an edge of its footprint)
// gives no side mark: on one side of its trace lies the footprint, where every local view is
// hidden whatever the light does, so the two views compare the footprint rule, not the arc's germ
// (the footprint's outline is a candidate curve; the mark stays unknown unless another arc gives it).
bool arc_touches_plane(const Scene& scene, const Skeleton_arc& a) {
  for (const Feature& f : a.features) {
    const Polytope& P = scene.objects[f.object].shape;
    if (f.is_vertex ? P.vertices[f.index].z() == 0
                    : P.vertices[P.edges[f.index].v0].z() == 0 && P.vertices[P.edges[f.index].v1].z() == 0)
      return true;
  }
  return false;
}

void mark_sides(const Scene& scene, const Skeleton& sk, const View_classifier& vc, int li, std::vector<Trace>& traces,
                const Rational& delta) {
  using L = View_classifier::Local;
  const Rational r(1, 1000);
  const bool resting = !scene.resting.empty();
  const auto mark = [&](Trace& tr) {
    for (int ai : tr.arcs) {
      const Skeleton_arc& a = sk.arcs[ai];
      if (a.up < 0) continue;
      if (resting && arc_touches_plane(scene, a)) continue;
      const Vector_3 D = a.up == 0 ? a.sample.direction : -a.sample.direction;
      const Point_3& P = a.sample.point;
      const Point_3 q0 = P - (P.z() / D.z()) * D;
      const auto& c = tr.conic;
      if (conic_value(c, q0.x(), q0.y()) != 0) continue;  // another piece of the arc's chain
      Rational gx = 2 * c[0] * q0.x() + c[2] * q0.y() + c[3], gy = 2 * c[1] * q0.y() + c[2] * q0.x() + c[4];
      const Rational m = CGAL::max(CGAL::abs(gx), CGAL::abs(gy));
      if (m == 0) continue;
      gx /= m;
      gy /= m;
      const L plus = vc.local_visibility(li, q0.x() + delta * gx, q0.y() + delta * gy, D, r);
      const L minus = vc.local_visibility(li, q0.x() - delta * gx, q0.y() - delta * gy, D, r);
      if (plus == minus) continue;
      tr.lit_side = static_cast<int>(plus) > static_cast<int>(minus) ? 1 : -1;
      return;
    }
  };
  // The classifier is thread-safe and each trace is written by one call: all cores.
  detail::parallel_for(traces.size(), [&](std::size_t i) { mark(traces[i]); });
}

// A face labelling: the label of the face containing the rational point (x, y).
using Face_label = std::function<int(const Rational&, const Rational&)>;

// What every stage reads: the inputs, the window and tolerance, progress reporting.
struct Stage_context {
  const Scene& scene;
  const Skeleton& sk;
  const View_classifier& vc;
  const Shadow_options& opt;
  const Window& w;
  double tol = 0, diag = 0;
  void say(const std::string& what) const {
    if (opt.progress) opt.progress(what);
  }
};

// The traces of one light, split between arrangements (a) and (b).
struct Light_traces {
  std::vector<Trace> a, b;
};

// Stage "traces": the traces of every light at once (one pass over the skeleton's arcs,
// traces_on_plane), then split by light position. Relies on: the skeleton was computed for
// the same scene (and light, when opt.light_rank >= 0).
std::vector<std::vector<Trace>> traces_stage(const Stage_context& c, std::size_t lights) {
  std::vector<std::vector<Trace>> by_light(lights);
  for (Trace& t : traces_on_plane(c.scene, c.sk, c.opt.light_rank, &c.w)) by_light.at(t.light_rank).push_back(std::move(t));
  return by_light;
}

// Stage "trim": the light's traces split into (a) and (b) (Trace::arrangement), the arc counts
// of the layer, then what the light's vertices, as point lights, prove cannot be on a boundary
// is cut away first (trim_by_light_vertices).
Light_traces trim_stage(const Stage_context& c, std::vector<Trace>& traces, Shadow_layer& layer) {
  Light_traces t;
  for (Trace& tr : traces) (tr.arrangement == Trace_arrangement::a ? t.a : t.b).push_back(std::move(tr));
  for (const Trace& tr : t.a) layer.arcs_a += tr.arcs.size();
  for (const Trace& tr : t.b) layer.arcs_b += tr.arcs.size();
  layer.traces_before_trim_a = t.a.size();
  layer.traces_before_trim_b = t.b.size();
  t.a = trim_by_light_vertices(c.scene, t.a);
  t.b = trim_by_light_vertices(c.scene, t.b);
  return t;
}

// Stage "side marks" (keep_arrangement_curves only): Trace::lit_side of every trace of the light,
// from two exact local views at 1e-9 of the window's diagonal on either side.
void side_marks_stage(const Stage_context& c, int li, const std::string& name, Light_traces& t) {
  c.say("light " + name + ": side marks of " + std::to_string(t.a.size() + t.b.size()) + " traces");
  const Rational delta = simplest_rational(Rational(c.diag) / Rational(2000000000), Rational(c.diag) / Rational(1000000000));
  mark_sides(c.scene, c.sk, c.vc, li, t.a, delta);
  mark_sides(c.scene, c.sk, c.vc, li, t.b, delta);
}

// Stage "arrangement": the exact arrangement of `traces` inside the window, with its counts
// (Arrangement_counts::kept_edges is set by the filter).
Plane_arrangement arrangement_stage(const Stage_context& c, const std::vector<Trace>& traces, Arrangement_counts& n) {
  Plane_arrangement arr(c.w);
  arr.insert_traces(traces);
  n = counts(arr, traces.size());
  return arr;
}

// THE CROSSING FILTER (docs/method.md section 7: the exact counterpart of the paper's crossing
// filter and loop test), used for arrangements (a) and (b), for each light's map and for the
// combined map.
//
// Contract. Input: an arrangement of the window whose edges are candidate boundaries, and a
// labelling `label` that is constant on each connected region of the plane the candidates do
// not cross (a function of the exact classifier: for (a) umbra / not umbra, for (b) full / not
// full, for a map the light's label, for "*" the combined label).
//   - Each face inside the window gets label(x, y) at ONE rational point strictly inside it
//     (Plane_arrangement::label_faces); the labelling may throw (e.g. `checked`: a sample on a
//     penumbra/full boundary the arrangement lacks is an internal error).
//   - It MUST drop every edge with the same label on both sides (an edge inside one region,
//     or a trace piece that does not separate anything: the paper's loop test), and every
//     edge left dangling inside a face by those removals goes with it.
//   - It MUST keep every edge whose two faces carry different labels: those are exactly the
//     boundaries between regions; it never adds, moves or re-splits an edge, and it may only
//     join two kept edges of one curve at a vertex of degree 2 (same curve data).
//   - Window sides are never edges of the result (edge_count() excludes them).
// Output: the filtered arrangement, whose faces are each one connected region of one label and
// whose edges each separate two different labels. `unfiltered` (when not null) receives the
// edges before the filter as polylines with their side marks (for pictures). Returns the number
// of edges kept.
std::size_t crossing_filter(Plane_arrangement& arr, const Face_label& label, double tol,
                            std::vector<Shadow_layer::Marked_curve>* unfiltered) {
  arr.label_faces(label);
  if (unfiltered) *unfiltered = edge_polylines(arr, tol);
  arr.remove_unlabelled_edges();
  return arr.edge_count();
}

// A kept (or lower-dimensional) edge of `map` as an output curve: its supporting curve, side
// mark, exact end points and polyline.
Shadow_boundary_curve output_curve(const Plane_arrangement& map, const Boundary_edge& e) {
  Shadow_boundary_curve c;
  const Curve_info& info = map.curves().at(e.curve);
  c.conic = !info.linear;
  c.lit_side = info.lit_side;
  c.coefficients = info.conic;
  c.source = e.source;
  c.target = e.target;
  c.polyline = e.polyline;
  return c;
}

// Stage "output": the regions (faces by label) and boundary curves (kept edges by the labels on
// their two sides) of a filtered map, as polylines within `tol`. Relies on the filter's contract:
// every kept edge separates two different labels among umbra, penumbra, full.
void output_stage(Shadow_layer& layer, const Plane_arrangement& map, double tol) {
  Shadow_region regions[3];
  for (int k = 0; k < 3; ++k) regions[k].kind = static_cast<Label>(k);
  for (auto& [label, rings] : map.faces(tol)) {
    if (label < 0 || label > 2) throw Error(Error_kind::internal, "shadows: bad face label");
    regions[label].polygons.push_back(std::move(rings));
  }
  for (auto& r : regions) layer.regions.push_back(std::move(r));
  for (const Boundary_edge& e : map.edges(tol)) {
    Shadow_boundary_curve c = output_curve(map, e);
    const int lo = std::min(e.label_left, e.label_right), hi = std::max(e.label_left, e.label_right);
    if (lo == kUmbra && hi == kPenumbra) layer.umbra_penumbra.push_back(std::move(c));
    else if (lo == kPenumbra && hi == kFull) layer.penumbra_full.push_back(std::move(c));
    else if (lo == kUmbra && hi == kFull) layer.umbra_full.push_back(std::move(c));
    else throw Error(Error_kind::internal, "shadows: a kept edge between equal labels");
  }
}

}  // namespace

namespace detail {

// Locates a grid of the window in `map` (one point per cell, see below) and compares with `truth`.
// Stage "verify" (verify_grid > 0): the map's labels at a grid of points must equal the
// classifier's; a mismatch throws Inconsistent_shadows (a boundary is missing).
void verify_on_grid(const Plane_arrangement& map, const Window& w, int n, const std::string& layer,
                    const std::function<Label(const Rational&, const Rational&)>& truth) {
  if (n <= 0) return;
  std::vector<std::pair<Rational, Rational>> pts;
  const Rational dx = (w.x1 - w.x0) / n, dy = (w.y1 - w.y0) / n;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      // Offsets with large prime denominators keep the points off the scene's rational lines;
      // each column shares its x and each row its y, so that the point location reuses its
      // analyses of the query lines against the curves (half the cost of a jittered grid).
      const Rational fx = Rational(1, 2) + Rational((i * 7919) % 997, 2 * 997 + 1) - Rational(1, 4);
      const Rational fy = Rational(1, 2) + Rational((j * 7907) % 991, 2 * 991 + 1) - Rational(1, 4);
      pts.emplace_back(w.x0 + (i + fx) * dx, w.y0 + (j + fy) * dy);
    }
  const std::vector<int> got = map.labels_at(pts);
  for (std::size_t k = 0; k < pts.size(); ++k) {
    if (got[k] < 0) continue;  // on an edge
    const Label want = truth(pts[k].first, pts[k].second);
    if (want == Label::penumbra_full) continue;
    if (static_cast<int>(want) != got[k])
      throw Inconsistent_shadows("shadows: the exact map of light " + layer + " says " +
                                 label_name(static_cast<Label>(got[k])) + " at " + point_text(pts[k].first, pts[k].second) +
                                 " but the classifier says " + label_name(want) +
                                 ": a boundary is missing (is the scene in general position? see `penumbra check`)");
  }
}

// The per-face self-check: Plane_arrangement::face_probes (at most 3 points per halfedge of a face
// inside the window, each proved to lie in its face, near a vertex of the face or beside the
// middle of one of its edges) classified by `truth` on every core (the classifier is
// thread-safe; the arrangement is only read before), then compared in the probes' order, so the
// first mismatch reported does not depend on the scheduling. Points the classifier puts on a
// penumbra/full boundary are skipped, as on the grid.
std::size_t verify_faces(const Plane_arrangement& map, const std::string& layer,
                         const std::function<Label(const Rational&, const Rational&)>& truth) {
  const std::vector<Plane_arrangement::Face_probe> probes = map.face_probes();
  std::vector<Label> want(probes.size(), Label::penumbra_full);
  parallel_for(probes.size(), [&](std::size_t i) { want[i] = truth(probes[i].x, probes[i].y); });
  for (std::size_t k = 0; k < probes.size(); ++k) {
    if (want[k] == Label::penumbra_full || static_cast<int>(want[k]) == probes[k].label) continue;
    throw Inconsistent_shadows("shadows: the per-face self-check: the exact map of light " + layer + " says " +
                               label_name(static_cast<Label>(probes[k].label)) + " at " +
                               point_text(probes[k].x, probes[k].y) + " (near a boundary of its face) but the classifier says " +
                               label_name(want[k]) +
                               ": a boundary is missing (is the scene in general position? see `penumbra check`)");
  }
  return probes.size();
}

}  // namespace detail

namespace {

// Stage "verify" (verify_grid > 0): the grid (detail::verify_on_grid), then, when `per_face`
// (scenes whose completeness rests on the self-check: compute_shadows' `degenerate`), the
// per-face check (detail::verify_faces). Generic scenes: the grid only, as always.
void verify_stage(const Plane_arrangement& map, const Window& w, int n, bool per_face, const std::string& layer,
                  const std::function<Label(const Rational&, const Rational&)>& truth) {
  if (n <= 0) return;
  detail::verify_on_grid(map, w, n, layer, truth);
  if (per_face) detail::verify_faces(map, layer, truth);
}


// Stage "map": the light's map, the kept edges of (a) and (b) in one arrangement, filtered
// again with the light's exact labels (umbra, penumbra, full).
// Degenerate scenes: the light's candidate curves (`candidates`, trimmed) are inserted too, so
// that no face sample lies on one (a lower-dimensional region, such as a point or a segment of
// umbra, lies on candidate curves; a sample there would give its face that region's label); the
// filter then removes them wherever both sides agree, like any edge. Empty for generic scenes.
Plane_arrangement map_stage(const Stage_context& c, int li, const Plane_arrangement& arr_a, const Plane_arrangement& arr_b,
                            const std::vector<Trace>& candidates, Shadow_layer& layer) {
  Plane_arrangement map(c.w);
  map.insert_edges_of(arr_a);
  map.insert_edges_of(arr_b);
  if (!candidates.empty()) map.insert_traces(candidates);
  layer.map = counts(map, 0);
  layer.map.kept_edges = crossing_filter(
      map, [&](const Rational& x, const Rational& y) { return checked(c.vc.classify_light(li, x, y), x, y, "the light's map"); },
      c.tol, nullptr);
  return map;
}

// Stage "combine": the combined map "*", every light's map in one arrangement, filtered with
// the combined label (umbra where every light is in umbra, full where every light is full).
// With one light (or opt.light), the labels are that light's.
// Degenerate scenes: every light's candidate curves are inserted too, as in map_stage.
Plane_arrangement combine_stage(const Stage_context& c, const std::vector<Plane_arrangement>& maps, bool single,
                                const std::vector<Trace>& candidates, Shadow_layer& all) {
  c.say("the combined map");
  Plane_arrangement combined(c.w);
  for (const Plane_arrangement& m : maps) combined.insert_edges_of(m);
  if (!candidates.empty()) combined.insert_traces(candidates);
  all.map = counts(combined, 0);
  all.map.kept_edges = crossing_filter(
      combined,
      [&](const Rational& x, const Rational& y) {
        if (single) {
          const int li = c.opt.light_rank >= 0 ? c.opt.light_rank : 0;
          return checked(c.vc.classify_light(li, x, y), x, y, "the combined map");
        }
        return checked(c.vc.classify(x, y).combined, x, y, "the combined map");
      },
      c.tol, nullptr);
  return combined;
}

// The label a point of an edge carries when nothing lower-dimensional lies on it, from the
// labels of the edge's two faces (view.h's conventions): inside one face, that face's label; the
// umbra is closed, so a point between umbra and penumbra or full light is umbra; a point between
// penumbra and full light is penumbra_full.
int expected_on_edge(int left, int right) {
  if (left == right) return left;
  if (left == kUmbra || right == kUmbra) return kUmbra;
  return static_cast<int>(Label::penumbra_full);
}

// Stage "lower_dimensional" (degenerate scenes only: the skeleton emitted candidate curves or met
// degenerate configurations, or an object rests on the plane): the points and curve pieces of a
// layer whose own label differs from the one their faces imply (a point or a segment of umbra
// inside a penumbra face, the edge footprint of a resting object, ...), which the crossing
// filter deletes with the other same-label edges.
//
// They are read in an arrangement of their own, so that the layer's map and its regions and
// boundaries stay exactly as they were: every trimmed trace of the layer's light(s), those of
// (a) and of (b) before any filter, and the candidate curves (already among them). Its faces get
// the classifier's label `truth` at one rational point each (`checked`, as the maps do); then
// Plane_arrangement::lower_dimensional classifies one exact rational point strictly inside each
// edge and each rational vertex whose incident edges all have one label on both sides, and
// keeps those whose label is not expected_on_edge of their faces (vertices: not their faces'
// label nor that of a listed incident edge).
//
// Why one point per edge is the edge's label. Along a curve C, the label at q changes only where
// the view of the light from q changes combinatorially: where the line set through q and the
// light gains or loses a contact, i.e. where q is on the trace of a skeleton arc or candidate
// curve (or an end of one). This arrangement holds every such trace of the light, with its end
// points, except the stretches the trim removed; and the trim removes a stretch only on a proof
// that a whole neighbourhood of it has no umbra ((a): it sees a light vertex) or no full light
// ((b): it is strictly inside a hard shadow), so no change between umbra and not-umbra, resp.
// full and not-full, happens there. Hence the label is constant on each open edge between the
// arrangement's vertices, and no edge is split or merged here. This rests on the same
// completeness of the traces as the two-dimensional regions (the 40 x 40 self-check and the
// tests compare those with the classifier); it is not proved independently here: the tests
// classify several exact points of every listed piece (tests/lower_dimensional_test.cpp).
// Algebraic vertices are not classified (the classifier reads rational points): counted in
// Shadow_layer::lower_dimensional_algebraic_skipped, a documented limitation.
void lower_dimensional_stage(const Stage_context& c, const std::vector<const std::vector<Trace>*>& traces,
                             const std::function<Label(const Rational&, const Rational&)>& truth, const char* what,
                             Shadow_layer& layer) {
  c.say("layer " + layer.light + ": lower-dimensional regions");
  std::vector<Trace> all;
  for (const std::vector<Trace>* v : traces) all.insert(all.end(), v->begin(), v->end());
  Plane_arrangement arr(c.w);
  arr.insert_traces(all);
  arr.label_faces([&](const Rational& x, const Rational& y) { return checked(truth(x, y), x, y, what); });
  const Lower_dimensional_parts parts = arr.lower_dimensional(
      [&](const Rational& x, const Rational& y) { return static_cast<int>(truth(x, y)); }, expected_on_edge, c.tol);
  layer.lower_dimensional_algebraic_skipped = parts.algebraic_vertices_skipped;
  Shadow_lower_dimensional by_kind[4];
  for (int k = 0; k < 4; ++k) by_kind[k].kind = static_cast<Label>(k);
  for (std::size_t i = 0; i < parts.edges.size(); ++i) {
    const int l = parts.edge_labels[i];
    if (l < 0 || l > 3) throw Error(Error_kind::internal, "shadows: bad label of a lower-dimensional curve");
    by_kind[l].curves.push_back(output_curve(arr, parts.edges[i]));
  }
  for (std::size_t i = 0; i < parts.points.size(); ++i) {
    const int l = parts.point_labels[i];
    if (l < 0 || l > 3) throw Error(Error_kind::internal, "shadows: bad label of a lower-dimensional point");
    by_kind[l].points.push_back(parts.points[i]);
  }
  for (Shadow_lower_dimensional& d : by_kind)
    if (!d.points.empty() || !d.curves.empty()) layer.lower_dimensional.push_back(std::move(d));
}

// Whether compute_shadows looks for lower-dimensional regions: only when the scene is not generic
// (generic scenes have none, and their outputs stay byte for byte as they were).
bool may_have_lower_dimensional(const Scene& scene, const Skeleton& sk) {
  if (!sk.candidates.empty() || !sk.degeneracies.empty()) return true;
  for (const Scene_object& o : scene.objects)
    for (const Point_3& p : o.shape.vertices)
      if (p.z() == 0) return true;  // resting on the plane: footprints
  return false;
}

}  // namespace

Window default_window(const View_classifier& vc, std::vector<std::string>* notes) {
  const Scene& scene = vc.scene();
  // What the window frames: the occluders (objects that are not lights), the footprints of lights
  // resting on the plane and the bounded parts of the not-fully-lit regions. A light's own
  // position is not framed (a sun-like light far away would shrink the shadows to a dot); with no
  // occluder at all, the lights are.
  bool any_occluder = false;
  for (const Scene_object& o : scene.objects) any_occluder = any_occluder || !o.light;
  bool any = false;
  Rational x0, y0, x1, y1;
  const auto grow = [&](const Rational& x, const Rational& y) {
    if (!any) {
      x0 = x1 = x;
      y0 = y1 = y;
      any = true;
      return;
    }
    x0 = CGAL::min(x0, x);
    x1 = CGAL::max(x1, x);
    y0 = CGAL::min(y0, y);
    y1 = CGAL::max(y1, y);
  };
  for (const Scene_object& o : scene.objects)
    for (const Point_3& p : o.shape.vertices)
      if (!o.light || !any_occluder || p.z() == 0) grow(p.x(), p.y());
  if (!any) return Window{Rational(-1), Rational(-1), Rational(1), Rational(1)};
  // Bounded not-fully-lit regions: clip to a box far larger than the scene; a region reaching
  // the far box is unbounded there and only its other vertices count.
  const Rational size = CGAL::max(x1 - x0, y1 - y0) + 1;
  const Window far{x0 - 1000 * size, y0 - 1000 * size, x1 + 1000 * size, y1 + 1000 * size};
  // Each (light, occluder) pair on its own (exact clipping, on all cores), merged in order.
  const std::size_t nl = vc.lights().size(), no = scene.objects.size();
  std::vector<std::vector<std::pair<Rational, Rational>>> extra(nl * no);
  std::vector<char> unbounded(nl * no, 0);
  detail::parallel_for(nl * no, [&](std::size_t k) {
    const int li = static_cast<int>(k / no), o = static_cast<int>(k % no);
    if (o == vc.lights()[li]) return;
    bool never = false;
    const auto hp = vc.not_fully_lit_region(li, o, never);
    if (never) return;
    for (const auto& p : clip_to_half_planes(far, hp))
      if (p.x() != far.x0 && p.x() != far.x1 && p.y() != far.y0 && p.y() != far.y1) extra[k].emplace_back(p.x(), p.y());
      else unbounded[k] = 1;
  });
  for (const auto& pts : extra)
    for (const auto& [x, y] : pts) grow(x, y);
  const Rational margin = CGAL::max(x1 - x0, y1 - y0) / 10 + Rational(1, 64);
  const Window w{floor_to(x0 - margin, 64), floor_to(y0 - margin, 64), ceil_to(x1 + margin, 64), ceil_to(y1 + margin, 64)};
  if (notes) {
    const auto quoted = [&](int object) { return "'" + scene.objects[object].name + "'"; };
    for (std::size_t li = 0; li < nl; ++li) {
      const Scene_object& L = scene.objects[vc.lights()[li]];
      bool inside = true;
      for (const Point_3& p : L.shape.vertices) inside = inside && w.contains(p.x(), p.y());
      if (!inside)
        notes->push_back("the default window frames the occluders and their shadows: light " + quoted(vc.lights()[li]) +
                         " lies (partly) outside it (give --window to include it)");
      std::string open;
      int n_open = 0;
      for (std::size_t o = 0; o < no; ++o)
        if (unbounded[li * no + o]) {
          if (n_open < 3) open += (n_open ? ", " : "") + quoted(static_cast<int>(o));
          ++n_open;
        }
      if (n_open > 0)
        notes->push_back("the region not fully lit by light " + quoted(vc.lights()[li]) + " is unbounded behind " + open +
                         (n_open > 3 ? " and " + std::to_string(n_open - 3) + " more" : "") +
                         " (the light is not above them): the default window shows its part near the objects");
    }
  }
  return w;
}

std::string inconsistency_message(const Scene& scene, const Skeleton& sk, const Inconsistent_shadows& e) {
  std::string msg = scene.source + ": " + e.what();
  // Resolved configurations (docs/skeleton.md, "Degenerate configurations") end their description
  // with "; resolved: ..."; the skipped ones are the likely cause: the first of those is named.
  std::size_t resolved = 0;
  const Degeneracy* skipped = nullptr;
  for (const Degeneracy& d : sk.degeneracies) {
    if (d.description.find("; resolved: ") != std::string::npos) ++resolved;
    else if (!skipped) skipped = &d;
  }
  if (skipped)
    msg += "; the skeleton skipped " + std::to_string(sk.degeneracies.size() - resolved) + " degenerate configuration(s)" +
           (resolved ? " (and resolved " + std::to_string(resolved) + ")" : std::string()) + ", first: " + skipped->kind +
           ": " + skipped->description;
  else if (resolved)
    msg += "; the skeleton resolved " + std::to_string(resolved) + " degenerate configuration(s), first: " +
           sk.degeneracies[0].kind + ": " + sk.degeneracies[0].description;
  const auto defects = general_position_report(scene).defects;
  if (!defects.empty())
    msg += "; the scene is not in general position: " + defects[0].kind + ": " + defects[0].description +
           (defects.size() > 1 ? " (and " + std::to_string(defects.size() - 1) + " more)" : "");
  return msg;
}

Shadow_result compute_shadows(const Scene& scene, const Skeleton& sk, const View_classifier& vc, const Shadow_options& opt) {
  Shadow_result res;
  if (opt.window) res.window = *opt.window;
  else {
    std::vector<std::string> notes;
    res.window = default_window(vc, &notes);
    for (const std::string& n : notes) res.warnings.push_back(scene.source + ": note: " + n);
  }
  const Window& w = res.window;
  if (!(w.x0 < w.x1) || !(w.y0 < w.y1))
    throw Error(Error_kind::bad_input, "shadows: the window is empty (x0 < x1 and y0 < y1 are needed)");
  const double diag = std::hypot(CGAL::to_double(w.x1 - w.x0), CGAL::to_double(w.y1 - w.y0));
  // Doubles of the window (the tolerance, the side marks' offset, drawing) must be finite and
  // non-zero; shadows_of_scene's window limits keep far inside this.
  if (!std::isfinite(diag) || !(diag > 0) || !std::isfinite(CGAL::to_double(w.x0)) || !std::isfinite(CGAL::to_double(w.x1)) ||
      !std::isfinite(CGAL::to_double(w.y0)) || !std::isfinite(CGAL::to_double(w.y1)))
    throw Error(Error_kind::bad_input, "shadows: the window is beyond the range of double-precision numbers");
  res.tolerance = opt.tolerance > 0 ? opt.tolerance : diag / 2000;
  res.skeleton_arcs = sk.arcs.size();
  res.skeleton_nodes = sk.nodes.size();
  res.skeleton_full = sk.scope == Skeleton_scope::full;
  const Stage_context c{scene, sk, vc, opt, w, res.tolerance, diag};
  detail::Phase_timer timer;

  const std::vector<int> lights = scene.light_indices();
  if (opt.light_rank >= static_cast<int>(lights.size())) throw Error(Error_kind::bad_input, "shadows: no such light");
  std::vector<std::vector<Trace>> by_light = traces_stage(c, lights.size());
  timer.lap("traces");

  std::vector<Plane_arrangement> maps;
  std::vector<Trace> all_candidates;  // degenerate scenes: every light's trimmed candidate curves
  const bool lower_dim = may_have_lower_dimensional(scene, sk);
  // Scenes whose completeness rests on the self-check (skipped or resolved configurations,
  // candidates, resting or touching objects): the per-face check runs after the grid.
  const bool degenerate = lower_dim || !scene.contacts.empty();
  std::vector<Trace> all_traces;  // lower_dim: every light's trimmed traces, for "*"
  for (int li = 0; li < static_cast<int>(lights.size()); ++li) {
    if (opt.light_rank >= 0 && li != opt.light_rank) continue;
    Shadow_layer layer;
    layer.light = scene.objects[lights[li]].name;
    Light_traces t = trim_stage(c, by_light[li], layer);
    std::vector<Trace> candidates;
    if (!sk.candidates.empty())
      for (const std::vector<Trace>* v : {&t.a, &t.b})
        for (const Trace& tr : *v)
          if (tr.candidate) candidates.push_back(tr);
    timer.lap("trim");
    // A light resting on the plane has no bounded local view (View_classifier::local_visibility):
    // its curves keep lit_side 0 (unknown), as curves whose two local views agree.
    const bool light_rests = std::binary_search(scene.resting.begin(), scene.resting.end(), lights[li]);
    if (opt.keep_arrangement_curves && !light_rests) {
      side_marks_stage(c, li, layer.light, t);
      timer.lap("side_marks");
    }

    // (a): umbra / not umbra.
    c.say("light " + layer.light + ": arrangement (a) of " + std::to_string(t.a.size()) + " traces");
    Plane_arrangement arr_a = arrangement_stage(c, t.a, layer.a);
    timer.lap("arrangement_a");
    c.say("light " + layer.light + ": labelling the faces of (a)");
    layer.a.kept_edges = crossing_filter(
        arr_a, [&](const Rational& x, const Rational& y) { return vc.classify_light(li, x, y) == Label::umbra ? kUmbra : kPenumbra; },
        c.tol, opt.keep_arrangement_curves ? &layer.curves_a : nullptr);
    timer.lap("filter_a");

    // (b): full / not full.
    c.say("light " + layer.light + ": arrangement (b) of " + std::to_string(t.b.size()) + " traces");
    Plane_arrangement arr_b = arrangement_stage(c, t.b, layer.b);
    timer.lap("arrangement_b");
    layer.b.kept_edges = crossing_filter(
        arr_b,
        [&](const Rational& x, const Rational& y) {
          return checked(vc.classify_light(li, x, y), x, y, "arrangement (b)") == kFull ? kFull : kPenumbra;
        },
        c.tol, opt.keep_arrangement_curves ? &layer.curves_b : nullptr);
    timer.lap("filter_b");

    c.say("light " + layer.light + ": its map");
    Plane_arrangement map = map_stage(c, li, arr_a, arr_b, candidates, layer);
    for (Trace& tr : candidates) all_candidates.push_back(std::move(tr));
    timer.lap("map");
    verify_stage(map, w, opt.verify_grid, degenerate, layer.light,
                 [&](const Rational& x, const Rational& y) { return vc.classify_light(li, x, y); });
    timer.lap("verify");
    output_stage(layer, map, c.tol);
    timer.lap("output");
    if (lower_dim) {
      lower_dimensional_stage(c, {&t.a, &t.b}, [&](const Rational& x, const Rational& y) { return vc.classify_light(li, x, y); },
                              "the light's lower-dimensional arrangement", layer);
      for (const std::vector<Trace>* v : {&t.a, &t.b}) all_traces.insert(all_traces.end(), v->begin(), v->end());
      timer.lap("lower_dimensional");
    }
    res.layers.push_back(std::move(layer));
    maps.push_back(std::move(map));
  }

  Shadow_layer all;
  all.light = "*";
  const bool single = opt.light_rank >= 0 || lights.size() == 1;
  Plane_arrangement combined = combine_stage(c, maps, single, all_candidates, all);
  timer.lap("combined");
  if (single) {
    // One light: the combined map has the light's map's edges and labels, checked and drawn
    // already; its regions and boundaries are the light's.
    const Shadow_layer& only = res.layers.back();
    all.regions = only.regions;
    all.umbra_penumbra = only.umbra_penumbra;
    all.penumbra_full = only.penumbra_full;
    all.umbra_full = only.umbra_full;
    all.lower_dimensional = only.lower_dimensional;
    all.lower_dimensional_algebraic_skipped = only.lower_dimensional_algebraic_skipped;
  } else {
    verify_stage(combined, w, opt.verify_grid, degenerate, "*",
                 [&](const Rational& x, const Rational& y) { return vc.classify(x, y).combined; });
    timer.lap("verify");
    output_stage(all, combined, c.tol);
    timer.lap("output");
    if (lower_dim) {
      lower_dimensional_stage(c, {&all_traces}, [&](const Rational& x, const Rational& y) { return vc.classify(x, y).combined; },
                              "the combined lower-dimensional arrangement", all);
      timer.lap("lower_dimensional");
    }
  }
  res.layers.push_back(std::move(all));
  res.maps = std::move(maps);
  res.maps.push_back(std::move(combined));
  res.timings = timer.take();
  return res;
}

namespace {

double gain3_over_lights(const Shadow_result& r, Arrangement_counts Shadow_layer::*which) {
  std::size_t edges = 0, kept = 0;
  for (const Shadow_layer& L : r.layers) {
    if (L.light == "*") continue;
    edges += (L.*which).edges;
    kept += (L.*which).kept_edges;
  }
  return edges ? double(edges - kept) / double(edges) : 0.0;
}

}  // namespace

double Shadow_result::gain3_a() const { return gain3_over_lights(*this, &Shadow_layer::a); }
double Shadow_result::gain3_b() const { return gain3_over_lights(*this, &Shadow_layer::b); }

}  // namespace penumbra
