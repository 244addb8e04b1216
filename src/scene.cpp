#include "penumbra/scene.h"

#include "penumbra/separation.h"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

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
std::string where(const Scene_object& o) {
  return (o.origin.empty() ? std::string() : o.origin + ": ") + "object '" + o.name + "'";
}
}  // namespace

void validate_scene(const Scene& scene) {
  const std::string file = scene.source.empty() ? std::string("scene") : scene.source;
  if (scene.objects.empty()) throw Scene_error(file + ": the scene has no objects");
  std::map<std::string, const Scene_object*> names;
  for (const Scene_object& o : scene.objects) {
    if (o.name.empty()) throw Scene_error(where(o) + ": the name is empty");
    auto [it, fresh] = names.emplace(o.name, &o);
    if (!fresh)
      throw Scene_error(where(o) + ": the name is already used by the object at " + it->second->origin);
  }
  if (scene.light_indices().empty())
    throw Scene_error(file + ": the scene has no light (mark at least one object with \"light\": true)");
  for (const Scene_object& o : scene.objects) {
    int below = 0, on = 0;
    for (const Point_3& p : o.shape.vertices) {
      if (p.z() < 0) ++below;
      else if (p.z() == 0) ++on;
    }
    const int n = static_cast<int>(o.shape.vertices.size());
    if (below == n)
      throw Scene_error(where(o) + ": lies on the wrong side of the receiving plane (objects must be on the side of u x v)");
    if (below > 0 || on > 0)
      throw Scene_error(where(o) + ": touches or crosses the receiving plane (" + std::to_string(below) +
                        " vertices below it, " + std::to_string(on) + " on it)");
  }
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    for (std::size_t j = i + 1; j < scene.objects.size(); ++j)
      if (!separate(scene.objects[i].shape, scene.objects[j].shape).disjoint)
        throw Scene_error(where(scene.objects[i]) + " and " + where(scene.objects[j]) +
                          " intersect or touch (objects must be disjoint)");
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
