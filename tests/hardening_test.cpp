// Hardening (issue 14): every bad scene, mesh or number is a bad-input error with a message that
// names the file, the object and the bound; nothing crashes, nothing runs away. Deep or huge
// inputs are generated here, never stored.
#include "json_tree.h"
#include "penumbra/arrangements.h"
#include "penumbra/error.h"
#include "penumbra/generate.h"
#include "penumbra/io.h"
#include "penumbra/limits.h"
#include "penumbra/pipeline.h"
#include "penumbra/traces.h"
#include "penumbra/view.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>

using namespace penumbra;
using penumbra::testing::expect_error_kind;

namespace {

// The message of the Scene_error of parse_scene(text), or "(no error)"; fails the test on any
// other exception type.
std::string scene_error(const std::string& text, const std::string& base_dir = ".") {
  try {
    parse_scene(text, "t.json", base_dir);
  } catch (const Scene_error& e) {
    EXPECT_EQ(e.kind(), Error_kind::bad_input);
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a Scene_error: " << e.what();
    return e.what();
  }
  return "(no error)";
}

void expect_has(const std::string& msg, std::initializer_list<const char*> parts) {
  for (const char* p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "missing '" << p << "' in: " << msg;
}

const char* kLight = R"({"name": "L", "light": true, "vertices": [[0, 0, 10], [1, 0, 10], [0, 1, 10]]})";

// A scene with the light and one occluder given by `occluder` (a JSON object).
std::string with_occluder(const std::string& occluder) {
  return std::string(R"({"objects": [)") + kLight + ", " + occluder + "]}";
}

std::string write(const std::string& dir, const std::string& name, const std::string& contents) {
  const std::string p = dir + "/" + name;
  std::ofstream(p, std::ios::binary) << contents;
  return p;
}

// The scene of one light and one occluder read from the mesh file `name` of `dir`.
std::string mesh_error(const std::string& dir, const std::string& name) {
  return scene_error(with_occluder(R"({"name": "M", "mesh": ")" + name + "\"}"), dir);
}

std::string binary_stl(const std::vector<std::array<float, 9>>& triangles) {
  std::string s(80, ' ');
  const std::uint32_t n = static_cast<std::uint32_t>(triangles.size());
  s.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : triangles) {
    const float normal[3] = {0, 0, 1};
    s.append(reinterpret_cast<const char*>(normal), 12);
    s.append(reinterpret_cast<const char*>(t.data()), 36);
    s.append(2, '\0');
  }
  return s;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST(Hardening, SceneAndOutputErrorsAreBadInputErrors) {
  const Scene_error s("x");
  const Output_error o("y");
  const Error& es = s;
  const Error& eo = o;
  EXPECT_EQ(es.kind(), Error_kind::bad_input);
  EXPECT_EQ(eo.kind(), Error_kind::bad_input);
  EXPECT_STREQ(es.what(), "x");
  EXPECT_STREQ(eo.what(), "y");
}

TEST(Hardening, DeeplyNestedJsonIsRefusedWithoutCrashing) {
  // The Python path: parse_scene("[" * 10**6 + "]" * 10**6).
  const std::size_t deep = 1000000;
  const std::string text = std::string(deep, '[') + std::string(deep, ']');
  expect_has(scene_error(text), {"t.json", "malformed JSON", "nested more than 64 levels"});
  // As a value inside a scene, and unterminated.
  const std::string inner = std::string(500000, '[') + std::string(500000, ']');
  expect_has(scene_error(R"({"objects": [{"name": "O", "comment": )" + inner + "}]}"), {"nested more than"});
  expect_has(scene_error(std::string(500000, '[')), {"t.json", "malformed JSON"});
  expect_has(scene_error(std::string(500000, '{')), {"t.json", "malformed JSON"});
}

TEST(Hardening, JsonDepthLimitIsExact) {
  const int d = limits::max_json_depth;
  EXPECT_NO_THROW(detail::parse_json(std::string(d, '[') + std::string(d, ']')));
  expect_error_kind([&] { detail::parse_json(std::string(d + 1, '[') + std::string(d + 1, ']')); }, Error_kind::bad_input);
}

TEST(Hardening, DeepJsonTreeIsDestroyedWithoutRecursion) {
  // A tree deeper than any stack (built by hand: the parser never builds one).
  detail::Json_node root;
  detail::Json_node* at = &root;
  for (int i = 0; i < 1000000; ++i) {
    at->kind = detail::Json_node::Kind::array;
    at->items.emplace_back();
    at = &at->items.back();
  }
  detail::Json_node moved = std::move(root);
  EXPECT_EQ(moved.items.size(), 1u);
}  // both destroyed here

TEST(Hardening, LongNumbersAreRefusedQuickly) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string digits = "0." + std::string(3998, '7');
  expect_has(scene_error(with_occluder(R"({"name": "O", "vertices": [[)" + digits + R"(, 0, 5], [1, 0, 5], [0, 1, 5]]})")),
             {"t.json:1:", "object 'O' vertex 0", "4000 characters", "limit of 128"});
  expect_has(scene_error(with_occluder(R"({"name": "O", "vertices": [["7)" + digits + R"(", 0, 5], [1, 0, 5], [0, 1, 5]]})")),
             {"t.json:1:", "object 'O' vertex 0", "4001 characters", "limit of 128"});
  // A JSON number beyond the range of doubles is refused by the JSON parser, with a short message.
  const std::string msg = scene_error(with_occluder(R"({"name": "O", "vertices": [[)" + std::string(4000, '7') +
                                                    R"(, 0, 5], [1, 0, 5], [0, 1, 5]]})"));
  expect_has(msg, {"t.json", "malformed JSON", "number overflow"});
  EXPECT_LT(msg.size(), 400u) << msg;
  expect_error_kind([&] { parse_rational(std::string(limits::max_number_length + 1, '1')); }, Error_kind::bad_input,
                    "is longer than the limit");
  EXPECT_NO_THROW(parse_rational("0." + std::string(limits::max_number_length - 2, '1')));
  EXPECT_LT(seconds_since(t0), 2.0);
}

TEST(Hardening, HugeExponentsAreRefusedQuickly) {
  const auto t0 = std::chrono::steady_clock::now();
  expect_error_kind([] { parse_rational("1e-99999"); }, Error_kind::bad_input, "too large or too small");
  expect_error_kind([] { parse_rational("1e99999"); }, Error_kind::bad_input, "too large or too small");
  expect_error_kind([] { parse_rational("1e-00000000099999"); }, Error_kind::bad_input, "too large or too small");
  EXPECT_EQ(parse_rational("0e-99999"), Rational(0));
  EXPECT_EQ(parse_rational("1e-0000000001"), Rational(1, 10));
  // 1,000 objects with 1e-99999 coordinates: refused at the first one, at once.
  std::string objs = kLight;
  for (int i = 0; i < 1000; ++i)
    objs += R"(, {"name": "O)" + std::to_string(i) + R"(", "vertices": [[1e-99999, 0, 5], [1, 0, 5], [0, 1, 5]]})";
  expect_has(scene_error(R"({"objects": [)" + objs + "]}"), {"object 'O0' vertex 0", "too large or too small"});
  EXPECT_LT(seconds_since(t0), 2.0);
}

TEST(Hardening, CoordinateMagnitudesAreBounded) {
  auto occ = [](const std::string& c) {
    return with_occluder(R"({"name": "O", "vertices": [[)" + c + R"(, 0, 5], [1, 0, 5], [0, 1, 5]]})");
  };
  expect_has(scene_error(occ("1e16")), {"t.json:1:", "object 'O' vertex 0", "larger in magnitude than the limit 1e15"});
  expect_has(scene_error(occ("-1e16")), {"object 'O' vertex 0", "limit 1e15"});
  expect_has(scene_error(occ("1e-16")), {"object 'O' vertex 0", "smaller in magnitude than the limit 1e-15"});
  expect_has(scene_error(occ("\"1/10000000000000001\"")), {"limit 1e-15"});
  expect_has(scene_error(occ("1e-300")), {"limit 1e-15"});
  // The bounds themselves are accepted (they are exact decimals, not doubles).
  EXPECT_EQ(coordinate_bound_problem(parse_rational("1e15")), "");
  EXPECT_EQ(coordinate_bound_problem(parse_rational("-1e-15")), "");
  EXPECT_EQ(coordinate_bound_problem(Rational(0)), "");
  EXPECT_NE(coordinate_bound_problem(parse_rational("1000000000000000.1")), "");
  // The plane's frame.
  expect_has(scene_error(R"({"plane": {"v": [1.2e29, 1, 0]}, "objects": [)" + std::string(kLight) + "]}"),
             {"plane v", "limit 1e15"});
  expect_has(scene_error(R"({"plane": {"origin": [0, 0, 1e-20]}, "objects": [)" + std::string(kLight) + "]}"),
             {"plane origin", "limit 1e-15"});
  // A frame whose canonical coordinates leave the range.
  expect_has(scene_error(R"({"plane": {"u": [1e-15, 0, 0], "v": [0, 1e-15, 0]}, "objects": [)" + std::string(kLight) + "]}"),
             {"object 'L'", "frame of the receiving plane", "limit 1e15"});
  // A sheared frame.
  expect_has(scene_error(R"({"plane": {"u": [1, 0, 0], "v": [1e12, 1, 0]}, "objects": [)" + std::string(kLight) + "]}"),
             {"t.json:1:", "nearly parallel", "1e-12", "limit 1e-06"});
  EXPECT_EQ(scene_error(R"({"plane": {"u": [1, 0, 0], "v": [1e5, 1, 0]}, "objects": [)" + std::string(kLight) + "]}"),
            "(no error)");
}

TEST(Hardening, LightNamedStarAndControlCharactersInNamesAreRefused) {
  expect_has(scene_error(R"({"objects": [{"name": "*", "light": true, "vertices": [[0, 0, 10], [1, 0, 10], [0, 1, 10]]}]})"),
             {"object '*'", "must not be named '*'", "combined"});
  expect_has(scene_error(with_occluder(R"({"name": "a\nb", "vertices": [[0, 0, 5], [1, 0, 5], [0, 1, 5]]})")),
             {"control character", "0x0a"});
  expect_has(scene_error(with_occluder(R"({"name": "tab\there", "vertices": [[0, 0, 5], [1, 0, 5], [0, 1, 5]]})")),
             {"control character"});
  expect_has(scene_error(with_occluder(R"({"name": "nul\u0000", "vertices": [[0, 0, 5], [1, 0, 5], [0, 1, 5]]})")),
             {"control character", "0x00"});
  // An occluder may be called '*' (only lights name layers); spaces and UTF-8 are fine.
  EXPECT_EQ(scene_error(with_occluder(R"({"name": "*", "vertices": [[0, 0, 5], [1, 0, 5], [0, 1, 5]]})")), "(no error)");
  EXPECT_EQ(scene_error(with_occluder(R"({"name": "Mauer süd", "vertices": [[0, 0, 5], [1, 0, 5], [0, 1, 5]]})")),
            "(no error)");
}

// Names are at most limits::max_name_length bytes (a light named with 100,000 characters and
// 20,000 points made `classify` build a 2 GB output: std::bad_alloc under 4 GB, a fuzz_cli case).
// The message shows the first 40 bytes, not the whole name, cut between UTF-8 characters.
TEST(Hardening, LongNamesAreRefusedWithAShortMessage) {
  const auto occluder_named = [](const std::string& name) {
    return with_occluder(R"({"name": ")" + name + R"(", "vertices": [[0, 0, 5], [1, 0, 5], [0, 1, 5]]})");
  };
  const auto contains = [](const std::string& msg, const std::string& part) {
    EXPECT_NE(msg.find(part), std::string::npos) << "missing '" << part << "' in: " << msg;
  };
  EXPECT_EQ(scene_error(occluder_named(std::string(limits::max_name_length, 'n'))), "(no error)");
  const std::string msg = scene_error(occluder_named(std::string(100000, 'n')));
  contains(msg, "100000 bytes, more than the limit 256");
  contains(msg, "object '" + std::string(40, 'n') + "...'");
  EXPECT_LT(msg.size(), 400u) << msg.size();
  // 39 ASCII bytes, then 'ü' (0xC3 0xBC) straddling byte 40: the cut keeps whole characters.
  std::string u(39, 'a');
  for (int i = 0; i < 150; ++i) u += "\xc3\xbc";
  contains(scene_error(occluder_named(u)), "object '" + std::string(39, 'a') + "...'");
}

TEST(Hardening, PlyHeaderIsCheckedBeforeReading) {
  const std::string dir = penumbra::testing::temp_dir();
  write(dir, "a.ply", "ply\nformat ascii 1.0\nproperty float x\nelement vertex 1\nend_header\n0\n");
  expect_has(mesh_error(dir, "a.ply"), {"object 'M'", "a.ply", "property line comes before any element"});
  write(dir, "b.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nend_header\n");
  expect_has(mesh_error(dir, "b.ply"), {"x, y and z"});
  write(dir, "c.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n");
  expect_has(mesh_error(dir, "c.ply"), {"end_header"});
  write(dir, "d.ply", "ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n");
  expect_has(mesh_error(dir, "d.ply"), {"element count"});
  write(dir, "e.ply", "ply\nformat ascii 1.0\nelement face 1\nproperty list uint int vertex_indices\nelement vertex 3\n"
                      "property float x\nproperty float y\nproperty float z\nend_header\n4000000000 1 2 3\n");
  expect_has(mesh_error(dir, "e.ply"), {"bad length"});
  write(dir, "f.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                      "end_header\n0 0 5\n1 0 5\nnan 1 5\n");
  expect_has(mesh_error(dir, "f.ply"), {"not a finite number"});
  write(dir, "g.ply", "");
  expect_has(mesh_error(dir, "g.ply"), {"g.ply"});
}

TEST(Hardening, PlyReaderReadsAsciiAndBinary) {
  const std::string dir = penumbra::testing::temp_dir();
  const double v[4][3] = {{3, 0.5, 6}, {4.25, 0.5, 6}, {3, 1.75, 6}, {3.5, 0.75, 7.5}};
  std::string bin = "ply\nformat binary_little_endian 1.0\ncomment c\nelement vertex 4\nproperty double x\n"
                    "property double y\nproperty double z\nproperty uchar red\nelement face 0\n"
                    "property list uchar int vertex_indices\nend_header\n";
  for (const auto& p : v) {
    bin.append(reinterpret_cast<const char*>(p), 24);
    bin.push_back('\x07');
  }
  write(dir, "bin.ply", bin);
  std::string big = "ply\nformat binary_big_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                    "property float z\nend_header\n";
  for (const auto& p : v)
    for (double c : p) {
      const float f = static_cast<float>(c);
      char b[4];
      std::memcpy(b, &f, 4);
      std::reverse(b, b + 4);
      big.append(b, 4);
    }
  write(dir, "big.ply", big);
  std::filesystem::copy_file(penumbra::testing::data("mesh_tetra.ply"), dir + "/ascii.ply");
  for (const char* f : {"bin.ply", "big.ply", "ascii.ply"}) {
    const Scene s = parse_scene(with_occluder(std::string(R"({"name": "M", "mesh": ")") + f + "\"}"), "t.json", dir);
    const Polytope& P = s.objects[1].shape;
    ASSERT_EQ(P.vertices.size(), 4u) << f;
    EXPECT_EQ(P.vertices[1], Point_3(Rational(17, 4), Rational(1, 2), 6)) << f;
  }
}

TEST(Hardening, StlWithNonFiniteFloatsIsRefused) {
  const std::string dir = penumbra::testing::temp_dir();
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  write(dir, "nan.stl", binary_stl({{0, 0, 5, 1, 0, 5, 0, nan, 5}}));
  expect_has(mesh_error(dir, "nan.stl"), {"object 'M'", "nan.stl", "not a finite number"});
  write(dir, "inf.stl", binary_stl({{0, 0, 5, 1, 0, 5, 0, 1, -inf}}));
  expect_has(mesh_error(dir, "inf.stl"), {"not a finite number"});
  write(dir, "ascii.stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 5\nvertex 1 0 5\nvertex 0 1 inf\nendloop\nendfacet\nendsolid s\n");
  expect_has(mesh_error(dir, "ascii.stl"), {"not a finite number"});
  write(dir, "junk.stl", "not an stl");
  expect_has(mesh_error(dir, "junk.stl"), {"neither a binary STL"});
  // Valid files, binary and ASCII.
  write(dir, "ok.stl", binary_stl({{0, 0, 5, 1, 0, 5, 0, 1, 5}, {0, 0, 5, 1, 0, 5, 0, 0, 6}}));
  write(dir, "ok_ascii.stl", "solid s\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 5\n  vertex 1 0 5\n  vertex 0 1 5\n"
                             " endloop\nendfacet\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 5\n  vertex 1 0 5\n"
                             "  vertex 0 0 6\n endloop\nendfacet\nendsolid s\n");
  for (const char* f : {"ok.stl", "ok_ascii.stl"}) {
    const Scene s = parse_scene(with_occluder(std::string(R"({"name": "M", "mesh": ")") + f + "\"}"), "t.json", dir);
    EXPECT_EQ(s.objects[1].shape.vertices.size(), 4u) << f;
  }
}

TEST(Hardening, ObjAndOffNumbersAreBounded) {
  const std::string dir = penumbra::testing::temp_dir();
  const auto t0 = std::chrono::steady_clock::now();
  write(dir, "w.obj", "v 0 0 5 1e99999\nv 1 0 5\nv 0 1 5\n");
  expect_has(mesh_error(dir, "w.obj"), {"object 'M'", "w.obj' line 1", "too large or too small"});
  write(dir, "w2.obj", "v 0 0 5 1e20\nv 1 0 5\nv 0 1 5\n");
  expect_has(mesh_error(dir, "w2.obj"), {"w2.obj' line 1", "weight", "limit 1e15"});
  write(dir, "tiny.obj", "v 0 0 5\nv 1 0 5\nv 4.9e-324 1 5\n");
  expect_has(mesh_error(dir, "tiny.obj"), {"tiny.obj' line 3", "limit 1e-15"});
  write(dir, "long.off", "OFF\n3 1 0\n" + std::string(4000, '3') + " 0 5\n1 0 5\n0 1 5\n3 0 1 2\n");
  expect_has(mesh_error(dir, "long.off"), {"long.off' line 3", "limit of 128"});
  write(dir, "count.off", "OFF\n99999999999999999999 1 0\n0 0 5\n");
  expect_has(mesh_error(dir, "count.off"), {"bad vertex count"});
  write(dir, "binary.off", "OFF BINARY\n");
  expect_has(mesh_error(dir, "binary.off"), {"binary OFF is not supported"});
  write(dir, "x.vtp", "");
  expect_has(mesh_error(dir, "x.vtp"), {"unknown format '.vtp'"});
  EXPECT_LT(seconds_since(t0), 2.0);
}

TEST(Hardening, BadMeshPathsAreBadInput) {
  const std::string dir = penumbra::testing::temp_dir();
  expect_has(mesh_error(dir, std::string(300, 'a') + ".off"), {"object 'M'", "304 characters", "limit of 255"});
  expect_has(mesh_error(dir, "a\\u0000b.off"), {"object 'M'", "NUL"});
  expect_has(mesh_error(dir, ""), {"empty file name"});
  std::filesystem::create_directory(dir + "/folder.off");
  expect_has(mesh_error(dir, "folder.off"), {"is a folder"});
  std::string deep;
  for (int i = 0; i < 300; ++i) deep += "abcdefghijklmn/";
  expect_has(mesh_error(dir, deep + "x.off"), {"longer than the system's limit"});
}

TEST(Hardening, FilesOverTheSizeLimitAreRefusedBeforeReading) {
  const std::string dir = penumbra::testing::temp_dir();
  const std::string scene = write(dir, "big.json", "{}");
  std::filesystem::resize_file(scene, std::uintmax_t(5) << 30);  // sparse: no 5 GB written
  try {
    read_scene(scene);
    ADD_FAILURE() << "accepted";
  } catch (const Scene_error& e) {
    expect_has(e.what(), {"big.json", "5368709120 bytes", "limit of"});
  }
  const std::string mesh = write(dir, "big.off", "OFF\n");
  std::filesystem::resize_file(mesh, std::uintmax_t(limits::max_file_bytes) + 1);
  expect_has(mesh_error(dir, "big.off"), {"object 'M'", "big.off", "limit of"});
  std::filesystem::remove(scene);
  std::filesystem::remove(mesh);
}

TEST(Hardening, PointsOfOneSceneAreBounded) {
  const std::string dir = penumbra::testing::temp_dir();
  std::string off = "OFF\n" + std::to_string(limits::max_scene_points + 1) + " 0 0\n";
  off.reserve(off.size() + 8 * (limits::max_scene_points + 1));
  for (std::size_t i = 0; i <= limits::max_scene_points; ++i) off += "0 0 5\n";
  write(dir, "many.off", off);
  expect_has(mesh_error(dir, "many.off"), {"object 'M'", "more than 1000000 points"});
}

TEST(Hardening, SceneFileNamesAreChecked) {
  try {
    read_scene(std::string("a\0b.json", 8));
    ADD_FAILURE() << "accepted";
  } catch (const Scene_error& e) {
    expect_has(e.what(), {"NUL"});
  }
  try {
    read_scene(std::string(300, 'x') + ".json");
    ADD_FAILURE() << "accepted";
  } catch (const Scene_error& e) {
    expect_has(e.what(), {"limit of 255"});
  }
  EXPECT_THROW(read_scene(penumbra::testing::temp_dir()), Scene_error);  // a folder
  EXPECT_THROW(read_scene(""), Scene_error);
}

TEST(Hardening, OddTextEncodingsAreHandled) {
  const std::string scene = std::string(R"({"objects": [)") + kLight + "]}";
  // A UTF-8 byte-order mark and CRLF line ends are accepted.
  EXPECT_EQ(scene_error("\xEF\xBB\xBF" + scene), "(no error)");
  std::string crlf = R"({"objects": [)" "\r\n" + std::string(kLight) + "\r\n]}\r\n";
  EXPECT_EQ(scene_error(crlf), "(no error)");
  // Invalid UTF-8, truncation, a NUL byte, wrong types: clean errors.
  expect_has(scene_error(R"({"objects": [{"name": "\xff\xfe", "light": true, "vertices": []}]})"), {"malformed JSON"});
  expect_has(scene_error(scene.substr(0, scene.size() / 2)), {"malformed JSON"});
  expect_has(scene_error(std::string("{\0}", 3)), {"malformed JSON"});
  expect_has(scene_error(R"({"objects": {}})"), {"must be an array"});
  expect_has(scene_error(R"({"objects": [[]]})"), {"must be an object"});
  expect_has(scene_error(R"({"objects": []})"), {"no objects"});
  expect_has(scene_error(R"([])"), {"must be a JSON object"});
  expect_has(scene_error(R"({"objects": [{"name": 3}]})"), {"must be a string"});
  expect_has(scene_error(R"({"objects": [{"name": "L", "light": 1, "vertices": []}]})"), {"true or false"});
  expect_has(scene_error(R"({"objects": [{"name": "L", "light": true, "vertices": [1, 2, 3]}]})"), {"array of 3 numbers"});
  expect_has(scene_error(R"({"objects": [{"name": "L", "light": true, "vertices": [[1, 2, {}]]}]})"), {"expected a number"});
  expect_has(scene_error(R"({"objects": [{"name": "L", "light": true, "mesh": 7}]})"), {"must be a file name"});
  expect_has(scene_error(R"({"plane": [], "objects": []})"), {"must be an object"});
  expect_has(scene_error(R"({"objects": [{"name": "L", "light": true, "vertices": [[0,0,1],[0,0,1],[0,0,1]]}]})"),
             {"object 'L'", "coincide"});
}

TEST(Hardening, DegenerateAndLargeObjectsAreHandled) {
  // Many points, most of them repeated or inside: one hull, a warning, quickly.
  const auto t0 = std::chrono::steady_clock::now();
  std::string pts = "[0, 0, 5], [1, 0, 5], [0, 1, 5], [0, 0, 6]";
  for (int i = 0; i < 20000; ++i) pts += ", [0.1, 0.1, 5.1]";
  const Scene s = parse_scene(with_occluder(R"({"name": "O", "vertices": [)" + pts + "]}"), "t.json");
  EXPECT_EQ(s.objects[1].shape.vertices.size(), 4u);
  EXPECT_EQ(s.warnings.size(), 1u);
  EXPECT_LT(seconds_since(t0), 10.0);
}

TEST(Hardening, ManyObjectsAreValidatedWithoutTestingEveryPair) {
  // 2,000 small triangles on a grid: the sweep over bounding boxes keeps validation fast.
  const auto t0 = std::chrono::steady_clock::now();
  std::string objs = kLight;
  for (int i = 0; i < 2000; ++i) {
    const int x = 2 * (i % 50), y = 2 * (i / 50);
    auto pt = [](int a, int b, int z) {
      return "[" + std::to_string(a) + ", " + std::to_string(b) + ", " + std::to_string(z) + "]";
    };
    objs += R"(, {"name": "O)" + std::to_string(i) + R"(", "vertices": [)" + pt(x, y + 10, 5) + ", " +
            pt(x + 1, y + 10, 5) + ", " + pt(x, y + 11, 5) + "]}";
  }
  EXPECT_EQ(scene_error(R"({"objects": [)" + objs + "]}"), "(no error)");
  EXPECT_LT(seconds_since(t0), 10.0);
  // The first intersecting pair in file order is still the one reported.
  const std::string three = std::string(R"({"objects": [)") + kLight +
                            R"(, {"name": "A", "vertices": [[5, 5, 5], [6, 5, 5], [5, 6, 5]]})"
                            R"(, {"name": "B", "vertices": [[0, 5, 5], [1, 5, 5], [0, 6, 6]]})"
                            R"(, {"name": "C", "vertices": [[0, 5, 5], [10, 5, 5], [0, 6, 5]]}]})";
  expect_has(scene_error(three), {"object 'A' and", "object 'C' intersect"});
}

TEST(Hardening, GenerateIsBounded) {
  Generator_options o;
  o.k = 100000;
  expect_error_kind([&] { generate_scene(o); }, Error_kind::bad_input, "k must be at most");
  o.k = 10;
  o.p = 1000000;
  expect_error_kind([&] { generate_scene(o); }, Error_kind::bad_input, "p must be at most");
  o.k = limits::max_generate_k;
  o.p = limits::max_generate_p;
  expect_error_kind([&] { generate_scene(o); }, Error_kind::bad_input, "k * p");
}

// ---------------------------------------------------------------------------------------------
// Accepted scenes that `shadows` failed on (tests/data/hardening/, each file says what it was):
// huge conic coefficients from many-digit coordinates (bad_alloc, SIGFPE), slivers between
// nearly coincident traces (no interior sample point, SIGSEGV). Each must now compute, and the
// maps must agree with the exact classifier: at a 60 x 60 grid (the pipeline's self-check) and at
// 300 random points of the window, for every light's map and the combined one.

class HardeningScene : public ::testing::TestWithParam<const char*> {};

TEST_P(HardeningScene, ShadowsComputeAndAgreeWithTheClassifier) {
  const std::string name = GetParam();
  const Scene scene = read_scene(penumbra::testing::data("hardening/" + name));
  Pipeline_options po;
  po.threads = 1;
  po.verify_grid = 60;
  const auto t0 = std::chrono::steady_clock::now();
  Shadow_result res;
  ASSERT_NO_THROW(res = shadows_of_scene(scene, po)) << name;
  EXPECT_LT(seconds_since(t0), 30.0) << name;
  const View_classifier vc(scene);
  std::mt19937 rng(14);
  const auto pts = penumbra::testing::random_points(res.window, 300, rng);
  ASSERT_EQ(res.maps.size(), scene.light_indices().size() + 1);
  std::size_t checked = 0;
  for (std::size_t m = 0; m < res.maps.size(); ++m) {
    const bool combined = m + 1 == res.maps.size();
    const std::vector<int> got = res.maps[m].labels_at(pts);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (got[i] < 0) continue;  // on an edge
      const Label want = combined ? vc.classify(pts[i].first, pts[i].second).combined
                                  : vc.classify_light(static_cast<int>(m), pts[i].first, pts[i].second);
      if (want == Label::penumbra_full) continue;
      EXPECT_EQ(got[i], static_cast<int>(want)) << name << ", map " << m << ", point " << i;
      ++checked;
    }
  }
  EXPECT_GT(checked, 300u);
  // Every polyline finite (drawing doubles from scaled coefficients).
  for (const Shadow_layer& l : res.layers)
    for (const auto* cs : {&l.umbra_penumbra, &l.penumbra_full, &l.umbra_full})
      for (const Shadow_boundary_curve& c : *cs)
        for (const auto& p : c.polyline) ASSERT_TRUE(std::isfinite(p[0]) && std::isfinite(p[1])) << name;
}

INSTANTIATE_TEST_SUITE_P(AcceptedScenes, HardeningScene,
                         ::testing::Values("digits28_cube.json", "digits100_cube.json", "fractions10_cube.json",
                                           "sliver_face.json", "sliver_faces_conic.json", "sliver_window_side.json"),
                         [](const ::testing::TestParamInfo<const char*>& i) {
                           std::string n = i.param;
                           n = n.substr(0, n.find('.'));
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

namespace {

Poly_t poly(const Rational& c0, const Rational& c1 = 0, const Rational& c2 = 0) {
  Poly_t p;
  p.c = {c0, c1, c2};
  return p;
}

// The line a + t (b - a), t in [-10, 10], as a trace with its equation u x + v y + w = 0.
Trace line_trace(const Rational& ax, const Rational& ay, const Rational& bx, const Rational& by) {
  Trace tr;
  tr.linear = true;
  tr.X = poly(ax, bx - ax);
  tr.Y = poly(ay, by - ay);
  tr.W = poly(1);
  tr.conic = {Rational(0), Rational(0), Rational(0), by - ay, ax - bx, bx * ay - ax * by};
  tr.t0 = -10;
  tr.t1 = 10;
  return tr;
}

Rational pow2(int e) { return e >= 0 ? Rational(CGAL::Gmpz(1) << e) : Rational(CGAL::Gmpz(1), CGAL::Gmpz(1) << -e); }

}  // namespace

// Two lines 2e-40 to 8e-40 apart across the window (they meet at x = -5, outside it): the face
// between them is far thinner than the cheap candidates reach (24 rounds down to 2^-71 of the
// face's width: "no interior sample point"), and they cross the window's left side 2e-40 apart
// (a window edge whose inner side a double cross product got wrong). Every face gets a sample
// point that lies in it (located there again), and the sliver's sign pattern is among them.
TEST(Hardening, SliverFacesGetExactSamplePoints) {
  Rational eps(1);
  for (int i = 0; i < 40; ++i) eps /= 10;
  const Window w{Rational(-3), Rational(-3), Rational(3), Rational(3)};
  // L1: y = x / 3 + 1/7; L2: y = x / 3 + 1/7 + eps (x + 5).
  const Trace l1 = line_trace(Rational(0), Rational(1, 7), Rational(1), Rational(1, 3) + Rational(1, 7));
  const Trace l2 = line_trace(Rational(0), Rational(1, 7) + 5 * eps, Rational(1), Rational(1, 3) + Rational(1, 7) + 6 * eps);
  for (int order = 0; order < 2; ++order) {
    Plane_arrangement arr(w);
    arr.insert_traces(order == 0 ? std::vector<Trace>{l1, l2} : std::vector<Trace>{l2, l1});
    const auto pattern = [&](const Rational& x, const Rational& y) {
      const int a = CGAL::sign(conic_value(l1.conic, x, y)), b = CGAL::sign(conic_value(l2.conic, x, y));
      EXPECT_NE(a, 0);
      EXPECT_NE(b, 0);
      return (a > 0 ? 1 : 0) + (b > 0 ? 2 : 0);
    };
    std::vector<std::pair<Rational, Rational>> samples;
    std::vector<int> labels;
    ASSERT_NO_THROW(arr.label_faces([&](const Rational& x, const Rational& y) {
      samples.emplace_back(x, y);
      labels.push_back(pattern(x, y));
      return labels.back();
    }));
    // Three faces inside the window: below both lines, between them, above both.
    EXPECT_EQ(samples.size(), 3u);
    EXPECT_EQ(std::set<int>(labels.begin(), labels.end()).size(), 3u);
    for (const auto& [x, y] : samples) EXPECT_TRUE(w.x0 < x && x < w.x1 && w.y0 < y && y < w.y1);
    // Each sample lies strictly inside a face carrying its label.
    const std::vector<int> again = arr.labels_at(samples);
    for (std::size_t i = 0; i < samples.size(); ++i) EXPECT_EQ(again[i], labels[i]);
    // Outside the window: -1.
    EXPECT_EQ(arr.labels_at({{Rational(-4), Rational(0)}})[0], -1);
  }
}

// conic_doubles: the same curve scaled by a power of two, finite for any coefficients.
TEST(Hardening, ConicDoublesAreFiniteAtAnyScale) {
  for (int e : {-3000, -1100, 0, 1100, 3000}) {
    const std::array<Rational, 6> c{3 * pow2(e), -pow2(e - 2), Rational(0), 5 * pow2(e + 1), pow2(e - 2000), -7 * pow2(e)};
    const auto d = conic_doubles(c);
    double big = 0;
    for (double x : d) {
      ASSERT_TRUE(std::isfinite(x)) << e;
      big = std::max(big, std::abs(x));
    }
    EXPECT_GE(big, 0.5);
    EXPECT_LT(big, 2.0);
    EXPECT_EQ(d[2], 0.0);
    EXPECT_EQ(d[4], 0.0);                   // 2^-2000 of the largest: below doubles
    EXPECT_DOUBLE_EQ(d[0] / d[5], -3.0 / 7);  // the ratios are the curve's
    EXPECT_DOUBLE_EQ(d[3] / d[5], -10.0 / 7);
  }
  const std::array<Rational, 6> zero{};
  for (double x : conic_doubles(zero)) EXPECT_EQ(x, 0.0);
}

// The hyperbola x y = 1 as a trace (t, 1 / t) = (t^2, 1) / t, with every coefficient of its
// parametrisation and of its equation times 2^e (the same curve and points).
Trace scaled_hyperbola(int e) {
  const Rational k = pow2(e);
  Trace tr;
  tr.linear = false;
  tr.X = poly(0, 0, k);
  tr.Y = poly(k);
  tr.W = poly(0, k);
  tr.conic = {Rational(0), Rational(0), k, Rational(0), Rational(0), -k};
  tr.t0 = Rational(1, 10);
  tr.t1 = 10;
  return tr;
}

// Coefficients far beyond the range of doubles (2^+-1500) give the same arrangement as the plain
// curve, finite polylines, and labels; polylines stay bounded at any tolerance (0, NaN, 1e-300).
TEST(Hardening, HugeCoefficientsAndTinyTolerancesKeepPolylinesBounded) {
  const Window w{Rational(-3), Rational(-3), Rational(3), Rational(3)};
  const auto label = [](const Rational& x, const Rational& y) { return x * y > 1 ? 1 : 0; };
  std::vector<std::size_t> points;
  for (int e : {0, 1500, -1500}) {
    Plane_arrangement arr(w);
    arr.insert_traces({scaled_hyperbola(e)});
    ASSERT_NO_THROW(arr.label_faces(label)) << e;
    const auto edges = arr.edges(1e-3);
    ASSERT_EQ(edges.size(), 1u) << e;
    for (const auto& p : edges[0].polyline) ASSERT_TRUE(std::isfinite(p[0]) && std::isfinite(p[1])) << e;
    // Within the tolerance of y = 1 / x.
    for (const auto& p : edges[0].polyline) EXPECT_NEAR(p[0] * p[1], 1.0, 1e-2) << e;
    points.push_back(edges[0].polyline.size());
    EXPECT_EQ(arr.labels_at({{Rational(2), Rational(2)}, {Rational(-1), Rational(1)}}), (std::vector<int>{1, 0})) << e;
    for (double tol : {0.0, std::nan(""), 1e-300, -1.0}) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto es = arr.edges(tol, false);
      ASSERT_EQ(es.size(), 1u);
      EXPECT_LE(es[0].polyline.size(), 8193u) << e << " " << tol;
      EXPECT_GT(es[0].polyline.size(), 100u) << e << " " << tol;
      for (const auto& p : es[0].polyline) ASSERT_TRUE(std::isfinite(p[0]) && std::isfinite(p[1]));
      EXPECT_LT(seconds_since(t0), 5.0);
    }
  }
  // The scale changes no double: the same polyline.
  EXPECT_EQ(points[0], points[1]);
  EXPECT_EQ(points[0], points[2]);
}

// 2,000 objects naming one non-convex mesh (a fuzz_cli case: 5,000 took more than 20 s, one exact
// Nef decomposition each). The reader splits the mesh once and reuses the split for the same
// vertices and faces; the copies overlap, and the first two objects' first pieces are named.
TEST(Hardening, ManyObjectsNamingOneNonConvexMeshAreSplitOnce) {
  std::string text = std::string(R"({"objects": [)") + R"({"name": "L", "light": true, "vertices": [[0, 0, 50], [1, 0, 50], [0, 1, 50]]})";
  for (int i = 0; i < 2000; ++i) text += ",\n" + std::string(R"({"name": "m)") + std::to_string(i) + R"(", "mesh": "L_shape.obj"})";
  text += "]}";
  const std::string msg = scene_error(text, penumbra::testing::data("degenerate"));
  expect_has(msg, {"t.json:2: object 'm0#0'", "t.json:3: object 'm1#0'", "intersect"});
}
