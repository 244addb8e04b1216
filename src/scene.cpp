#include "penumbra/scene.h"

#include "penumbra/limits.h"
#include "penumbra/separation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <tuple>
#include <cstdio>

namespace penumbra {

Point_3 Receiving_plane::to_world(const Point_3& c) const {
  const Vector_3 n = CGAL::cross_product(u, v);
  return origin + c.x() * u + c.y() * v + c.z() * n;
}

Point_3 Receiving_plane::to_canonical(const Point_3& world) const {
  const Vector_3 w = world - origin;
  const Vector_3 n = CGAL::cross_product(u, v);
  const Rational z = (w * n) / (n * n);
  const Rational uu = u * u, uv = u * v, vv = v * v;
  const Rational wu = w * u, wv = w * v;
  const Rational det = uu * vv - uv * uv;
  return Point_3((wu * vv - wv * uv) / det, (wv * uu - wu * uv) / det, z);
}

std::vector<int> Scene::light_indices() const {
  std::vector<int> out;
  for (int i = 0; i < static_cast<int>(objects.size()); ++i)
    if (objects[i].light) out.push_back(i);
  return out;
}

int Scene::light_position(const std::string& name) const {
  const std::vector<int> lights = light_indices();
  for (std::size_t i = 0; i < lights.size(); ++i)
    if (objects[lights[i]].name == name) return static_cast<int>(i);
  return -1;
}

std::string Scene::light_names() const {
  std::string out;
  for (int l : light_indices()) out += (out.empty() ? "" : ", ") + objects[l].name;
  return out;
}

int Scene::find(const std::string& name) const {
  for (int i = 0; i < static_cast<int>(objects.size()); ++i)
    if (objects[i].name == name) return i;
  return -1;
}

namespace {

// 10^e exactly.
Rational power_of_ten(long e) {
  CGAL::Gmpz p;
  mpz_ui_pow_ui(p.mpz(), 10, static_cast<unsigned long>(e < 0 ? -e : e));
  return e < 0 ? Rational(1) / Rational(p) : Rational(p);
}

// The decimal exponent of a bound written as 1eK.
long exponent_of(double bound) { return std::lround(std::log10(bound)); }

std::string decimal_text(long e) { return "1e" + std::to_string(e); }

}  // namespace

std::string coordinate_bound_problem(const Rational& x) {
  static const long emax = exponent_of(limits::max_coordinate), emin = exponent_of(limits::min_coordinate);
  static const Rational hi = power_of_ten(emax), lo = power_of_ten(emin);
  if (x == 0) return {};
  const Rational a = x < 0 ? Rational(-x) : x;
  if (a <= hi && a >= lo) return {};
  std::ostringstream os;
  os << "the coordinate " << (x < 0 ? "-" : "");
  const double d = to_double(a);
  if (d > 0 && std::isfinite(d))
    os << "~" << d;
  else  // beyond the range of doubles: its order of magnitude
    os << "~1e" << static_cast<long>(mpz_sizeinbase(a.numerator().mpz(), 10)) -
                       static_cast<long>(mpz_sizeinbase(a.denominator().mpz(), 10));
  if (a > hi)
    os << " is larger in magnitude than the limit " << decimal_text(emax);
  else
    os << " is non-zero but smaller in magnitude than the limit " << decimal_text(emin);
  return os.str();
}

std::string object_name_problem(const std::string& name) {
  if (name.empty()) return "the name is empty";
  if (name.size() > limits::max_name_length)
    return "the name has " + std::to_string(name.size()) + " bytes, more than the limit " +
           std::to_string(limits::max_name_length) + " (the '#k' of a mesh piece included)";
  for (char ch : name) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "0x%02x", c);
      return std::string("the name contains a control character (") + buf +
             "; names are printed one per line and must not contain newlines, tabs or other control characters)";
    }
  }
  return {};
}

namespace {
std::string where(const Scene_object& o) {
  return (o.origin.empty() ? std::string() : o.origin + ": ") + "object '" + o.name + "'";
}
// Same, with the name as a JSON string literal (escaped control characters).
// A name longer than the limit is shortened to its first 40 bytes (cut at a UTF-8 character).
std::string where_named(const Scene_object& o) {
  std::string shown = o.name;
  if (shown.size() > limits::max_name_length) {
    std::size_t cut = 40;
    while (cut > 0 && (static_cast<unsigned char>(shown[cut]) & 0xC0) == 0x80) --cut;
    shown = shown.substr(0, cut) + "...";
  }
  std::string n;
  for (char ch : shown) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      n += buf;
    } else {
      n += ch;
    }
  }
  return (o.origin.empty() ? std::string() : o.origin + ": ") + "object '" + n + "'";
}
}  // namespace

namespace {
// The contact of `a` and `b` decided across a face plane of `a`, exactly and cheaply (two boxes
// that share a face: 1.5 ms for separate's exact distance and weak_separate's Minkowski hull,
// 30 s for 5,000 boxes touching one; a fuzz_cli case of issue 14). When the plane H of a face f
// of `a` has all of `b` on its closed outer side, `b` not inside H, the two are disjoint or
// touch, and they meet exactly where f meets B n H = conv(the vertices of b on H): two convex
// polygons of H, compared by separating axes in a coordinate plane onto which H projects
// one to one. Returns 0 (disjoint), 1 (touching: they meet, interiors disjoint) or -1 (no such
// face: the general tests decide).
int contact_across_a_face(const Polytope& a, const Polytope& b) {
  for (const Face& f : a.faces) {
    bool below = false, off = false;
    std::vector<const Point_3*> on;
    for (const Point_3& q : b.vertices) {
      const CGAL::Oriented_side side = f.plane.oriented_side(q);
      if (side == CGAL::ON_NEGATIVE_SIDE) {
        below = true;
        break;
      }
      if (side == CGAL::ON_POSITIVE_SIDE) off = true;
      else on.push_back(&q);
    }
    if (below || !off) continue;
    if (on.empty()) return 0;  // strictly separated by H
    // Drop the coordinate of the largest |normal| component: the projection is one to one on H.
    const Vector_3 n = f.plane.orthogonal_vector();
    int drop = 0;
    for (int k = 1; k < 3; ++k)
      if (CGAL::abs(n[k]) > CGAL::abs(n[drop])) drop = k;
    const int u = drop == 0 ? 1 : 0, v = drop == 2 ? 1 : 2;
    std::vector<std::pair<Rational, Rational>> P, Q;
    for (int i : f.vertices) P.emplace_back(a.vertices[i][u], a.vertices[i][v]);
    for (const Point_3* q : on) Q.emplace_back((*q)[u], (*q)[v]);
    // Axes: the normals of f's sides and of every pair of Q's points (a superset of the sides of
    // Q's hull). Disjoint iff some axis separates the projections strictly.
    std::vector<std::pair<Rational, Rational>> axes;
    for (std::size_t i = 0; i < P.size(); ++i) {
      const auto& p0 = P[i];
      const auto& p1 = P[(i + 1) % P.size()];
      axes.emplace_back(p0.second - p1.second, p1.first - p0.first);
    }
    for (std::size_t i = 0; i < Q.size(); ++i)
      for (std::size_t j = i + 1; j < Q.size(); ++j)
        axes.emplace_back(Q[i].second - Q[j].second, Q[j].first - Q[i].first);
    for (const auto& d : axes) {
      if (d.first == 0 && d.second == 0) continue;
      const auto range = [&](const std::vector<std::pair<Rational, Rational>>& pts) {
        Rational lo = d.first * pts[0].first + d.second * pts[0].second, hi = lo;
        for (const auto& p : pts) {
          const Rational t = d.first * p.first + d.second * p.second;
          if (t < lo) lo = t;
          if (t > hi) hi = t;
        }
        return std::make_pair(lo, hi);
      };
      const auto rp = range(P), rq = range(Q);
      if (rp.second < rq.first || rq.second < rp.first) return 0;
    }
    return 1;
  }
  return -1;
}
}  // namespace

std::vector<Contact> validate_scene(const Scene& scene) {
  const std::string file = scene.source.empty() ? std::string("scene") : scene.source;
  if (scene.objects.empty()) throw Scene_error(file + ": the scene has no objects");
  std::map<std::string, const Scene_object*> names;
  for (const Scene_object& o : scene.objects) {
    const std::string bad_name = object_name_problem(o.name);
    if (!bad_name.empty()) throw Scene_error(where_named(o) + ": " + bad_name);
    if (o.light && o.name == "*")
      throw Scene_error(where(o) + ": a light must not be named '*' (the name of the combined layer of all lights in results)");
    auto [it, fresh] = names.emplace(o.name, &o);
    if (!fresh)
      throw Scene_error(where(o) + ": the name is already used by the object at " + it->second->origin);
  }
  if (scene.light_indices().empty())
    throw Scene_error(file + ": the scene has no light (mark at least one object with \"light\": true)");
  for (const Scene_object& o : scene.objects)
    for (std::size_t k = 0; k < o.shape.vertices.size(); ++k)
      for (int c = 0; c < 3; ++c) {
        const std::string bad = coordinate_bound_problem(o.shape.vertices[k][c]);
        if (!bad.empty())
          throw Scene_error(where(o) + ": vertex " + std::to_string(k) + ", in the frame of the receiving plane (" +
                            "x, y along u, v; height along u x v): " + bad);
      }
  for (const Scene_object& o : scene.objects) {
    int below = 0, on = 0;
    for (const Point_3& p : o.shape.vertices) {
      if (p.z() < 0) ++below;
      else if (p.z() == 0) ++on;
    }
    const int n = static_cast<int>(o.shape.vertices.size());
    if (on == n)
      throw Scene_error(where(o) + ": lies in the receiving plane (all " + std::to_string(n) +
                        " vertices on it; an object may rest on the plane, with vertices above it, but not lie in it)");
    if (below + on == n)
      throw Scene_error(where(o) + ": lies on the wrong side of the receiving plane (objects must be on the side of u x v)");
    if (below > 0)
      throw Scene_error(where(o) + ": crosses the receiving plane (" + std::to_string(below) + " vertices below it, " +
                        std::to_string(n - below - on) + " above it)");
    // Vertices on the plane and none below: the object rests on it (resting_objects).
  }
  // Pairwise disjoint relative interiors, exactly; pairs whose bounding boxes (outward-rounded,
  // so they enclose the exact objects) are strictly apart on some axis are disjoint without a
  // test; the others get `separate`, and when it fails `weak_separate` (touching or overlapping).
  // A sweep along x visits only the pairs whose x ranges overlap. The first failing pair in
  // the order (i, j), i < j, is reported, as a plain double loop would.
  const std::size_t n = scene.objects.size();
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  // Ties in x broken by the index, so that equal boxes (copies of one object) are visited in
  // index order and the first overlapping pair found is the smallest one.
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const double xa = scene.objects[a].shape.box_lo[0];
    const double xb = scene.objects[b].shape.box_lo[0];
    return xa < xb || (xa == xb && a < b);
  });
  auto apart = [](const Polytope& a, const Polytope& b) {
    for (int k = 0; k < 3; ++k)
      if (a.box_hi[k] < b.box_lo[k] || b.box_hi[k] < a.box_lo[k]) return true;
    return false;
  };
  std::pair<std::size_t, std::size_t> first_bad(n, n);
  std::vector<Contact> contacts;
  for (std::size_t a = 0; a < n; ++a) {
    const Polytope& A = scene.objects[order[a]].shape;
    for (std::size_t b = a + 1; b < n; ++b) {
      const Polytope& B = scene.objects[order[b]].shape;
      if (B.box_lo[0] > A.box_hi[0]) break;  // and every later one in the order
      if (apart(A, B)) continue;
      std::pair<std::size_t, std::size_t> ij(std::min(order[a], order[b]), std::max(order[a], order[b]));
      // Once an overlapping pair is known the scene is refused, and only a smaller pair can change
      // the message: the others are not tested (1,000 copies of one object were 500,000 exact
      // Minkowski hulls, minutes, before this; issue 14).
      if (first_bad.first < n && !(ij < first_bad)) continue;
      int across = contact_across_a_face(A, B);
      if (across < 0) across = contact_across_a_face(B, A);
      if (across == 0) continue;
      if (across < 0 && separate(A, B).disjoint) continue;
      const Contact_kind kind = across == 1 ? Contact_kind::touching : weak_separate(A, B).kind;
      if (kind == Contact_kind::touching)
        contacts.push_back({static_cast<int>(ij.first), static_cast<int>(ij.second)});
      else if (kind == Contact_kind::overlapping && ij < first_bad)
        first_bad = ij;
    }
  }
  if (first_bad.first < n)
    throw Scene_error(where(scene.objects[first_bad.first]) + " and " + where(scene.objects[first_bad.second]) +
                      " intersect: their interiors overlap (objects may touch, sharing boundary points, but not overlap)");
  std::sort(contacts.begin(), contacts.end(),
            [](const Contact& x, const Contact& y) { return std::tie(x.a, x.b) < std::tie(y.a, y.b); });
  return contacts;
}

std::vector<int> resting_objects(const Scene& scene) {
  std::vector<int> out;
  for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i)
    for (const Point_3& p : scene.objects[i].shape.vertices)
      if (p.z() == 0) {
        out.push_back(i);
        break;
      }
  return out;
}

std::string footprint_kind(const Scene_object& o) {
  int on = 0;
  for (const Point_3& p : o.shape.vertices)
    if (p.z() == 0) ++on;
  return on == 0 ? "" : on == 1 ? "a vertex" : on == 2 ? "an edge" : "a face";
}

void require_no_resting(const Scene& scene, const std::string& what) {
  const std::vector<int> r = resting_objects(scene);
  if (r.empty()) return;
  const std::string file = scene.source.empty() ? std::string("scene") : scene.source;
  throw Error(Error_kind::not_supported,
              file + ": object '" + scene.objects[r.front()].name + "' rests on the receiving plane (" +
                  std::to_string(r.size()) + " resting object" + (r.size() == 1 ? "" : "s") + "): " + what +
                  " of objects resting on the receiving plane: not supported yet (penumbra classify and raster handle "
                  "them)");
}

void require_no_contacts(const Scene& scene, const std::string& what) {
  if (scene.contacts.empty()) return require_no_resting(scene, what);
  const Contact& c = scene.contacts.front();
  const std::string file = scene.source.empty() ? std::string("scene") : scene.source;
  throw Error(Error_kind::not_supported,
              file + ": objects '" + scene.objects[c.a].name + "' and '" + scene.objects[c.b].name + "' touch (" +
                  std::to_string(scene.contacts.size()) + " touching pair" + (scene.contacts.size() == 1 ? "" : "s") +
                  "): " + what + " of touching objects: not supported yet (penumbra classify and raster handle them)");
}

namespace {

struct Vertex_ref {
  int object;
  int vertex;
  const Point_3* p;
};

std::string name_vertex(const Scene& s, const Vertex_ref& v) {
  std::ostringstream os;
  const Point_3& p = *v.p;
  os << "'" << s.objects[v.object].name << "' vertex " << v.vertex << " (" << to_double(p.x()) << ", "
     << to_double(p.y()) << ", " << to_double(p.z()) << ")";
  return os.str();
}

// Direction scaled so that its first non-zero coordinate is 1: equal for parallel vectors.
std::tuple<Rational, Rational, Rational> line_key(const Vector_3& d) {
  Rational s = d.x() != 0 ? d.x() : (d.y() != 0 ? d.y() : d.z());
  return {d.x() / s, d.y() / s, d.z() / s};
}

}  // namespace

General_position_report general_position_report(const Scene& scene, std::size_t limit,
                                                std::size_t max_coplanar_n) {
  General_position_report rep;
  std::vector<Vertex_ref> verts;
  for (int o = 0; o < static_cast<int>(scene.objects.size()); ++o)
    for (int v = 0; v < static_cast<int>(scene.objects[o].shape.vertices.size()); ++v)
      verts.push_back({o, v, &scene.objects[o].shape.vertices[v]});
  const std::size_t n = verts.size();
  auto add = [&](const std::string& kind, const std::string& text) {
    if (rep.defects.size() < limit) {
      rep.defects.push_back({kind, text});
    } else {
      rep.complete = false;
    }
  };
  const std::size_t max_collinear_n = 1500;
  // Three collinear vertices: for each vertex a, group the others by the line through a.
  if (n <= max_collinear_n) {
    std::set<std::tuple<std::size_t, std::size_t, std::size_t>> seen;
    for (std::size_t a = 0; a < n; ++a) {
      std::map<std::tuple<Rational, Rational, Rational>, std::size_t> lines;
      for (std::size_t b = 0; b < n; ++b) {
        if (b == a) continue;
        if (*verts[b].p == *verts[a].p) continue;
        auto key = line_key(*verts[b].p - *verts[a].p);
        auto [it, fresh] = lines.emplace(key, b);
        if (!fresh) {
          std::size_t t[3] = {a, it->second, b};
          std::sort(t, t + 3);
          if (seen.emplace(t[0], t[1], t[2]).second)
            add("collinear-vertices", "three collinear vertices: " + name_vertex(scene, verts[t[0]]) + ", " +
                                          name_vertex(scene, verts[t[1]]) + ", " + name_vertex(scene, verts[t[2]]));
        }
      }
    }
  } else {
    rep.complete = false;
    rep.skipped.push_back("collinear-vertices: skipped, " + std::to_string(n) + " vertices (limit " +
                          std::to_string(max_collinear_n) + ")");
  }
  // Four coplanar vertices, not all on one object.
  if (n <= max_coplanar_n) {
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b) {
        std::map<std::tuple<Rational, Rational, Rational>, std::vector<std::size_t>> planes;
        const Vector_3 ab = *verts[b].p - *verts[a].p;
        for (std::size_t c = b + 1; c < n; ++c) {
          const Vector_3 nrm = CGAL::cross_product(ab, *verts[c].p - *verts[a].p);
          if (nrm == CGAL::NULL_VECTOR) continue;  // collinear: reported above
          planes[line_key(nrm)].push_back(c);
        }
        for (auto& [key, cs] : planes) {
          if (cs.size() < 2) continue;
          // All quadruples a, b, c, d in this plane; report those not all on one object.
          for (std::size_t i = 0; i < cs.size(); ++i)
            for (std::size_t j = i + 1; j < cs.size(); ++j) {
              const int o = verts[a].object;
              if (verts[b].object == o && verts[cs[i]].object == o && verts[cs[j]].object == o) continue;
              add("coplanar-vertices", "four coplanar vertices from distinct objects: " + name_vertex(scene, verts[a]) +
                                           ", " + name_vertex(scene, verts[b]) + ", " +
                                           name_vertex(scene, verts[cs[i]]) + ", " + name_vertex(scene, verts[cs[j]]));
            }
        }
      }
  } else {
    rep.complete = false;
    rep.skipped.push_back("coplanar-vertices: skipped, " + std::to_string(n) + " vertices (limit " +
                          std::to_string(max_coplanar_n) + ")");
  }
  return rep;
}

}  // namespace penumbra
