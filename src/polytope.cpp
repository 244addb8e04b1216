#include "penumbra/polytope.h"

#include "penumbra/error.h"

#include <CGAL/Surface_mesh.h>
#include <CGAL/Projection_traits_xy_3.h>
#include <CGAL/Projection_traits_xz_3.h>
#include <CGAL/Projection_traits_yz_3.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <array>
#include <limits>
#include <map>
#include <numeric>
#include <tuple>
#include <stdexcept>

namespace penumbra {

namespace {

void set_box(Polytope& P) {
  P.ivertices.clear();
  for (const Point_3& p : P.vertices) P.ivertices.push_back({to_interval(p.x()), to_interval(p.y()), to_interval(p.z())});
  for (int i = 0; i < 3; ++i) {
    P.box_lo[i] = std::numeric_limits<double>::infinity();
    P.box_hi[i] = -std::numeric_limits<double>::infinity();
  }
  for (const Point_3& p : P.vertices)
    for (int i = 0; i < 3; ++i) {
      const auto iv = CGAL::to_interval(p[i]);
      P.box_lo[i] = std::min(P.box_lo[i], iv.first);
      P.box_hi[i] = std::max(P.box_hi[i], iv.second);
    }
}

// Builds edges from the faces' vertex cycles.
void build_edges(Polytope& P) {
  std::map<std::pair<int, int>, int> index;
  for (int f = 0; f < static_cast<int>(P.faces.size()); ++f) {
    const auto& cyc = P.faces[f].vertices;
    for (std::size_t i = 0; i < cyc.size(); ++i) {
      const int a = cyc[i], b = cyc[(i + 1) % cyc.size()];
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = index.find(key);
      if (it == index.end()) {
        Edge e;
        e.v0 = a;
        e.v1 = b;
        e.face_left = f;
        index.emplace(key, static_cast<int>(P.edges.size()));
        P.edges.push_back(e);
      } else {
        Edge& e = P.edges[it->second];
        if (e.v0 == b && e.v1 == a && e.face_right < 0) {
          e.face_right = f;
        } else {
          throw Error(Error_kind::internal, "make_polytope: hull faces are not consistently oriented");
        }
      }
    }
  }
  for (const Edge& e : P.edges)
    if (e.face_right < 0) throw Error(Error_kind::internal, "make_polytope: hull is not closed");
}

template <class Traits>
std::vector<Point_3> hull_2(const std::vector<Point_3>& pts) {
  std::vector<Point_3> out;
  CGAL::convex_hull_2(pts.begin(), pts.end(), std::back_inserter(out), Traits());
  return out;
}

Polytope make_flat(const std::vector<Point_3>& pts, const Vector_3& n) {
  std::vector<Point_3> ring;
  if (n.z() != 0)
    ring = hull_2<CGAL::Projection_traits_xy_3<Kernel>>(pts);
  else if (n.y() != 0)
    ring = hull_2<CGAL::Projection_traits_xz_3<Kernel>>(pts);
  else
    ring = hull_2<CGAL::Projection_traits_yz_3<Kernel>>(pts);
  if (ring.size() < 3) throw Error(Error_kind::bad_input, "fewer than 3 non-collinear points");
  // Orient the ring counter-clockwise around n.
  const Vector_3 turn = CGAL::cross_product(ring[1] - ring[0], ring[2] - ring[1]);
  if (turn * n < 0) std::reverse(ring.begin(), ring.end());
  Polytope P;
  P.flat = true;
  P.vertices = ring;
  const int m = static_cast<int>(ring.size());
  Face front, back;
  for (int i = 0; i < m; ++i) front.vertices.push_back(i);
  for (int i = m - 1; i >= 0; --i) back.vertices.push_back(i);
  front.plane = Plane_3(ring[0], ring[1], ring[2]);
  back.plane = front.plane.opposite();
  P.faces = {front, back};
  build_edges(P);
  return P;
}

struct Union_find {
  std::vector<int> parent;
  explicit Union_find(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) { return parent[x] == x ? x : parent[x] = find(parent[x]); }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

Polytope make_solid(const std::vector<Point_3>& pts) {
  using Mesh = CGAL::Surface_mesh<Point_3>;
  Mesh mesh;
  CGAL::convex_hull_3(pts.begin(), pts.end(), mesh);
  const int nf = static_cast<int>(mesh.number_of_faces());
  Union_find groups(nf);
  for (auto e : mesh.edges()) {
    auto h = mesh.halfedge(e);
    auto o = mesh.opposite(h);
    if (mesh.is_border(h) || mesh.is_border(o)) throw Error(Error_kind::internal, "make_polytope: open hull");
    const Point_3& p = mesh.point(mesh.source(h));
    const Point_3& q = mesh.point(mesh.target(h));
    const Point_3& r = mesh.point(mesh.target(mesh.next(h)));
    const Point_3& s = mesh.point(mesh.target(mesh.next(o)));
    if (CGAL::orientation(p, q, r, s) == CGAL::COPLANAR)
      groups.unite(static_cast<int>(mesh.face(h).idx()), static_cast<int>(mesh.face(o).idx()));
  }
  // Boundary cycle of each group.
  std::map<int, std::map<int, int>> next_of;  // group -> (source vertex -> target vertex)
  for (auto h : mesh.halfedges()) {
    auto o = mesh.opposite(h);
    const int g = groups.find(static_cast<int>(mesh.face(h).idx()));
    const int go = groups.find(static_cast<int>(mesh.face(o).idx()));
    if (g == go) continue;
    next_of[g][static_cast<int>(mesh.source(h).idx())] = static_cast<int>(mesh.target(h).idx());
  }
  std::vector<std::vector<int>> cycles;  // mesh vertex ids, corners only
  for (auto& [g, nxt] : next_of) {
    std::vector<int> cyc;
    const int start = nxt.begin()->first;
    int v = start;
    do {
      cyc.push_back(v);
      v = nxt.at(v);
      if (cyc.size() > nxt.size()) throw Error(Error_kind::internal, "make_polytope: face boundary is not a cycle");
    } while (v != start);
    // Drop vertices that lie on a straight side of the face.
    std::vector<int> corners;
    const std::size_t m = cyc.size();
    for (std::size_t i = 0; i < m; ++i) {
      const Point_3& a = mesh.point(Mesh::Vertex_index(cyc[(i + m - 1) % m]));
      const Point_3& b = mesh.point(Mesh::Vertex_index(cyc[i]));
      const Point_3& c = mesh.point(Mesh::Vertex_index(cyc[(i + 1) % m]));
      if (!CGAL::collinear(a, b, c)) corners.push_back(cyc[i]);
    }
    cycles.push_back(corners);
  }
  Polytope P;
  std::map<int, int> new_index;
  for (auto& cyc : cycles)
    for (int& v : cyc) {
      auto it = new_index.find(v);
      if (it == new_index.end()) {
        it = new_index.emplace(v, static_cast<int>(P.vertices.size())).first;
        P.vertices.push_back(mesh.point(Mesh::Vertex_index(v)));
      }
      v = it->second;
    }
  for (auto& cyc : cycles) {
    Face f;
    f.vertices = cyc;
    f.plane = Plane_3(P.vertices[cyc[0]], P.vertices[cyc[1]], P.vertices[cyc[2]]);
    P.faces.push_back(f);
  }
  build_edges(P);
  return P;
}

// CGAL's hull orders its output by heap addresses, so the same points can come out in another
// order from run to run. Renumber canonically: vertices in the order of their first occurrence
// in the input, each face cycle from its smallest vertex, faces sorted, edges rebuilt.
void canonicalize(Polytope& P, const std::vector<Point_3>& input) {
  std::map<std::tuple<Rational, Rational, Rational>, int> first;
  for (int i = 0; i < static_cast<int>(input.size()); ++i)
    first.emplace(std::make_tuple(input[i].x(), input[i].y(), input[i].z()), i);
  std::vector<std::pair<int, int>> order;  // (input index, current index)
  for (int v = 0; v < static_cast<int>(P.vertices.size()); ++v) {
    const Point_3& q = P.vertices[v];
    order.emplace_back(first.at(std::make_tuple(q.x(), q.y(), q.z())), v);
  }
  std::sort(order.begin(), order.end());
  std::vector<int> renum(P.vertices.size());
  std::vector<Point_3> verts;
  for (int i = 0; i < static_cast<int>(order.size()); ++i) {
    renum[order[i].second] = i;
    verts.push_back(P.vertices[order[i].second]);
  }
  std::vector<std::vector<int>> cycles;
  for (const Face& f : P.faces) {
    std::vector<int> c;
    for (int v : f.vertices) c.push_back(renum[v]);
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    cycles.push_back(std::move(c));
  }
  std::sort(cycles.begin(), cycles.end());
  P.vertices = std::move(verts);
  P.faces.clear();
  for (auto& c : cycles) {
    Face f;
    f.plane = Plane_3(P.vertices[c[0]], P.vertices[c[1]], P.vertices[c[2]]);
    f.vertices = std::move(c);
    P.faces.push_back(std::move(f));
  }
  P.edges.clear();
  build_edges(P);
}

}  // namespace

// The points that can be vertices of the hull of `pts`: those not certainly strictly inside the
// hull H0 of a few extreme points (the extremes in 26 directions, chosen on doubles). H0 lies
// inside the hull of all points, so a point strictly inside H0 is strictly inside the hull and
// dropping it changes nothing; "certainly" is decided on intervals (to_interval encloses each
// exact coordinate and the exact plane coefficients), so the filter is exact. It turns the exact
// hull of 100,000 points in a box from 20 s into a fraction of a second.
static std::vector<Point_3> hull_candidates(const std::vector<Point_3>& pts) {
  if (pts.size() < 1000) return pts;
  std::vector<std::array<double, 3>> d(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i)
    d[i] = {to_double(pts[i].x()), to_double(pts[i].y()), to_double(pts[i].z())};
  std::vector<std::size_t> extreme;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c) {
        if (a == 0 && b == 0 && c == 0) continue;
        std::size_t best = 0;
        double best_v = -std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < pts.size(); ++i) {
          const double v = a * d[i][0] + b * d[i][1] + c * d[i][2];
          if (v > best_v) { best_v = v; best = i; }
        }
        extreme.push_back(best);
      }
  std::sort(extreme.begin(), extreme.end());
  extreme.erase(std::unique(extreme.begin(), extreme.end()), extreme.end());
  std::vector<Point_3> seeds;
  for (std::size_t i : extreme) seeds.push_back(pts[i]);
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  if (seeds.size() < 4) return pts;
  CGAL::Surface_mesh<Point_3> h0;
  CGAL::convex_hull_3(seeds.begin(), seeds.end(), h0);
  if (h0.number_of_faces() < 4) return pts;  // flat seeds: no interior
  // A point strictly inside H0 (the average of its vertices), and each face plane with the sign
  // of the inside.
  Rational cx = 0, cy = 0, cz = 0;
  for (auto v : h0.vertices()) {
    cx += h0.point(v).x();
    cy += h0.point(v).y();
    cz += h0.point(v).z();
  }
  const Rational nv = static_cast<int>(h0.number_of_vertices());
  const Point_3 centre(cx / nv, cy / nv, cz / nv);
  struct Side {
    Interval a, b, c, d;
    int inside;
  };
  std::vector<Side> sides;
  for (auto f : h0.faces()) {
    auto h = h0.halfedge(f);
    const Plane_3 pl(h0.point(h0.source(h)), h0.point(h0.target(h)), h0.point(h0.target(h0.next(h))));
    const int inside = static_cast<int>(pl.oriented_side(centre));
    if (inside == 0) return pts;  // cannot happen for a solid H0
    sides.push_back({to_interval(pl.a()), to_interval(pl.b()), to_interval(pl.c()), to_interval(pl.d()), inside});
  }
  std::vector<Point_3> out;  // the seeds too: on H0's boundary, never strictly inside
  CGAL::Protect_FPU_rounding<true> guard;  // Interval_nt<false> needs rounding towards +infinity
  for (const Point_3& p : pts) {
    const Interval x = to_interval(p.x()), y = to_interval(p.y()), z = to_interval(p.z());
    bool strictly_inside = true;
    for (const Side& s : sides) {
      const Interval v = s.a * x + s.b * y + s.c * z + s.d;
      if (!(s.inside > 0 ? v.inf() > 0 : v.sup() < 0)) {
        strictly_inside = false;
        break;
      }
    }
    if (!strictly_inside) out.push_back(p);
  }
  return out;
}

Polytope make_polytope(const std::vector<Point_3>& points) {
  // Find three non-collinear points, then a fourth point off their plane.
  if (points.size() < 3) throw Error(Error_kind::bad_input, "fewer than 3 points");
  const Point_3& a = points[0];
  std::size_t ib = 0;
  for (std::size_t i = 1; i < points.size(); ++i)
    if (points[i] != a) { ib = i; break; }
  if (ib == 0) throw Error(Error_kind::bad_input, "all points coincide");
  std::size_t ic = 0;
  for (std::size_t i = 1; i < points.size(); ++i)
    if (!CGAL::collinear(a, points[ib], points[i])) { ic = i; break; }
  if (ic == 0) throw Error(Error_kind::bad_input, "fewer than 3 non-collinear points (all points are collinear)");
  bool coplanar = true;
  for (const Point_3& p : points)
    if (CGAL::orientation(a, points[ib], points[ic], p) != CGAL::COPLANAR) { coplanar = false; break; }
  Polytope P = coplanar
                   ? make_flat(points, CGAL::cross_product(points[ib] - a, points[ic] - a))
                   : make_solid(hull_candidates(points));
  P.points_not_extreme = static_cast<int>(points.size()) - static_cast<int>(P.vertices.size());
  canonicalize(P, points);
  set_box(P);
  return P;
}

}  // namespace penumbra
