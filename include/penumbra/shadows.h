// penumbra/shadows.h -- the exact umbra, penumbra and fully lit regions of the plane (steps 2, 3).
//
// Concept (docs/method.md sections 5-7): for each light L, arrangement (a) holds the traces of the
// arcs that can bound the umbra of L (type 1 with L last, type 3 ending on L) and arrangement (b)
// those that can bound its penumbra (type 2 tangent to L, L behind). Each face of (a) is labelled
// umbra / not umbra and each face of (b) full / not full by the exact classifier at one rational
// point; edges with the same label on both sides are dropped (the exact crossing filter and loop
// test). The kept edges of (a) and (b) form the per-light map, labelled umbra / penumbra / full;
// the kept edges of every light form the combined map "*" (umbra: no light seen at all, full:
// every light fully seen).
//
// Invariants of a result: for each layer (a light, or "*"), the regions tile the window, every
// face of a layer is one connected region of one label, and every boundary edge separates two
// different labels. Exact: the maps are exact CGAL arrangements (arrangements.h), the labels come
// from the exact classifier (view.h); only polylines (GeoJSON rings, drawings) are approximations,
// within `tolerance` of the exact curves.
#pragma once

#include "penumbra/arrangements.h"
#include "penumbra/discontinuity.h"
#include "penumbra/error.h"
#include "penumbra/scene.h"
#include "penumbra/skeleton.h"
#include "penumbra/view.h"
#include "penumbra/window.h"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace penumbra {

struct Shadow_options {
  std::optional<Window> window;  // default: default_window()
  double tolerance = 0;          // polyline tolerance in plane units; 0: 1/2000 of the window's diagonal
  int light_rank = -1;           // a light's rank (a position in Scene::light_indices()), -1 for every light
  // Keep the unfiltered (a) and (b) edges as polylines, and compute the side marks of every
  // trace (Trace::lit_side: two exact local views per trace, which costs seconds on large scenes).
  bool keep_arrangement_curves = false;
  // Self-check (0: off): the labels of verify_grid^2 points of the window (one per cell of a grid)
  // located in each layer's map must equal the classifier's. A mismatch means a boundary is
  // missing, which general position excludes; compute_shadows then throws Inconsistent_shadows.
  // Scenes whose completeness rests on the check (the skeleton skipped or resolved degenerate
  // configurations or emitted candidate curves, objects rest on the plane or touch) also get the
  // per-face check (detail::verify_faces): up to 3 exact points inside each face beside each
  // halfedge of its boundary (near both of its ends and its middle), at most 6 per edge of the
  // map, each compared with the classifier; it catches a missing boundary that cuts a corner or
  // a side of a face between the grid's points. Generic scenes: the grid only.
  int verify_grid = 40;
  // Called with a short description at the start of each phase (the CLI shows it on a terminal).
  std::function<void(const std::string&)> progress;
};

// The exact map disagrees with the classifier somewhere (a degenerate input the skeleton does not
// handle, or a bug): the message gives the point and both labels. A not_supported Error;
// inconsistency_message turns it into the message users see (what the skeleton skipped, the
// scene's first defect of general position).
class Inconsistent_shadows : public Error {
 public:
  explicit Inconsistent_shadows(const std::string& what) : Error(Error_kind::not_supported, what) {}
};

struct Shadow_region {
  Label kind = Label::full;  // umbra, penumbra or full
  std::vector<Polygon_rings> polygons;
};

struct Shadow_boundary_curve {
  bool conic = false;
  int lit_side = 0;  // Trace::lit_side of its trace (+1: more light where the polynomial is > 0)
  std::array<Rational, 6> coefficients;  // r, s, t, u, v, w of the supporting curve
  std::array<Exact_coordinate, 2> source, target;
  Polyline_2 polyline;
};

// A lower-dimensional region of a layer: the points and the curve pieces whose own label (the
// classifier's, on them) is `kind` while the faces around them carry another label (a point or a
// segment of umbra inside a penumbra face, an edge footprint of a resting object). Computed only
// for degenerate scenes (compute_shadows); docs/shadows.md "Lower-dimensional regions".
// Exact: points are rational vertices of the layer's arrangement of every trace; curves are its
// edges with exact end points, like boundary curves; each was labelled at one exact rational point
// (the label is constant along an edge: src/shadows.cpp, lower_dimensional_stage).
struct Shadow_lower_dimensional {
  Label kind = Label::umbra;  // umbra, penumbra, full or penumbra_full
  std::vector<std::pair<Rational, Rational>> points;
  std::vector<Shadow_boundary_curve> curves;
};

struct Arrangement_counts {
  std::size_t traces = 0;                           // trace curves inserted
  std::size_t vertices = 0, edges = 0, faces = 0;   // before the filter
  std::size_t kept_edges = 0;                       // edges that bound differently labelled faces
  // The paper's gain3 = (e - f) / e: e the edges of the arrangement, f the edges the crossing
  // filter keeps (0 for an empty arrangement).
  double gain3() const { return edges ? double(edges - kept_edges) / double(edges) : 0.0; }
};

struct Shadow_layer {
  std::string light;  // a light's name, or "*"
  std::vector<Shadow_region> regions;                        // umbra, penumbra, full (possibly empty)
  std::vector<Shadow_boundary_curve> umbra_penumbra, penumbra_full, umbra_full;
  // Per light only: arrangements (a) and (b); the map of the layer (kept edges) for every layer.
  Arrangement_counts a, b, map;
  std::size_t arcs_a = 0, arcs_b = 0;                         // skeleton arcs behind the traces
  // Traces selected for (a) and (b) before trim_by_light_vertices (Arrangement_counts::traces:
  // the pieces left after it, which the arrangements are built from).
  std::size_t traces_before_trim_a = 0, traces_before_trim_b = 0;
  // Unfiltered edges (keep_arrangement_curves), with their side marks.
  struct Marked_curve {
    Polyline_2 polyline;
    std::array<double, 6> conic{};
    int lit_side = 0;
  };
  std::vector<Marked_curve> curves_a, curves_b;
  // Degenerate scenes only (empty otherwise): one entry per kind that has points or curves, in
  // the order umbra, penumbra, full, penumbra_full.
  std::vector<Shadow_lower_dimensional> lower_dimensional;
  // Vertices that would have been classified for lower_dimensional but are algebraic (the
  // classifier reads rational points only): not examined (a documented limitation).
  std::size_t lower_dimensional_algebraic_skipped = 0;
};

struct Shadow_result {
  Window window;
  double tolerance = 0;
  std::vector<Shadow_layer> layers;  // the lights in scene order, then "*"
  std::size_t skeleton_arcs = 0, skeleton_nodes = 0;
  // Whether the skeleton was the full one (Skeleton_scope::full): only then do its arc counts
  // give the paper's gain2 (arcs of the skeleton vs arcs used by step 2).
  bool skeleton_full = true;
  std::vector<std::pair<std::string, double>> timings;  // seconds per phase
  // The exact map of each layer (same order as `layers`): faces labelled with Label values
  // (umbra 0, penumbra 1, full 2), for exact point queries (Plane_arrangement::labels_at).
  std::vector<Plane_arrangement> maps;
  // Warnings for the user (not in result.json): shadows_of_scene (pipeline.h) adds the one about
  // degenerate configurations the skeleton skipped.
  std::vector<std::string> warnings;
  // With Pipeline_options::discontinuity_mesh: the discontinuity mesh of each light (discontinuity.h).
  std::vector<Discontinuity_mesh> discontinuity_meshes;

  // gain3 of arrangement (a) or (b) over every light of the result: (sum of edges - sum of kept
  // edges) / sum of edges (the benchmarks' gain3_a, gain3_b; one light: its Arrangement_counts::gain3).
  double gain3_a() const;
  double gain3_b() const;
};

// A window containing the orthogonal projection of every object that is not a light (of every
// light too when there is no other object; of a resting light's footprint), and every bounded part
// of a region that is not fully lit, with a margin of 10 % on each side, rounded outward to
// multiples of 1/64. A light's own position is not framed: a sun-like light far away would shrink
// the shadows to a dot. `notes`, when given, receives a sentence for each light lying (partly)
// outside the window and each light whose not-fully-lit region is unbounded (the window then
// shows the part near the objects).
Window default_window(const View_classifier& classifier, std::vector<std::string>* notes = nullptr);

// Steps 2 and 3 on a computed skeleton, as named stages (src/shadows.cpp; docs/architecture.md):
// traces, trim, side marks, arrangements (a) and (b), crossing filter, map, verify, combine; the
// seconds of each land in Shadow_result::timings under the same names as always ("traces",
// "trim", "side_marks", "arrangement_a", "filter_a", "arrangement_b", "filter_b", "map",
// "verify", "output", "combined", and "lower_dimensional" for degenerate scenes, whose layers then
// carry Shadow_layer::lower_dimensional). Options are taken as given: shadows_of_scene (pipeline.h)
// validates them for every caller. Throws penumbra::Error: not_supported for a degenerate input
// the arrangements cannot represent (the message names it) and Inconsistent_shadows when a
// boundary is missing (the self-check, grid or per-face, fails, or a face's sample point lies on a penumbra/full
// boundary the arrangement lacks); bad_input for an empty window or a light out of range;
// internal for an inconsistency of penumbra itself.
Shadow_result compute_shadows(const Scene& scene, const Skeleton& skeleton, const View_classifier& classifier,
                              const Shadow_options& options);

namespace detail {
// The two parts of the self-check (stage "verify" of compute_shadows), exposed for the tests.
// verify_on_grid: the labels of `map` at an n x n grid of the window (one point per cell, offsets
// with prime denominators) against `truth`; throws Inconsistent_shadows at the first mismatch
// (points on an edge of the map, or that truth puts on a penumbra/full boundary, are skipped).
void verify_on_grid(const Plane_arrangement& map, const Window& w, int n, const std::string& layer,
                    const std::function<Label(const Rational&, const Rational&)>& truth);
// verify_faces: the per-face check: each of map.face_probes() (arrangements.h: exact rational
// points proved to lie in their face, near the vertices and the middles of its boundary edges;
// at most 6 per edge of the map) must have its face's label under `truth` (penumbra/full points
// are skipped); throws Inconsistent_shadows ("the per-face self-check: ...") at the first
// mismatch, in the probes' order; `truth` is called on every core (it must be thread-safe, as
// View_classifier is). Returns the number of points checked.
std::size_t verify_faces(const Plane_arrangement& map, const std::string& layer,
                         const std::function<Label(const Rational&, const Rational&)>& truth);
}  // namespace detail

// The message for an Inconsistent_shadows `e` that compute_shadows threw on `scene` with
// `skeleton`: its text, then what causes it: the configurations the skeleton skipped as
// degenerate and the scene's defects of general position (first one of each, and how many).
std::string inconsistency_message(const Scene& scene, const Skeleton& skeleton, const Inconsistent_shadows& e);

// result.json (docs/shadows.md), with the exact curve data (coefficients, algebraic end points)
// of every boundary (src/shadows_json.cpp). Pictures of a result: shadows_drawing.h.
std::string shadows_to_json(const Shadow_result& result);

}  // namespace penumbra
