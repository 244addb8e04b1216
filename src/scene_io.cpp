#include "penumbra/io.h"

#include "json_tree.h"
#include "parallel.h"

#include "penumbra/limits.h"
#include "penumbra/mesh_pieces.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <cstdio>
#include <map>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace penumbra {

using detail::Json_node;

namespace {

constexpr bool host_little = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;

// The contents of the file `path`, at most limits::max_file_bytes; every problem (missing, a
// folder, unreadable, too large, a name too long for the system) goes to `fail(problem)`, which
// must throw.
template <class Fail>
std::string read_bounded(const std::string& path, Fail fail) {
  constexpr std::size_t max_component = 255, max_path = 4095;  // NAME_MAX, PATH_MAX - 1 on Linux
  if (path.size() > max_path)
    fail("has a name of " + std::to_string(path.size()) + " characters, longer than the system's limit of " +
         std::to_string(max_path));
  for (const auto& part : std::filesystem::path(path))
    if (part.native().size() > max_component)
      fail("has a path component of " + std::to_string(part.native().size()) +
           " characters, longer than the system's limit of " + std::to_string(max_component));
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) fail("does not exist");
  if (std::filesystem::is_directory(st)) fail("is a folder, not a file");
  if (std::filesystem::is_regular_file(st)) {
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size > limits::max_file_bytes)
      fail("has " + std::to_string(size) + " bytes, more than the limit of " + std::to_string(limits::max_file_bytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot be opened");
  std::string out;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    out.append(buf, static_cast<std::size_t>(in.gcount()));
    if (out.size() > limits::max_file_bytes)
      fail("has more than the limit of " + std::to_string(limits::max_file_bytes) + " bytes");
  }
  if (in.bad()) fail("cannot be read");
  return out;
}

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
    Rational x;
    try {
      x = parse_rational(n.text);
    } catch (const Error& e) {  // bad input: the only error parse_rational throws
      fail(n, what + ": " + e.what());
    }
    const std::string bad = coordinate_bound_problem(x);
    if (!bad.empty()) fail(n, what + ": " + bad);
    return x;
  }

  Point_3 point(const Json_node& n, const std::string& what) const {
    if (n.kind != Json_node::Kind::array || n.items.size() != 3)
      fail(n, what + ": a point must be an array of 3 numbers [x, y, z]");
    return Point_3(number(n.items[0], what), number(n.items[1], what), number(n.items[2], what));
  }

  Vector_3 vector(const Json_node& n, const std::string& what) const {
    return point(n, what) - CGAL::ORIGIN;
  }

  // A bad coordinate of a mesh file: the message names the file and the line.
  [[noreturn]] void mesh_fail(const Json_node& n, const std::string& what, const std::string& file, long line,
                              const std::string& msg) const {
    fail(n, what + ": mesh file '" + file + "'" + (line > 0 ? " line " + std::to_string(line) : std::string()) +
                ": " + msg);
  }

  Rational mesh_coordinate(const Json_node& n, const std::string& what, const std::string& file, long line,
                           const std::string& t) const {
    try {
      return parse_rational(t);
    } catch (const Error& e) {  // bad input: the only error parse_rational throws
      mesh_fail(n, what, file, line, e.what());
    }
  }

  // A point of a mesh file, checked against the coordinate bounds.
  Point_3 mesh_point(const Json_node& n, const std::string& what, const std::string& file, long line,
                     const Rational& x, const Rational& y, const Rational& z) const {
    for (const Rational* c : {&x, &y, &z}) {
      const std::string bad = coordinate_bound_problem(*c);
      if (!bad.empty()) mesh_fail(n, what, file, line, bad);
    }
    return Point_3(x, y, z);
  }

  // Vertex coordinates of an ASCII OFF or OBJ file, parsed exactly (CGAL's readers go through
  // doubles, which would turn 4.1 into 4.0999999999999996447...). One pass over the text; only
  // the vertices are kept.
  void exact_text_mesh(const std::string& data, bool obj, const Json_node& n, const std::string& what,
                       const std::string& file, std::vector<Point_3>& pts,
                       std::vector<std::vector<std::size_t>>& faces) const {
    std::size_t pos = 0;
    long no = 0;
    std::vector<std::string> tok;
    // The next non-empty line as tokens (comments removed); false at the end of the text.
    auto next_line = [&]() {
      while (pos < data.size()) {
        std::size_t end = data.find('\n', pos);
        if (end == std::string::npos) end = data.size();
        ++no;
        const std::size_t stop =
            static_cast<std::size_t>(std::find(data.begin() + pos, data.begin() + end, '#') - data.begin());
        tok.clear();
        std::size_t i = pos;
        while (i < stop) {
          while (i < stop && std::isspace(static_cast<unsigned char>(data[i]))) ++i;
          std::size_t j = i;
          while (j < stop && !std::isspace(static_cast<unsigned char>(data[j]))) ++j;
          if (j > i) tok.emplace_back(data, i, j - i);
          i = j;
        }
        pos = end + 1;
        if (!tok.empty()) return true;
      }
      return false;
    };
    // A face's vertex index as written (1-based in OBJ, negative = relative; 0-based in OFF).
    auto face_index = [&](const std::string& t, bool one_based) -> std::size_t {
      const std::string s = t.substr(0, t.find('/'));
      const bool neg = !s.empty() && s[0] == '-';
      const std::string d = neg ? s.substr(1) : s;
      if (d.empty() || d.size() > 12 || !std::all_of(d.begin(), d.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); }))
        mesh_fail(n, what, file, no, "bad face vertex index '" + t.substr(0, 40) + "'");
      long i = std::stol(d);
      if (one_based) i = neg ? static_cast<long>(pts.size()) - i : i - 1;
      else if (neg) i = -1;
      if (i < 0 || i >= static_cast<long>(pts.size()))
        mesh_fail(n, what, file, no, "face vertex index '" + t.substr(0, 40) + "' out of range (" + std::to_string(pts.size()) + " vertices so far)");
      return static_cast<std::size_t>(i);
    };
    if (obj) {
      while (next_line()) {
        if (tok[0] == "f") {
          std::vector<std::size_t> f;
          for (std::size_t k = 1; k < tok.size(); ++k) f.push_back(face_index(tok[k], true));
          faces.push_back(std::move(f));
          continue;
        }
        if (tok[0] != "v") continue;
        if (tok.size() < 4) mesh_fail(n, what, file, no, "a vertex needs 3 coordinates");
        const Rational w = tok.size() >= 5 ? mesh_coordinate(n, what, file, no, tok[4]) : Rational(1);
        if (w == 0) mesh_fail(n, what, file, no, "vertex weight 0");
        const std::string bad = coordinate_bound_problem(w);
        if (!bad.empty()) mesh_fail(n, what, file, no, "the weight w: " + bad);
        pts.push_back(mesh_point(n, what, file, no, mesh_coordinate(n, what, file, no, tok[1]) / w,
                                 mesh_coordinate(n, what, file, no, tok[2]) / w,
                                 mesh_coordinate(n, what, file, no, tok[3]) / w));
      }
      return;
    }
    if (!next_line()) mesh_fail(n, what, file, 0, "the file is empty");
    const std::string head = tok[0];
    if (head != "OFF" && head != "COFF" && head != "NOFF" && head != "CNOFF" && head != "STOFF" && head != "STCOFF")
      mesh_fail(n, what, file, no, "'" + head.substr(0, 40) + "' is not an OFF header this reader supports (OFF, COFF, NOFF, CNOFF, STOFF, STCOFF; ASCII)");
    std::vector<std::string> counts(tok.begin() + 1, tok.end());
    if (counts.empty()) {
      if (!next_line()) mesh_fail(n, what, file, 0, "no vertex count");
      counts = tok;
    }
    if (counts[0] == "BINARY")
      mesh_fail(n, what, file, no, "binary OFF is not supported (use ASCII OFF, OBJ, PLY or STL)");
    long nv = -1;
    {
      const std::string& c = counts[0];
      if (c.size() <= 12 && !c.empty() && std::all_of(c.begin(), c.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); }))
        nv = std::stol(c);
      if (nv < 0) mesh_fail(n, what, file, no, "bad vertex count '" + c.substr(0, 40) + "'");
    }
    for (long v = 0; v < nv; ++v) {
      if (!next_line()) mesh_fail(n, what, file, 0, "announces " + counts[0] + " vertices but has only " + std::to_string(v));
      if (tok.size() < 3) mesh_fail(n, what, file, no, "a vertex needs 3 coordinates");
      pts.push_back(mesh_point(n, what, file, no, mesh_coordinate(n, what, file, no, tok[0]),
                               mesh_coordinate(n, what, file, no, tok[1]), mesh_coordinate(n, what, file, no, tok[2])));
    }
    long nf = 0;
    if (counts.size() >= 2) {
      const std::string& c = counts[1];
      if (c.size() > 12 || c.empty() || !std::all_of(c.begin(), c.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); }))
        mesh_fail(n, what, file, 0, "bad face count '" + c.substr(0, 40) + "'");
      nf = std::stol(c);
    }
    for (long f = 0; f < nf; ++f) {
      if (!next_line()) mesh_fail(n, what, file, 0, "announces " + counts[1] + " faces but has only " + std::to_string(f));
      const std::string& c = tok[0];
      long k = -1;
      if (c.size() <= 12 && !c.empty() && std::all_of(c.begin(), c.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); }))
        k = std::stol(c);
      if (k < 0 || static_cast<std::size_t>(k) + 1 > tok.size()) mesh_fail(n, what, file, no, "bad face line (a vertex count, then that many indices)");
      std::vector<std::size_t> fc;
      for (long i = 1; i <= k; ++i) fc.push_back(face_index(tok[static_cast<std::size_t>(i)], false));
      faces.push_back(std::move(fc));
    }
  }

  // A finite binary float or double of a PLY or STL file, as the exact rational it is.
  Rational binary_coordinate(const Json_node& n, const std::string& what, const std::string& file, double d) const {
    if (!std::isfinite(d)) mesh_fail(n, what, file, 0, "a coordinate is not a finite number (NaN or infinity)");
    return Rational(d);
  }

  // Vertices of a PLY file (ASCII, binary little or big endian): the x, y, z properties of the
  // element "vertex". Our own reader: the header is checked in full (CGAL's reader crashes on
  // some malformed headers), values are read as their declared type, as CGAL does (an ASCII
  // "float" is rounded to a float), and every count is checked against the file's size.
  void ply_mesh(const std::string& data, const Json_node& n, const std::string& what, const std::string& file,
                std::vector<Point_3>& pts) const {
    struct Property {
      std::string name;
      int type = 0;        // size in bytes of the value type (1, 2, 4, 8), negative: list
      char kind = 'i';     // 'i' signed, 'u' unsigned, 'f' floating (value type)
      int count_size = 0;  // list: size of the count type
      char count_kind = 'u';
    };
    struct Element {
      std::string name;
      unsigned long long count = 0;
      std::vector<Property> props;
    };
    auto type_of = [](const std::string& t, int& size, char& kind) {
      static const std::map<std::string, std::pair<int, char>> types = {
          {"char", {1, 'i'}},   {"int8", {1, 'i'}},   {"uchar", {1, 'u'}},   {"uint8", {1, 'u'}},
          {"short", {2, 'i'}},  {"int16", {2, 'i'}},  {"ushort", {2, 'u'}},  {"uint16", {2, 'u'}},
          {"int", {4, 'i'}},    {"int32", {4, 'i'}},  {"uint", {4, 'u'}},    {"uint32", {4, 'u'}},
          {"float", {4, 'f'}},  {"float32", {4, 'f'}}, {"double", {8, 'f'}}, {"float64", {8, 'f'}}};
      auto it = types.find(t);
      if (it == types.end()) return false;
      size = it->second.first;
      kind = it->second.second;
      return true;
    };
    // Header: lines up to "end_header".
    std::size_t pos = 0;
    long line = 0;
    auto header_line = [&](std::vector<std::string>& tok) {
      if (pos >= data.size()) mesh_fail(n, what, file, line, "the PLY header has no end_header line");
      std::size_t end = data.find('\n', pos);
      if (end == std::string::npos) end = data.size();
      std::istringstream ls(data.substr(pos, end - pos));
      tok.clear();
      for (std::string t; ls >> t;) tok.push_back(t);
      pos = end + 1;
      ++line;
    };
    std::vector<std::string> tok;
    header_line(tok);
    if (tok.size() != 1 || tok[0] != "ply") mesh_fail(n, what, file, 1, "a PLY file starts with the line 'ply'");
    int format = -1;  // 0 ascii, 1 little endian, 2 big endian
    std::vector<Element> elements;
    for (;;) {
      header_line(tok);
      if (tok.empty() || tok[0] == "comment" || tok[0] == "obj_info") continue;
      if (tok[0] == "end_header") break;
      if (tok[0] == "format") {
        if (format >= 0 || tok.size() != 3) mesh_fail(n, what, file, line, "bad or repeated 'format' line");
        if (tok[1] == "ascii") format = 0;
        else if (tok[1] == "binary_little_endian") format = 1;
        else if (tok[1] == "binary_big_endian") format = 2;
        else mesh_fail(n, what, file, line, "unknown PLY format '" + tok[1].substr(0, 40) + "'");
      } else if (tok[0] == "element") {
        if (tok.size() != 3) mesh_fail(n, what, file, line, "an element line is 'element NAME COUNT'");
        Element e;
        e.name = tok[1];
        const std::string& c = tok[2];
        if (c.empty() || c.size() > 12 || !std::all_of(c.begin(), c.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); }))
          mesh_fail(n, what, file, line, "bad element count '" + c.substr(0, 40) + "'");
        e.count = std::stoull(c);
        // Every element takes at least one byte (binary) or two characters (ASCII) per entry.
        if (e.count > data.size()) mesh_fail(n, what, file, line, "element count " + c + " exceeds what the file can hold");
        elements.push_back(std::move(e));
      } else if (tok[0] == "property") {
        if (elements.empty()) mesh_fail(n, what, file, line, "a property line comes before any element line");
        Property pr;
        if (tok.size() == 5 && tok[1] == "list") {
          char ck;
          if (!type_of(tok[2], pr.count_size, ck) || ck == 'f' || !type_of(tok[3], pr.type, pr.kind))
            mesh_fail(n, what, file, line, "bad list property types");
          pr.count_kind = ck;
          pr.type = -pr.type;
          pr.name = tok[4];
        } else if (tok.size() == 3 && type_of(tok[1], pr.type, pr.kind)) {
          pr.name = tok[2];
        } else {
          mesh_fail(n, what, file, line, "a property line is 'property TYPE NAME' or 'property list TYPE TYPE NAME'");
        }
        elements.back().props.push_back(pr);
      } else {
        mesh_fail(n, what, file, line, "unknown PLY header line '" + tok[0].substr(0, 40) + "'");
      }
    }
    if (format < 0) mesh_fail(n, what, file, line, "the PLY header has no format line");
    const Element* vertex = nullptr;
    std::size_t vertex_index = 0;
    for (std::size_t i = 0; i < elements.size(); ++i)
      if (elements[i].name == "vertex") { vertex = &elements[i]; vertex_index = i; break; }
    if (!vertex) mesh_fail(n, what, file, 0, "no 'vertex' element");
    int ix = -1, iy = -1, iz = -1;
    for (std::size_t k = 0; k < vertex->props.size(); ++k) {
      const Property& pr = vertex->props[k];
      int* slot = pr.name == "x" ? &ix : pr.name == "y" ? &iy : pr.name == "z" ? &iz : nullptr;
      if (!slot) continue;
      if (pr.type < 0) mesh_fail(n, what, file, 0, "vertex property '" + pr.name + "' is a list");
      *slot = static_cast<int>(k);
    }
    if (ix < 0 || iy < 0 || iz < 0) mesh_fail(n, what, file, 0, "the vertex element needs properties x, y and z");
    // Data.
    std::istringstream ascii(format == 0 ? data.substr(pos) : std::string());
    auto read_value = [&](int size, char kind) -> double {
      if (format == 0) {
        std::string t;
        if (!(ascii >> t)) mesh_fail(n, what, file, 0, "the data ends early");
        errno = 0;
        char* end = nullptr;
        double d = 0;
        if (kind == 'f') {
          d = size == 4 ? static_cast<double>(std::strtof(t.c_str(), &end)) : std::strtod(t.c_str(), &end);
        } else {
          const long long v = std::strtoll(t.c_str(), &end, 10);
          d = static_cast<double>(v);
        }
        if (end == t.c_str() || *end != '\0') mesh_fail(n, what, file, 0, "'" + t.substr(0, 40) + "' is not a number");
        return d;
      }
      if (pos + static_cast<std::size_t>(size) > data.size()) mesh_fail(n, what, file, 0, "the data ends early");
      unsigned char b[8];
      std::memcpy(b, data.data() + pos, size);
      pos += size;
      const bool little = format == 1;
      if (little != (host_little)) std::reverse(b, b + size);
      switch (kind) {
        case 'f':
          if (size == 4) { float f; std::memcpy(&f, b, 4); return f; }
          { double d; std::memcpy(&d, b, 8); return d; }
        case 'u':
          switch (size) {
            case 1: return b[0];
            case 2: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
            default: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
          }
        default:
          switch (size) {
            case 1: return static_cast<std::int8_t>(b[0]);
            case 2: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
            default: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
          }
      }
    };
    for (std::size_t e = 0; e <= vertex_index; ++e) {
      const Element& el = elements[e];
      if (el.props.empty()) continue;  // rows of nothing
      for (unsigned long long r = 0; r < el.count; ++r) {
        double xyz[3] = {0, 0, 0};
        for (std::size_t k = 0; k < el.props.size(); ++k) {
          const Property& pr = el.props[k];
          if (pr.type < 0) {
            const double c = read_value(pr.count_size, pr.count_kind);
            if (!(c >= 0) || c > static_cast<double>(data.size()))
              mesh_fail(n, what, file, 0, "a list of element '" + el.name + "' has a bad length");
            for (long long m = 0; m < static_cast<long long>(c); ++m) read_value(-pr.type, pr.kind);
          } else {
            const double v = read_value(pr.type, pr.kind);
            if (e == vertex_index) {
              if (static_cast<int>(k) == ix) xyz[0] = v;
              if (static_cast<int>(k) == iy) xyz[1] = v;
              if (static_cast<int>(k) == iz) xyz[2] = v;
            }
          }
        }
        if (e == vertex_index)
          pts.push_back(mesh_point(n, what, file, 0, binary_coordinate(n, what, file, xyz[0]),
                                   binary_coordinate(n, what, file, xyz[1]), binary_coordinate(n, what, file, xyz[2])));
      }
    }
  }

  // Vertices of an STL file: binary (80-byte header, a 32-bit triangle count, 50 bytes per
  // triangle; recognised by its exact size) or ASCII ("vertex x y z" lines, read as doubles as
  // CGAL does).
  void stl_mesh(const std::string& data, const Json_node& n, const std::string& what, const std::string& file,
                std::vector<Point_3>& pts) const {
    if (data.size() >= 84) {
      std::uint32_t count;
      std::memcpy(&count, data.data() + 80, 4);
      if (!host_little) count = __builtin_bswap32(count);
      if (84 + 50ull * count == data.size()) {
        for (std::uint32_t t = 0; t < count; ++t)
          for (int v = 0; v < 3; ++v) {
            double c[3];
            for (int k = 0; k < 3; ++k) {
              unsigned char b[4];
              std::memcpy(b, data.data() + 84 + 50ull * t + 12 + 12 * v + 4 * k, 4);
              if (!host_little) std::reverse(b, b + 4);
              float f;
              std::memcpy(&f, b, 4);
              c[k] = f;
            }
            pts.push_back(mesh_point(n, what, file, 0, binary_coordinate(n, what, file, c[0]),
                                     binary_coordinate(n, what, file, c[1]), binary_coordinate(n, what, file, c[2])));
          }
        return;
      }
    }
    std::istringstream in(data);
    std::string t;
    if (!(in >> t) || t != "solid")
      mesh_fail(n, what, file, 0, "neither a binary STL file (its size does not match its triangle count) nor an ASCII one (no 'solid')");
    long line = 1;
    std::string l;
    std::getline(in, l);
    while (std::getline(in, l)) {
      ++line;
      std::istringstream ls(l);
      std::string w;
      if (!(ls >> w) || w != "vertex") continue;
      double c[3];
      for (double& x : c) {
        std::string v;
        char* end = nullptr;
        if (!(ls >> v)) mesh_fail(n, what, file, line, "a vertex needs 3 coordinates");
        x = std::strtod(v.c_str(), &end);
        if (end == v.c_str() || *end != '\0') mesh_fail(n, what, file, line, "'" + v.substr(0, 40) + "' is not a number");
      }
      pts.push_back(mesh_point(n, what, file, line, binary_coordinate(n, what, file, c[0]),
                               binary_coordinate(n, what, file, c[1]), binary_coordinate(n, what, file, c[2])));
    }
  }

  // The vertices of a mesh file, and its faces (0-based vertex indices; OFF and OBJ only: PLY
  // and STL meshes are read as vertex lists, hence their hull). `file` is set to the path.
  std::vector<Point_3> mesh_points(const Json_node& n, const std::string& what, std::vector<std::vector<std::size_t>>& faces,
                                   std::string& file_out) const {
    if (n.text.empty()) fail(n, what + ": \"mesh\" is an empty file name");
    if (n.text.find('\0') != std::string::npos) fail(n, what + ": the mesh file name contains a NUL character");
    std::filesystem::path p(n.text);
    if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
    const std::string file = p.string();
    const std::string data = read_bounded(file, [&](const std::string& problem) -> void {
      fail(n, what + ": mesh file '" + file + "' " + problem);
    });
    std::string ext = p.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    std::vector<Point_3> pts;
    if (ext == ".off" || ext == ".obj")
      exact_text_mesh(data, ext == ".obj", n, what, file, pts, faces);
    else if (ext == ".ply")
      ply_mesh(data, n, what, file, pts);
    else if (ext == ".stl")
      stl_mesh(data, n, what, file, pts);
    else
      fail(n, what + ": mesh file '" + file + "': unknown format '" + ext.substr(0, 40) + "' (supported: .off, .obj, .ply, .stl)");
    if (pts.empty()) fail(n, what + ": mesh file '" + file + "' has no vertices");
    file_out = file;
    return pts;
  }
};

}  // namespace

Scene parse_scene(const std::string& text, const std::string& source, const std::string& base_dir) {
  Reader r{source, base_dir};
  Json_node root;
  try {
    root = detail::parse_json(text);
  } catch (const Error& e) {  // bad input: the only error parse_json throws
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
    const Vector_3 n = CGAL::cross_product(scene.plane.u, scene.plane.v);
    if (n == CGAL::NULL_VECTOR)
      r.fail(*pl, "plane: the axes u and v are parallel (or zero), they span no plane");
    // sin^2 of the angle of u and v, exactly, against the limit.
    const Rational sine2 = (n * n) / ((scene.plane.u * scene.plane.u) * (scene.plane.v * scene.plane.v));
    static const Rational min_sine2 = [] {
      const Rational s = parse_rational("1e" + std::to_string(std::lround(std::log10(limits::min_plane_axes_sine))));
      return s * s;
    }();
    if (sine2 < min_sine2) {
      std::ostringstream os;
      os << "plane: the axes u and v are nearly parallel (the sine of their angle is ~" << std::sqrt(to_double(sine2))
         << ", below the limit " << limits::min_plane_axes_sine << ")";
      r.fail(*pl, os.str());
    }
  }
  const Json_node& objs = r.need(root, "objects", Json_node::Kind::array, "scene");
  std::vector<std::vector<Point_3>> points;  // per object, in canonical coordinates
  std::vector<const Json_node*> nodes;
  std::vector<std::string> whats;
  std::vector<bool> is_piece;  // a piece of a split mesh: convex by construction, no hull warning
  std::size_t total_points = 0;
  // Meshes already split in this scene, by their vertices and faces: an object that names the
  // same mesh again (a room of equal chairs) reuses the exact split instead of another Nef
  // decomposition (5,000 objects naming one L-shaped mesh took more than 20 s; a fuzz_cli case).
  struct Split_mesh_seen {
    std::vector<Point_3> vertices;
    std::vector<std::vector<std::size_t>> faces;
    Mesh_split split;
  };
  std::vector<Split_mesh_seen> meshes_seen;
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
    // One mesh may give several objects (mesh_pieces.h): (name, what, world points) each.
    std::vector<std::vector<Point_3>> worlds(1);
    std::vector<std::string> names{so.name}, piece_whats{what};
    bool pieces = false;
    if (vs) {
      if (vs->kind != Json_node::Kind::array) r.fail(*vs, what + ": \"vertices\" must be an array of points");
      for (std::size_t k = 0; k < vs->items.size(); ++k)
        worlds[0].push_back(r.point(vs->items[k], what + " vertex " + std::to_string(k)));
    } else {
      if (mesh->kind != Json_node::Kind::string) r.fail(*mesh, what + ": \"mesh\" must be a file name");
      std::vector<std::vector<std::size_t>> faces;
      std::string file;
      worlds[0] = r.mesh_points(*mesh, what, faces, file);
      Mesh_split split;
      const auto seen = std::find_if(meshes_seen.begin(), meshes_seen.end(), [&](const Split_mesh_seen& m) {
        return m.faces == faces && m.vertices == worlds[0];
      });
      if (seen != meshes_seen.end()) {
        split = seen->split;
      } else {
        try {
          split = split_mesh(worlds[0], faces);
        } catch (const Error& e) {
          if (e.kind() != Error_kind::bad_input) throw;
          r.fail(*mesh, what + ": mesh file '" + file + "': " + e.what());
        }
        if (!faces.empty()) meshes_seen.push_back({worlds[0], faces, split});
      }
      if (split.kind != Mesh_kind::hull) {
        pieces = true;
        worlds = std::move(split.pieces);
        names.clear();
        piece_whats.clear();
        for (std::size_t k = 0; k < worlds.size(); ++k) {
          names.push_back(so.name + "#" + std::to_string(k));
          piece_whats.push_back("object '" + names.back() + "' (" + (split.kind == Mesh_kind::closed ? "convex" : "flat") +
                                " piece " + std::to_string(k) + " of mesh '" + so.name + "' from " + file + ")");
        }
      }
    }
    for (std::size_t k = 0; k < worlds.size(); ++k) {
      total_points += worlds[k].size();
      if (total_points > limits::max_scene_points)
        r.fail(o, what + ": the scene has more than " + std::to_string(limits::max_scene_points) +
                      " points (the limit; this object brings the count to " + std::to_string(total_points) + ")");
      std::vector<Point_3> pts;
      pts.reserve(worlds[k].size());
      for (const Point_3& p : worlds[k]) pts.push_back(scene.plane.to_canonical(p));
      points.push_back(std::move(pts));
      nodes.push_back(&o);
      whats.push_back(piece_whats[k]);
      is_piece.push_back(pieces);
      Scene_object piece = so;
      piece.name = names[k];
      scene.objects.push_back(std::move(piece));
    }
  }
  // The exact hulls, one object per core; failures and warnings reported in the objects' order.
  std::vector<std::string> hull_error(points.size());
  detail::parallel_for(points.size(), [&](std::size_t i) {
    try {
      scene.objects[i].shape = make_polytope(points[i]);
    } catch (const Error& e) {
      if (e.kind() != Error_kind::bad_input) throw;  // a broken hull invariant stays internal
      hull_error[i] = e.what();
    }
  });
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!hull_error[i].empty())
      r.fail(*nodes[i], whats[i] + ": " + hull_error[i] + " (an object needs at least 3 non-collinear points)");
    const Scene_object& so = scene.objects[i];
    if (so.shape.points_not_extreme > 0 && !is_piece[i])
      scene.warnings.push_back(so.origin + ": warning: " + whats[i] + ": " + std::to_string(so.shape.points_not_extreme) +
                               " of its " + std::to_string(points[i].size()) +
                               " points are not in convex position (inside the hull, on a face or an edge, or repeated); using their convex hull");
  }
  scene.contacts = validate_scene(scene);
  scene.resting = resting_objects(scene);
  return scene;
}

Scene read_scene(const std::string& path) {
  if (path.find('\0') != std::string::npos)
    throw Scene_error("the scene file name contains a NUL character: '" + path.substr(0, path.find('\0')) + "...'");
  if (path.empty()) throw Scene_error("the scene file name is empty");
  const std::string text = read_bounded(path, [&](const std::string& problem) -> void {
    throw Scene_error(path + ": cannot open the scene file: it " + problem);
  });
  std::string base = std::filesystem::path(path).parent_path().string();
  if (base.empty()) base = ".";
  return parse_scene(text, path, base);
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


}  // namespace penumbra
