// penumbra/skeleton.h -- the topological visibility skeleton of a scene (nodes, arcs, adjacency).
//
// Concept (docs/method.md section 4; docs/skeleton.md says exactly what is counted): features come from
// distinct objects, lines are tangent to their objects, and the contacts of a node or an arc lie on
// one maximal free segment (the closed segment spanning the contacts meets no object except at
// the contacts).
//   nodes  vv   a line through two vertices;
//          vee  through a vertex and two edges;
//          eeee through four edges (two lines at most per quadruple: root 0 and 1);
//   arcs   ev   lines through a vertex v and a point of an edge e, plane(v, e) supporting both
//               objects (limiting bitangents);
//          eee  lines tangent to three objects along edges (tritangents). Where the tangency on
//               one object passes from an edge to the next edge of the same face (the line then
//               lies in that face's plane), nothing changes topologically: the arc goes on and
//               records the chain of edges. Those joints are not nodes.
// Invariants: nodes and arcs are in canonical order (sorted by descriptor), so a skeleton does
// not depend on the algorithm's threads; arc ends are indices into `nodes` (-1: none); every arc's
// relevance for step 2 follows relevance_of below.
// Exact: vv and vee lines are rational; eeee lines have coordinates in Q(sqrt(disc)); every
// tangency, range and freeness decision is an exact sign. Each arc carries a rational sample
// line strictly inside it. Only the `approx` fields and the timings are doubles.
// Indices: an "object" is an index into Scene::objects; a light's "rank" is its position in
// Scene::light_indices() (names say which: light_object, light_rank).
#pragma once

#include "penumbra/features.h"
#include "penumbra/germs.h"
#include "penumbra/kernel.h"
#include "penumbra/scene.h"

#include <array>
#include <string>
#include <vector>

namespace penumbra {

enum class Node_kind { vv, vee, eeee };
enum class Arc_kind { ev, eee };

const char* node_kind_name(Node_kind k);  // "vv", "vee", "eeee"
const char* arc_kind_name(Arc_kind k);    // "ev", "eee"

struct Skeleton_node {
  Node_kind kind = Node_kind::vv;
  std::vector<Feature> features;  // sorted (Feature::operator<); one per object
  int root = 0;                   // eeee: 0 or 1, the smaller or larger parameter on the first edge
  // vv and vee: the exact rational supporting line; eeee: point + t * direction with coordinates
  // a + b sqrt(disc), given as two rational parts each.
  Oriented_line line;
  Rational disc = 0;                                   // eeee only
  std::array<Rational, 3> point_a, point_b, dir_a, dir_b;  // eeee only
  std::array<double, 3> approx_point{}, approx_direction{};  // for drawing
  std::vector<Feature> order;  // the contacts in order along `direction`
};

// An exact number a + b sqrt(d) (b = 0 for a rational).
struct Quadratic_number {
  Rational a = 0, b = 0, d = 0;
  double approx() const;
};

// One stretch of an eee arc between joints: the family of transversals of three edge lines,
// parametrised by t on the first edge (in feature order: point e0 + t (e1 - e0)), from t_from to
// t_to in the arc's direction (from end 0 to end 1).
struct Eee_piece {
  std::array<Feature, 3> edges;
  Quadratic_number t_from, t_to;
};

struct Skeleton_arc {
  Arc_kind kind = Arc_kind::ev;
  // ev: {vertex feature, edge feature}; eee: the three edges at the sample line, sorted.
  std::vector<Feature> features;
  // eee: for each of the three objects (in the order of `features`), the chain of its edges along
  // the arc, from end 0 to end 1 (one edge when the arc has no joint).
  std::vector<std::vector<int>> chains;
  std::array<int, 2> ends{{-1, -1}};  // node indices (-1: a closed arc without nodes)
  // The exact extent of the arc, for its trace on the plane (step 2):
  // ev: the lines through the vertex and e0 + tau (e1 - e0) for tau from tau[0] (end 0) to tau[1]
  // (end 1), e0 -> e1 the edge's vertices v0 -> v1; eee: its pieces in order from end 0 to end 1.
  std::array<Rational, 2> tau{{Rational(0), Rational(0)}};
  std::vector<Eee_piece> pieces;
  Oriented_line sample;               // a rational line strictly inside the arc
  std::vector<Feature> sample_order;  // contacts of the sample line in order along its direction

  // Germ of the sample ray for each orientation: [0] along sample.direction, [1] reversed.
  // germ_known is false when the sample configuration is degenerate for the germ predicates.
  bool germ_known = false;
  Germ germ[2] = {Germ::ev1, Germ::ev1};

  // The orientation leaving the receiving plane (z increasing): 0 or 1 as above, -1 when the
  // sample line is parallel to the plane (no trace). Relevance for the shadow steps, read on the
  // sample ray in that orientation:
  int up = -1;
  bool tangent_to_light = false;  // some contact is a light
  bool light_last = false;        // the farthest contact is a light
  bool ends_on_light = false;     // past the farthest contact the ray first enters a light
                                  // (shadows scope: computed for type 3 arcs only, else false)
  // relevance_of(germ type of `up`, light_last, ends_on_light) below: arrangement (a) or (b).
  bool relevant_a = false, relevant_b = false;
  // The light the arc is relevant for, as an object index (Scene::objects), -1 when neither.
  int light_object = -1;
};

// The relevance rule of step 2 (docs/method.md section 5), written once: which arrangement the
// ray of an arc read in one orientation belongs to, from its germ's type (1..4), whether its
// farthest contact is a light, and whether past the farthest contact it first enters a light.
//   (a) type 1 with a light last (the light is that contact), or type 3 ending on a light (the
//       light is the object the ray enters);
//   (b) type 2 with a light last (ev-3 / ev-4 with the light behind the occluder);
//   neither otherwise (type 4 never).
// The skeleton (relevant_a, relevant_b, light_object) and the traces (which arrangement gets an
// arc; for type 3 with "may end on a light" for ends_on_light) both read it here.
enum class Relevant_light { none, last_contact, ray_end };
struct Arc_relevance {
  bool a = false, b = false;
  Relevant_light light = Relevant_light::none;  // where the light is along the ray
};
Arc_relevance relevance_of(int type, bool light_last, bool ends_on_light);

struct Skeleton_stats {
  std::size_t vv = 0, vee = 0, eeee = 0, ev = 0, eee = 0;
  std::size_t germ[8] = {0, 0, 0, 0, 0, 0, 0, 0};  // arcs by germ of the orientation leaving the plane
  std::size_t type[5] = {0, 0, 0, 0, 0};           // arcs by type (index 1..4) of that orientation
  std::size_t relevant_a = 0, relevant_b = 0;      // arcs used by arrangement (a) / (b) of step 2
  std::size_t no_trace = 0;                        // arcs parallel to the plane
  // The paper's gain2 = (d - c) / d: d arcs (ev + eee), c of them used by (a) or (b); 0 without arcs.
  double gain2() const;
};

// Node count of the classical visibility skeleton (Durand, Drettakis, Puech 1997), as defined in
// docs/skeleton.md: every tangent free VV, VEE, EEEE line (features on distinct objects, no
// topological condition) and the face nodes FvE, FEE, FF.
struct Classical_counts {
  bool computed = false;
  std::size_t vv = 0, vee = 0, eeee = 0;  // VV includes the vv lines without ev arcs
  std::size_t fve = 0;                    // in a face plane, through a vertex of that face and an edge elsewhere
  std::size_t fee = 0;                    // in a face plane, through two edges of two other objects
  std::size_t ff = 0;                     // the line common to two face planes of distinct objects
  std::size_t degenerate = 0;             // candidates skipped as non-generic
  std::size_t total() const { return vv + vee + eeee + fve + fee + ff; }
};

// What compute_skeleton computes.
//   full     every node and arc (the skeleton of docs/method.md section 4; what gain1 and gain2 count);
//   shadows  the arcs step 2 can use, and the nodes that end them: arcs with a light feature,
//            and type 3 (eee-W) arcs of three occluders whose lines may, past the farthest
//            contact, reach a light's bounding box. Families of three occluders that are certainly
//            neither (exact germ at one line per stretch; interval proof that no half-line reaches
//            a light) are not walked: an arc that continues through a joint into such a family
//            ends there (that part of it cannot bound a shadow). Every arc it returns is an arc of
//            the full skeleton with the same features, germs and relevance; tests compare the two.
enum class Skeleton_scope { full, shadows };

// A candidate curve emitted for a degenerate configuration (docs/skeleton.md, "Degenerate
// configurations"): an exact segment of the receiving plane that may carry a boundary of the
// shadows of `light_objects`, which goes to their arrangements (a) and (b) as it is (the exact
// labels remove what is not a boundary). Emitted only where an exact predicate is 0, so a
// generic scene has none.
//   ev_plane  (rule ev-plane-through-vertex): a vertex v of object V and an edge e of object E
//             whose plane H supports both objects and contains a further vertex of V or E. The
//             lines of H through a point of V ∩ H and a point of E ∩ H (a face, edge or vertex of
//             each) trace the segment of H ∩ Π between the traces of the extreme lines through
//             pairs of vertices of V ∩ H and E ∩ H; when some such line is parallel to Π (the
//             height ranges of V ∩ H and E ∩ H overlap) the whole line H ∩ Π (`unbounded`),
//             clipped by the window when the traces are made. Also emitted by the occluder-only
//             rules window-plane (two parallel
//             edges of two occluders in a plane supporting both: a slot between them) and
//             contact-fan-window (a contact vertex of an occluder and another occluder's edge
//             whose plane supports that one but not the vertex's object alone: the gap beside
//             touching objects), one candidate per light, cut to the traces of the lines from
//             the light's section of H through both objects' parts in H; docs/skeleton.md,
//             "Degenerate configurations".
// Exact: the plane, the line and the extent are rationals from the scene's coordinates.
struct Candidate_curve {
  std::string kind = "ev_plane";
  std::vector<Feature> features;    // the configuration that emitted it ({v, e}); several can emit one
  std::array<int, 2> objects{{-1, -1}};  // V and E as object indices, sorted
  // H: plane[0] x + plane[1] y + plane[2] z = plane[3], scaled so that its first non-zero
  // coefficient is 1 (equal planes have equal coefficients).
  std::array<Rational, 4> plane;
  // Its trace on Π: point + s direction for s in [s0, s1] (direction = (-plane[1], plane[0])),
  // or every s when `unbounded`.
  std::array<Rational, 2> point, direction;
  Rational s0 = 0, s1 = 0;
  bool unbounded = false;
  std::vector<int> light_objects;   // the lights (object indices) whose (a) and (b) get it
};

struct Skeleton {
  Skeleton_scope scope = Skeleton_scope::full;
  Classical_counts classical;  // filled when Skeleton_options::classical is set
  std::size_t vv_lines = 0;    // tangent free vv lines, including those no arc reaches
  std::vector<Skeleton_node> nodes;
  std::vector<Skeleton_arc> arcs;
  // Degenerate configurations, by name; the description ends with how each was resolved
  // ("resolved: ..."), or says that it was skipped.
  std::vector<Degeneracy> degeneracies;
  // The candidate curves of the resolved ones, sorted by (objects, plane), one per distinct
  // (objects, plane) (the smallest `features` among the configurations that emitted it).
  std::vector<Candidate_curve> candidates;
  std::vector<std::pair<std::string, double>> timings;  // seconds per phase of the computation
  Skeleton_stats stats() const;
};

// Germs (both orientations) and light relevance of every arc, from its sample line (exact).
// Both algorithms below call it; configurations the germ predicates reject are recorded as
// degeneracies.
// In the shadows scope, the exact ray cast past the farthest contact (ends_on_light) is done only
// for arcs whose upward germ is type 3, the only ones whose relevance depends on it.
void annotate_arcs(const Scene& scene, Skeleton& skeleton, Skeleton_scope scope = Skeleton_scope::full);

// Reference algorithm: every feature tuple, exact. For tiny scenes only (test oracle).
Skeleton brute_force_skeleton(const Scene& scene);

struct Skeleton_options {
  int threads = 0;         // 0: all hardware threads. The result does not depend on it.
  bool classical = false;  // also count the nodes of the classical skeleton (Skeleton::classical)
  Skeleton_scope scope = Skeleton_scope::full;
  // Shadows scope only: the arcs for this light alone (its rank: a position in
  // Scene::light_indices(); the other lights count as occluders), or -1 for every light.
  int light_rank = -1;
};

// Product algorithm: vv by enumeration of silhouette vertices, vee from the silhouettes seen from
// each vertex, ev families per (vertex, silhouette edge) with a supporting plane, eee families and
// eeee nodes by walking from the vee nodes along the tritangent families (through joints and
// eeee nodes). Bounding-sphere culling everywhere; exact decisions. Nodes and arcs are sorted
// by descriptor, so the output is the same for any thread count.
Skeleton compute_skeleton(const Scene& scene, const Skeleton_options& options = {});

// The skeleton as JSON (docs/skeleton.md): exact numbers as strings, doubles for drawing.
// stats_only: the same "scene", "stats" and "degeneracies", with "stats_only": true instead of
// the nodes, arcs and candidates (a sweep at p = 128 needs the counts, not 100s of MB of lines).
std::string skeleton_to_json(const Scene& scene, const Skeleton& skeleton, bool stats_only = false);

// Canonical text of a node / arc (kind and features), equal for equal combinatorial objects:
// used to compare skeletons computed in different ways, independently of order.
std::string node_descriptor(const Scene& scene, const Skeleton_node& n);
std::string arc_descriptor(const Scene& scene, const Skeleton& s, const Skeleton_arc& a);

}  // namespace penumbra
