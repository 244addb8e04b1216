#include "penumbra/io.h"

#include "json_tree.h"
#include "parallel.h"

#include <CGAL/IO/polygon_soup_io.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace penumbra {

using detail::Json_node;

namespace {

struct Reader {
  std::string source;
  std::string base_dir;

  [[noreturn]] void fail(const Json_node& at, const std::string& msg) const {
    throw Scene_error(source + ":" + std::to_string(at.line) + ": " + msg);
  }

  void only_keys(const Json_node& obj, const std::set<std::string>& allowed, const std::string& what) const {
    for (const auto& [k, v] : obj.members)
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(v, what + ": unknown key \"" + k + "\" (allowed: " + list + ")");
      }
  }

  const Json_node& need(const Json_node& obj, const std::string& key, Json_node::Kind kind,
                        const std::string& what) const {
    const Json_node* n = obj.get(key);
    if (!n) fail(obj, what + ": missing \"" + key + "\"");
    if (n->kind != kind)
      fail(*n, what + ": \"" + key + "\" must be " + detail::kind_name(kind) + ", not " + detail::kind_name(n->kind));
    return *n;
  }

  Rational number(const Json_node& n, const std::string& what) const {
    if (n.kind != Json_node::Kind::number && n.kind != Json_node::Kind::string)
      fail(n, what + ": expected a number, found " + std::string(detail::kind_name(n.kind)));
    try {
      return parse_rational(n.text);
    } catch (const std::invalid_argument& e) {
      fail(n, what + ": " + e.what());
    }
  }

  Point_3 point(const Json_node& n, const std::string& what) const {
    if (n.kind != Json_node::Kind::array || n.items.size() != 3)
      fail(n, what + ": a point must be an array of 3 numbers [x, y, z]");
    return Point_3(number(n.items[0], what), number(n.items[1], what), number(n.items[2], what));
  }

  Vector_3 vector(const Json_node& n, const std::string& what) const {
    return point(n, what) - CGAL::ORIGIN;
  }

  // Vertex coordinates of an ASCII OFF or OBJ file, parsed exactly (CGAL's readers go through
  // doubles, which would turn 4.1 into 4.0999999999999996447...). Returns false for another
  // format (binary OFF, 4OFF/nOFF, PLY, STL, ...), which then goes through CGAL's readers.
  bool exact_text_mesh(const std::filesystem::path& p, const Json_node& n, const std::string& what,
                       std::vector<Point_3>& pts) const {
    std::string ext = p.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".off" && ext != ".obj") return false;
    std::ifstream in(p);
    if (!in) fail(n, what + ": cannot open mesh file '" + p.string() + "'");
    std::vector<std::vector<std::string>> lines;  // non-empty lines as tokens, comments removed
    std::vector<int> line_no;
    std::string line;
    int no = 0;
    while (std::getline(in, line)) {
      ++no;
      const auto hash = line.find('#');
      if (hash != std::string::npos) line = line.substr(0, hash);
      std::istringstream ls(line);
      std::vector<std::string> tok;
      for (std::string t; ls >> t;) tok.push_back(t);
      if (!tok.empty()) {
        lines.push_back(std::move(tok));
        line_no.push_back(no);
      }
    }
    auto coord = [&](const std::string& t, int ln) {
      try {
        return parse_rational(t);
      } catch (const std::invalid_argument& e) {
        fail(n, what + ": mesh file '" + p.string() + "' line " + std::to_string(ln) + ": " + e.what());
      }
    };
    if (ext == ".obj") {
      for (std::size_t i = 0; i < lines.size(); ++i) {
        const auto& t = lines[i];
        if (t[0] != "v") continue;
        if (t.size() < 4) fail(n, what + ": mesh file '" + p.string() + "' line " + std::to_string(line_no[i]) + ": a vertex needs 3 coordinates");
        Rational w = t.size() >= 5 ? coord(t[4], line_no[i]) : Rational(1);
        if (w == 0) fail(n, what + ": mesh file '" + p.string() + "' line " + std::to_string(line_no[i]) + ": vertex weight 0");
        pts.emplace_back(coord(t[1], line_no[i]) / w, coord(t[2], line_no[i]) / w, coord(t[3], line_no[i]) / w);
      }
      return true;
    }
    if (lines.empty()) return false;
    const std::string& head = lines[0][0];
    if (head != "OFF" && head != "COFF" && head != "NOFF" && head != "CNOFF" && head != "STOFF" && head != "STCOFF")
      return false;
    std::vector<std::string> counts(lines[0].begin() + 1, lines[0].end());
    std::size_t next = 1;
    if (counts.empty()) {
      if (lines.size() < 2) fail(n, what + ": mesh file '" + p.string() + "' has no vertex count");
      if (lines[1][0] == "BINARY") return false;
      counts = lines[1];
      next = 2;
    }
    if (counts[0] == "BINARY") return false;
    long nv = 0;
    try {
      nv = std::stol(counts[0]);
    } catch (const std::exception&) {
      fail(n, what + ": mesh file '" + p.string() + "': bad vertex count '" + counts[0] + "'");
    }
    if (nv < 0 || next + static_cast<std::size_t>(nv) > lines.size())
      fail(n, what + ": mesh file '" + p.string() + "' announces " + counts[0] + " vertices but has fewer lines");
    for (long v = 0; v < nv; ++v) {
      const auto& t = lines[next + v];
      const int ln = line_no[next + v];
      if (t.size() < 3) fail(n, what + ": mesh file '" + p.string() + "' line " + std::to_string(ln) + ": a vertex needs 3 coordinates");
      pts.emplace_back(coord(t[0], ln), coord(t[1], ln), coord(t[2], ln));
    }
    return true;
  }

  std::vector<Point_3> mesh_points(const Json_node& n, const std::string& what) const {
    std::filesystem::path p(n.text);
    if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
    if (!std::filesystem::exists(p)) fail(n, what + ": mesh file '" + p.string() + "' does not exist");
    std::vector<Point_3> pts;
    if (!exact_text_mesh(p, n, what, pts)) {
      std::vector<std::vector<std::size_t>> polys;
      bool ok = false;
      try {
        ok = CGAL::IO::read_polygon_soup(p.string(), pts, polys, CGAL::parameters::verbose(false));
      } catch (const std::exception& e) {
        fail(n, what + ": cannot read mesh file '" + p.string() + "': " + e.what());
      }
      if (!ok) fail(n, what + ": cannot read mesh file '" + p.string() + "' (OFF, OBJ and PLY are supported)");
    }
    if (pts.empty()) fail(n, what + ": mesh file '" + p.string() + "' has no vertices");
    return pts;
  }
};

}  // namespace

Scene parse_scene(const std::string& text, const std::string& source, const std::string& base_dir) {
  Reader r{source, base_dir};
  Json_node root;
  try {
    root = detail::parse_json(text);
  } catch (const std::runtime_error& e) {
    throw Scene_error(source + ": malformed JSON: " + e.what());
  }
  if (root.kind != Json_node::Kind::object) r.fail(root, "the scene must be a JSON object");
  r.only_keys(root, {"comment", "plane", "objects"}, "scene");
  Scene scene;
  scene.source = source;
  if (const Json_node* pl = root.get("plane")) {
    if (pl->kind != Json_node::Kind::object) r.fail(*pl, "\"plane\" must be an object");
    r.only_keys(*pl, {"comment", "origin", "u", "v"}, "plane");
    if (const Json_node* o = pl->get("origin")) scene.plane.origin = r.point(*o, "plane origin");
    if (const Json_node* u = pl->get("u")) scene.plane.u = r.vector(*u, "plane u");
    if (const Json_node* v = pl->get("v")) scene.plane.v = r.vector(*v, "plane v");
    if (CGAL::cross_product(scene.plane.u, scene.plane.v) == CGAL::NULL_VECTOR)
      r.fail(*pl, "plane: the axes u and v are parallel (or zero), they span no plane");
  }
  const Json_node& objs = r.need(root, "objects", Json_node::Kind::array, "scene");
  std::vector<std::vector<Point_3>> points;  // per object, in canonical coordinates
  std::vector<const Json_node*> nodes;
  std::vector<std::string> whats;
  for (std::size_t i = 0; i < objs.items.size(); ++i) {
    const Json_node& o = objs.items[i];
    const std::string idx = "object #" + std::to_string(i + 1);
    if (o.kind != Json_node::Kind::object) r.fail(o, idx + ": must be an object");
    const Json_node* nm = o.get("name");
    if (!nm) r.fail(o, idx + ": missing \"name\"");
    if (nm->kind != Json_node::Kind::string) r.fail(*nm, idx + ": \"name\" must be a string");
    const std::string what = "object '" + nm->text + "'";
    r.only_keys(o, {"comment", "name", "light", "vertices", "mesh"}, what);
    Scene_object so;
    so.name = nm->text;
    so.origin = source + ":" + std::to_string(o.line);
    if (const Json_node* l = o.get("light")) {
      if (l->kind != Json_node::Kind::boolean) r.fail(*l, what + ": \"light\" must be true or false");
      so.light = l->boolean;
    }
    const Json_node* vs = o.get("vertices");
    const Json_node* mesh = o.get("mesh");
    if (vs && mesh) r.fail(o, what + ": give either \"vertices\" or \"mesh\", not both");
    if (!vs && !mesh) r.fail(o, what + ": missing \"vertices\" (or \"mesh\")");
    std::vector<Point_3> world;
    if (vs) {
      if (vs->kind != Json_node::Kind::array) r.fail(*vs, what + ": \"vertices\" must be an array of points");
      for (std::size_t k = 0; k < vs->items.size(); ++k)
        world.push_back(r.point(vs->items[k], what + " vertex " + std::to_string(k)));
    } else {
      if (mesh->kind != Json_node::Kind::string) r.fail(*mesh, what + ": \"mesh\" must be a file name");
      world = r.mesh_points(*mesh, what);
    }
    std::vector<Point_3> pts;
    pts.reserve(world.size());
    for (const Point_3& p : world) pts.push_back(scene.plane.to_canonical(p));
    points.push_back(std::move(pts));
    nodes.push_back(&o);
    whats.push_back(what);
    scene.objects.push_back(std::move(so));
  }
  // The exact hulls, one object per core; failures and warnings reported in the objects' order.
  std::vector<std::string> hull_error(points.size());
  detail::parallel_for(points.size(), [&](std::size_t i) {
    try {
      scene.objects[i].shape = make_polytope(points[i]);
    } catch (const std::invalid_argument& e) {
      hull_error[i] = e.what();
    }
  });
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!hull_error[i].empty())
      r.fail(*nodes[i], whats[i] + ": " + hull_error[i] + " (an object needs at least 3 non-collinear points)");
    const Scene_object& so = scene.objects[i];
    if (so.shape.points_not_extreme > 0)
      scene.warnings.push_back(so.origin + ": warning: " + whats[i] + ": " + std::to_string(so.shape.points_not_extreme) +
                               " of its " + std::to_string(points[i].size()) +
                               " points are not in convex position (inside the hull, on a face or an edge, or repeated); using their convex hull");
  }
  validate_scene(scene);
  return scene;
}

Scene read_scene(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Scene_error(path + ": cannot open the scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string base = std::filesystem::path(path).parent_path().string();
  if (base.empty()) base = ".";
  return parse_scene(ss.str(), path, base);
}

std::string scene_to_json(const Scene& scene) {
  std::ostringstream os;
  auto q = [](const Rational& r) { return "\"" + to_string(r) + "\""; };
  auto pt = [&](const Point_3& p) { return "[" + q(p.x()) + ", " + q(p.y()) + ", " + q(p.z()) + "]"; };
  os << "{\n  \"plane\": {\"origin\": " << pt(scene.plane.origin) << ", \"u\": " << pt(CGAL::ORIGIN + scene.plane.u)
     << ", \"v\": " << pt(CGAL::ORIGIN + scene.plane.v) << "},\n  \"objects\": [";
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Scene_object& o = scene.objects[i];
    os << (i ? ",\n" : "\n") << "    {\"name\": \"" << o.name << "\", \"light\": " << (o.light ? "true" : "false")
       << ", \"vertices\": [";
    for (std::size_t k = 0; k < o.shape.vertices.size(); ++k)
      os << (k ? ", " : "") << pt(scene.plane.to_world(o.shape.vertices[k]));
    os << "]}";
  }
  os << "\n  ]\n}\n";
  return os.str();
}

void write_file_atomically(const std::string& path, const std::string& contents) {
  std::filesystem::path target(path);
  std::filesystem::path dir = target.parent_path();
  if (dir.empty()) dir = ".";
  std::string tmpl = (dir / (".tmp." + target.filename().string() + ".XXXXXX")).string();
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  const int fd = mkstemp(buf.data());
  if (fd < 0) throw Output_error(path + ": cannot create a temporary file in '" + dir.string() + "'");
  const std::string tmp(buf.data());
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  std::size_t done = 0;
  while (done < contents.size()) {
    const ssize_t w = ::write(fd, contents.data() + done, contents.size() - done);
    if (w <= 0) {
      ::close(fd);
      std::remove(tmp.c_str());
      throw Output_error(path + ": write failed");
    }
    done += static_cast<std::size_t>(w);
  }
  if (::close(fd) != 0 || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw Output_error(path + ": cannot write the file");
  }
}

}  // namespace penumbra
