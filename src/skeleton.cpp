// skeleton.cpp -- the two skeleton algorithms end to end (compute_skeleton: the product
// algorithm; brute_force_skeleton: the reference), the scene data they share (exact and interval
// copies of every object, bounding spheres, the shadows scope) and the statistics. The phases
// themselves are members of Builder (skeleton_builder.h), one file per phase.
#include "penumbra/skeleton.h"

#include "penumbra/error.h"

#include "parallel.h"
#include "phase_timer.h"
#include "skeleton_builder.h"

#include <CGAL/FPU.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <thread>

namespace penumbra {

using detail::Builder;
using detail::Object_geometry;
using detail::V3;

const char* node_kind_name(Node_kind k) {
  switch (k) {
    case Node_kind::vv: return "vv";
    case Node_kind::vee: return "vee";
    case Node_kind::eeee: return "eeee";
  }
  return "?";
}

const char* arc_kind_name(Arc_kind k) { return k == Arc_kind::ev ? "ev" : "eee"; }

double Quadratic_number::approx() const {
  return to_double(a) + to_double(b) * std::sqrt(to_double(d));
}

Skeleton_stats Skeleton::stats() const {
  Skeleton_stats s;
  for (const auto& n : nodes) {
    if (n.kind == Node_kind::vv) ++s.vv;
    else if (n.kind == Node_kind::vee) ++s.vee;
    else ++s.eeee;
  }
  for (const auto& a : arcs) {
    if (a.kind == Arc_kind::ev) ++s.ev;
    else ++s.eee;
    if (a.up < 0) {
      ++s.no_trace;
    } else if (a.germ_known) {
      ++s.germ[static_cast<int>(a.germ[a.up])];
      ++s.type[germ_type(a.germ[a.up])];
    }
    if (a.relevant_a) ++s.relevant_a;
    if (a.relevant_b) ++s.relevant_b;
  }
  return s;
}

double Skeleton_stats::gain2() const {
  const std::size_t arcs = ev + eee;
  return arcs == 0 ? 0.0 : 1.0 - static_cast<double>(relevant_a + relevant_b) / arcs;
}

namespace detail {

std::vector<Object_geometry> object_geometry(const Scene& scene) {
  std::vector<Object_geometry> out(scene.objects.size());
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const Polytope& P = scene.objects[o].shape;
    Object_geometry& g = out[o];
    for (const Point_3& v : P.vertices) g.vertices.push_back(v3(v));
    g.vertex_faces.resize(P.vertices.size());
    for (int f = 0; f < static_cast<int>(P.faces.size()); ++f) {
      const Plane_3& pl = P.faces[f].plane;
      g.face_normals.push_back({pl.a(), pl.b(), pl.c()});
      g.halfspaces.push_back({{pl.a(), pl.b(), pl.c()}, pl.d()});
      for (int v : P.faces[f].vertices) g.vertex_faces[v].push_back(f);
    }
    if (P.flat) {
      const V3<Rational> n = g.face_normals[0];
      const auto& cyc = P.faces[0].vertices;
      for (std::size_t i = 0; i < cyc.size(); ++i) {
        const V3<Rational>& a = g.vertices[cyc[i]];
        const V3<Rational>& b = g.vertices[cyc[(i + 1) % cyc.size()]];
        const V3<Rational> w = cross(sub(b, a), n);  // outward for a counter-clockwise ring
        g.halfspaces.push_back({w, -dot(w, a)});
      }
    }
    for (const Edge& e : P.edges) g.edges.push_back({g.vertices[e.v0], sub(g.vertices[e.v1], g.vertices[e.v0])});
    for (const auto& v : g.vertices) g.ivertices.push_back(to_iv(v));
    for (const auto& e : g.edges) g.iedges.push_back({to_iv(e.first), to_iv(e.second)});
    for (const auto& n : g.face_normals) g.inormals.push_back(to_iv(n));
    for (const auto& [n, c] : g.halfspaces) g.ihalfspaces.push_back({to_iv(n), to_interval(c)});
  }
  return out;
}

std::vector<Sphere> bounding_spheres(const std::vector<Object_geometry>& g) {
  CGAL::Protect_FPU_rounding<true> guard;
  std::vector<Sphere> out;
  for (const Object_geometry& o : g) {
    Sphere s;
    s.c = {Interval(0), Interval(0), Interval(0)};
    for (const auto& v : o.ivertices) s.c = add(s.c, v);
    const double n = static_cast<double>(o.ivertices.size());
    s.c = {s.c[0] / n, s.c[1] / n, s.c[2] / n};
    double r2 = 0;
    for (const auto& v : o.ivertices) {
      const V3<Interval> d = sub(v, s.c);
      r2 = std::max(r2, dot(d, d).sup());
    }
    s.r2 = Interval(r2);
    out.push_back(s);
  }
  return out;
}

Shadow_scope::Shadow_scope(const Scene& scene, int light_rank) {
  const int k = static_cast<int>(scene.objects.size());
  const std::vector<int> lights = scene.light_indices();
  std::vector<Box3> object_box;
  for (int i = 0; i < k; ++i) {
    const Scene_object& o = scene.objects[i];
    light.push_back(o.light && (light_rank < 0 || lights.at(light_rank) == i) ? 1 : 0);
    object_box.push_back(bounding_box(o.shape.vertices));
    edge_boxes.emplace_back();
    for (const Edge& e : o.shape.edges)
      edge_boxes.back().push_back(to_interval_box(bounding_box({o.shape.vertices[e.v0], o.shape.vertices[e.v1]})));
  }
  boxes = light_boxes(scene);
  if (light_rank >= 0) boxes = {boxes.at(light_rank)};
  for (const auto& b : boxes) light_iboxes.push_back(to_interval_box(b));
  // objects_may_reach[f * k + n] = boxes_may_reach(box f, box n, a light's box) for some light,
  // f != n. Per (f, light) a tree of the objects' boxes (outward-rounded doubles) gives the n
  // whose box may satisfy it: "some half-line from box f away from a point of box n meets the
  // light's box" holds for a box whenever it holds for a box inside it, and its interval test
  // answers "maybe" when unsure, so no n with a true answer is left out; the candidates are then
  // decided exactly (boxes_reach), as every pair was.
  std::vector<Interval_box> iobject(k);
  std::vector<Box3d> dobject(k);
  for (int i = 0; i < k; ++i) {
    iobject[i] = to_interval_box(object_box[i]);
    for (int c = 0; c < 3; ++c) {
      dobject[i].lo[c] = iobject[i].lo[c].inf();
      dobject[i].hi[c] = iobject[i].hi[c].sup();
    }
  }
  const Box_tree3 tree(dobject);
  objects_may_reach.assign(static_cast<std::size_t>(k) * k, 0);
  std::vector<int> near;
  for (int f = 0; f < k; ++f)
    for (std::size_t l = 0; l < boxes.size(); ++l) {
      tree.collect(
          [&](const Box3d& b) {
            Interval_box q;
            for (int c = 0; c < 3; ++c) {
              q.lo[c] = Interval(b.lo[c]);
              q.hi[c] = Interval(b.hi[c]);
            }
            return boxes_may_reach(iobject[f], q, light_iboxes[l]);
          },
          near);
      for (int n : near) {
        char& m = objects_may_reach[static_cast<std::size_t>(f) * k + n];
        if (n != f && !m && boxes_reach(object_box[f], object_box[n], boxes[l], iobject[f], iobject[n], light_iboxes[l])) m = 1;
      }
    }
}

}  // namespace detail

namespace {

// A footprint candidate: the segment [a, b] of Π (a != b), in the plane H through it
// perpendicular to Π, to arrangements (a) and (b) of every light.
Candidate_curve footprint_segment(const Scene& scene, int o, const Feature& f, const Point_3& a, const Point_3& b) {
  Rational nx = -(b.y() - a.y()), ny = b.x() - a.x();
  const Rational k = nx != 0 ? nx : ny;
  nx /= k;
  ny /= k;
  Candidate_curve cc;
  cc.kind = "footprint";
  cc.features = {f};
  cc.objects = {o, o};
  const Rational c = nx * a.x() + ny * a.y();
  cc.plane = {nx, ny, Rational(0), c};
  cc.direction = {-ny, nx};
  cc.point = nx != 0 ? std::array<Rational, 2>{c / nx, Rational(0)} : std::array<Rational, 2>{Rational(0), c / ny};
  const Rational dd = nx * nx + ny * ny;
  const Rational sa = ((a.x() - cc.point[0]) * cc.direction[0] + (a.y() - cc.point[1]) * cc.direction[1]) / dd;
  const Rational sb = ((b.x() - cc.point[0]) * cc.direction[0] + (b.y() - cc.point[1]) * cc.direction[1]) / dd;
  cc.s0 = CGAL::min(sa, sb);
  cc.s1 = CGAL::max(sa, sb);
  cc.light_objects = scene.light_indices();
  return cc;
}

}  // namespace

// The footprints of the objects resting on Π (docs/skeleton.md, "Degenerate configurations"):
// a footprint is umbra for every light (the footprint rule), so its outline may bound a region
// of any light: its edges (a face or an edge on Π) go to (a) and (b) of every light as
// candidates. A vertex footprint is a point: two segments crossing at it, along the axes and as
// wide as the object, make it a vertex of the arrangements, so that no face sample lies on it
// (the filter removes them wherever both sides agree). One degeneracy per resting object says so.
void add_footprint_candidates(const Scene& scene, Skeleton& out) {
  for (int o = 0; o < static_cast<int>(scene.objects.size()); ++o) {
    const Polytope& P = scene.objects[o].shape;
    std::vector<int> on;
    for (int v = 0; v < static_cast<int>(P.vertices.size()); ++v)
      if (P.vertices[v].z() == 0) on.push_back(v);
    if (on.empty()) continue;
    std::size_t before = out.candidates.size();
    if (on.size() == 1) {
      const Point_3& p = P.vertices[on[0]];
      Rational x0 = p.x(), x1 = p.x(), y0 = p.y(), y1 = p.y();
      for (const Point_3& w : P.vertices) {
        x0 = CGAL::min(x0, w.x()), x1 = CGAL::max(x1, w.x());
        y0 = CGAL::min(y0, w.y()), y1 = CGAL::max(y1, w.y());
      }
      const Feature f{o, true, on[0]};
      // The object has a vertex above p: its box has width or depth (or both) around p.
      if (x0 < x1)
        out.candidates.push_back(footprint_segment(scene, o, f, Point_3(x0, p.y(), 0), Point_3(x1, p.y(), 0)));
      if (y0 < y1)
        out.candidates.push_back(footprint_segment(scene, o, f, Point_3(p.x(), y0, 0), Point_3(p.x(), y1, 0)));
    } else {
      for (int e = 0; e < static_cast<int>(P.edges.size()); ++e) {
        const Point_3& a = P.vertices[P.edges[e].v0];
        const Point_3& b = P.vertices[P.edges[e].v1];
        if (a.z() == 0 && b.z() == 0) out.candidates.push_back(footprint_segment(scene, o, Feature{o, false, e}, a, b));
      }
    }
    const std::size_t n = out.candidates.size() - before;
    out.degeneracies.push_back(
        {"resting-footprint", "'" + scene.objects[o].name + "' rests on the receiving plane by " + footprint_kind(scene.objects[o]) +
                                  "; resolved: emitted " + std::to_string(n) + " candidate" + (n == 1 ? "" : "s") +
                                  " (footprint " + (on.size() == 1 ? "crossing segments" : "edges") +
                                  ", to arrangements (a) and (b) of every light)"});
  }
}

Skeleton brute_force_skeleton(const Scene& scene) {
  // touching objects: free_span applies the blocking rule to them (segment_blocked)
  const auto geo = detail::object_geometry(scene);
  const auto spheres = detail::bounding_spheres(geo);
  Builder b(scene, geo, spheres);
  detail::Phase_timer timer;
  b.vv_nodes();
  timer.lap("vv");
  b.vee_nodes();
  timer.lap("vee");
  b.eeee_nodes();
  timer.lap("eeee");
  b.index_nodes();
  b.ev_arcs();
  timer.lap("ev");
  b.eee_arcs();
  timer.lap("eee");
  b.window_plane_candidates();
  b.contact_fan_candidates();
  add_footprint_candidates(scene, b.out);
  Skeleton sk = detail::canonical(scene, std::move(b.out), true);
  annotate_arcs(scene, sk);
  timer.lap("germs");
  sk.timings = timer.take();
  return sk;
}

namespace {

// Phase 1 (arcs = false: vv and vee nodes) or phase 2 (arcs = true: ev arcs, their ends looked up
// among the nodes of `main`) of the product algorithm: every vertex of `verts` on its own
// builder per thread, the results appended to `main` (in an order that depends on the threads;
// the caller puts them in canonical order).
void per_vertex(const Scene& scene, const std::vector<Object_geometry>& geo, const std::vector<detail::Sphere>& spheres,
                const std::vector<std::pair<int, int>>& verts, int nthreads, bool arcs, Builder& main) {
  std::vector<std::unique_ptr<Builder>> local;
  for (int t = 0; t < nthreads; ++t) {
    local.emplace_back(new Builder(scene, geo, spheres));
    local.back()->product = true;
    local.back()->shadows = main.shadows;
    if (arcs) local.back()->shared_index = &main.own_index;
  }
  detail::parallel_for_workers(nthreads, verts.size(), [&](int t, std::size_t i) {
    local[t]->vertex_nodes(verts[i].first, verts[i].second, arcs);
  });
  for (auto& b : local) {
    for (auto& n : b->out.nodes) main.out.nodes.push_back(std::move(n));
    for (auto& a : b->out.arcs) main.out.arcs.push_back(std::move(a));
    for (auto& d : b->out.degeneracies) main.out.degeneracies.push_back(std::move(d));
    for (auto& c : b->out.candidates) main.out.candidates.push_back(std::move(c));
    for (auto& t : b->degenerate_starts) main.degenerate_starts.push_back(t);
  }
}

}  // namespace

Skeleton compute_skeleton(const Scene& scene, const Skeleton_options& opt) {
  // touching objects: free_span applies the blocking rule to them (segment_blocked)
  const auto geo = detail::object_geometry(scene);
  const auto spheres = detail::bounding_spheres(geo);
  detail::Phase_timer timer;
  // Every vertex of the scene, in a fixed order; threads take them in turn.
  std::vector<std::pair<int, int>> verts;
  for (int o = 0; o < static_cast<int>(scene.objects.size()); ++o)
    for (int v = 0; v < static_cast<int>(geo[o].vertices.size()); ++v) verts.push_back({o, v});
  int nthreads = opt.threads > 0 ? opt.threads : static_cast<int>(std::thread::hardware_concurrency());
  nthreads = std::max(1, std::min(nthreads, static_cast<int>(verts.size())));
  Builder main(scene, geo, spheres);
  main.product = true;
  std::unique_ptr<detail::Shadow_scope> scope;
  if (opt.scope == Skeleton_scope::shadows) {
    const int light_rank = opt.light_rank;
    if (light_rank >= static_cast<int>(scene.light_indices().size()))
      throw Error(Error_kind::bad_input, "compute_skeleton: no light number " + std::to_string(light_rank));
    scope.reset(new detail::Shadow_scope(scene, light_rank));
    main.shadows = scope.get();
  }
  // Phase 1: vv and vee nodes, per vertex.
  per_vertex(scene, geo, spheres, verts, nthreads, false, main);
  // Nodes come from threads in any order: sort them before indexing, so that eeee numbering
  // below (and everything after) is deterministic.
  {
    Skeleton tmp;
    tmp.nodes = std::move(main.out.nodes);
    tmp = detail::canonical(scene, std::move(tmp));
    main.out.nodes = std::move(tmp.nodes);
    for (auto& d : tmp.degeneracies) main.out.degeneracies.push_back(std::move(d));
  }
  timer.lap("vv+vee nodes");
  main.index_nodes();
  // Phase 2: ev arcs, per vertex (ends are looked up among the nodes of phase 1).
  per_vertex(scene, geo, spheres, verts, nthreads, true, main);
  timer.lap("ev arcs");
  // Phase 3: eee arcs and eeee nodes, walking from the vee nodes.
  main.eee_walk(nthreads);
  timer.lap("eee arcs + eeee nodes");
  main.window_plane_candidates();
  add_footprint_candidates(scene, main.out);
  Skeleton sk = detail::canonical(scene, std::move(main.out), true);
  annotate_arcs(scene, sk, opt.scope);
  timer.lap("germs");
  if (opt.classical) {
    sk.classical = detail::classical_counts(scene, geo, spheres, sk, nthreads);
    timer.lap("classical");
  }
  sk.scope = opt.scope;
  sk.timings = timer.take();
  return sk;
}

}  // namespace penumbra
