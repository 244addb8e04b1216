// Reading scene files: exact numbers, meshes, warnings, and every validation error with a message
// that names the file, the line and the object.
#include "penumbra/io.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace penumbra;
using penumbra::testing::data;

namespace {
// The message of the Scene_error thrown by reading tests/data/invalid/NAME.
std::string error_of(const std::string& name) {
  try {
    read_scene(data("invalid/" + name));
  } catch (const Scene_error& e) {
    return e.what();
  }
  return "(no error)";
}

void expect_all(const std::string& msg, std::initializer_list<const char*> parts) {
  for (const char* p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "missing '" << p << "' in: " << msg;
}
}  // namespace

TEST(SceneIo, ReadsExactDecimalsAndFractions) {
  const Scene s = parse_scene(R"({"objects": [
    {"name": "L", "light": true, "vertices": [[0.1, 0, 10], [1, "1/3", 10], [0, 1, "10.5"]]}]})",
                              "exact.json");
  ASSERT_EQ(s.objects.size(), 1u);
  bool found_tenth = false, found_third = false;
  for (const Point_3& p : s.objects[0].shape.vertices) {
    if (p.x() == Rational(1, 10)) found_tenth = true;
    if (p.y() == Rational(1, 3)) found_third = true;
  }
  EXPECT_TRUE(found_tenth);
  EXPECT_TRUE(found_third);
  EXPECT_TRUE(s.objects[0].shape.flat == false || s.objects[0].shape.vertices.size() == 3);
}

TEST(SceneIo, ReadsAMeshExactly) {
  const Scene s = read_scene(data("mesh_scene.json"));
  const int m = s.find("meshbox");
  ASSERT_GE(m, 0);
  EXPECT_EQ(s.objects[m].shape.vertices.size(), 8u);
  bool top = false;
  for (const Point_3& p : s.objects[m].shape.vertices)
    if (p.z() == Rational(41, 10)) top = true;
  EXPECT_TRUE(top) << "4.1 in the OFF file must be read as 41/10 exactly";
}

TEST(SceneIo, WarnsOnceForPointsNotInConvexPosition) {
  const Scene s = read_scene(data("boxes.json"));
  ASSERT_EQ(s.warnings.size(), 1u);
  expect_all(s.warnings[0], {"boxes.json:", "'box'", "not in convex position"});
  EXPECT_EQ(s.objects[s.find("box")].shape.vertices.size(), 8u);
}

TEST(SceneIo, GeneralPlaneMapsToCanonicalFrame) {
  const Scene a = read_scene(data("single_occluder.json"));
  const Scene b = read_scene(data("tilted_plane.json"));
  for (const char* name : {"L", "O"}) {
    std::set<std::tuple<Rational, Rational, Rational>> va, vb;
    for (const Point_3& p : a.objects[a.find(name)].shape.vertices) va.emplace(p.x(), p.y(), p.z());
    for (const Point_3& p : b.objects[b.find(name)].shape.vertices) vb.emplace(p.x(), p.y(), p.z());
    EXPECT_EQ(va, vb) << name;
  }
}

TEST(SceneIo, RoundTripThroughJsonIsExact) {
  const Scene a = read_scene(data("tilted_plane.json"));
  const Scene b = parse_scene(scene_to_json(a), "roundtrip.json");
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].name, b.objects[i].name);
    EXPECT_EQ(a.objects[i].light, b.objects[i].light);
    EXPECT_EQ(a.objects[i].shape.vertices, b.objects[i].shape.vertices);
  }
}

// Each invalid file: the message names the file, the line, the object and the problem.
TEST(SceneIo, MalformedJson) { expect_all(error_of("malformed.json"), {"malformed.json", "malformed JSON", "line 5"}); }
TEST(SceneIo, MissingObjects) { expect_all(error_of("missing_objects.json"), {"missing_objects.json:1:", "missing \"objects\""}); }
TEST(SceneIo, MissingVertices) {
  expect_all(error_of("missing_vertices.json"), {"missing_vertices.json:5:", "object 'O'", "missing \"vertices\""});
}
TEST(SceneIo, NonNumericCoordinate) {
  expect_all(error_of("non_numeric.json"), {"non_numeric.json:5:", "object 'O' vertex 1", "'abc' is not an exact number"});
}
TEST(SceneIo, NonFiniteCoordinate) {
  expect_all(error_of("non_finite.json"), {"non_finite.json:5:", "object 'O' vertex 1", "'inf'"});
}
TEST(SceneIo, BooleanCoordinate) {
  expect_all(error_of("boolean_coordinate.json"), {"boolean_coordinate.json:5:", "object 'O'", "expected a number"});
}
TEST(SceneIo, CollinearPoints) {
  expect_all(error_of("collinear.json"), {"collinear.json:5:", "object 'O'", "collinear"});
}
TEST(SceneIo, TooFewPoints) { expect_all(error_of("too_few.json"), {"too_few.json:5:", "object 'O'", "3 non-collinear"}); }
// Touching objects are valid (separation.h); the reader lists them in Scene::contacts.
TEST(SceneIo, TouchingObjectsAreValidAndListed) {
  const Scene s = read_scene(data("touching/triangle_on_face.json"));
  ASSERT_EQ(s.contacts.size(), 1u);
  EXPECT_EQ(s.objects[s.contacts[0].a].name, "O");
  EXPECT_EQ(s.objects[s.contacts[0].b].name, "P");
  // The table: the top touches each of its four legs, and no leg touches another.
  const Scene t = read_scene(data("touching/table_raised.json"));
  std::vector<std::string> pairs;
  for (const Contact& c : t.contacts) pairs.push_back(t.objects[c.a].name + "-" + t.objects[c.b].name);
  EXPECT_EQ(pairs, (std::vector<std::string>{"top-leg0", "top-leg1", "top-leg2", "top-leg3"}));
  // Disjoint objects: no contact.
  EXPECT_TRUE(read_scene(data("single_occluder.json")).contacts.empty());
}
TEST(SceneIo, IntersectingObjects) {
  expect_all(error_of("intersecting.json"), {"object 'O'", "object 'P'", "intersect: their interiors overlap"});
  expect_all(error_of("overlapping_coplanar.json"),
             {"overlapping_coplanar.json:5: object 'A'", "overlapping_coplanar.json:6: object 'B'", "intersect"});
}
TEST(SceneIo, CrossingThePlane) {
  expect_all(error_of("crossing_plane.json"),
             {"crossing_plane.json:5: object 'O'", "crosses the receiving plane (1 vertices below it, 2 above it)"});
  // Vertices below, on and above the plane: it crosses too (resting needs none below).
  expect_all(error_of("crossing_resting.json"),
             {"crossing_resting.json:5: object 'O'", "crosses the receiving plane (1 vertices below it, 1 above it)"});
}
TEST(SceneIo, LyingInThePlane) {
  expect_all(error_of("in_plane.json"), {"in_plane.json:5: object 'O'", "lies in the receiving plane", "all 3 vertices on it"});
}
// Objects with vertices on the plane and none below rest on it: valid, listed in Scene::resting.
TEST(SceneIo, RestingObjectsAreValidAndListed) {
  const auto names = [](const Scene& s) {
    std::vector<std::string> out;
    for (int r : s.resting) out.push_back(s.objects[r].name);
    return out;
  };
  const Scene v = read_scene(data("resting/triangle_on_vertex.json"));
  EXPECT_EQ(names(v), (std::vector<std::string>{"O"}));
  EXPECT_EQ(footprint_kind(v.objects[v.find("O")]), "a vertex");
  const Scene e = read_scene(data("degenerate/on_floor_edge.json"));
  EXPECT_EQ(names(e), (std::vector<std::string>{"prism"}));
  EXPECT_EQ(footprint_kind(e.objects[e.find("prism")]), "an edge");
  EXPECT_EQ(footprint_kind(e.objects[e.find("L")]), "");
  const Scene t = read_scene(data("degenerate/table.json"));
  EXPECT_EQ(names(t), (std::vector<std::string>{"leg0", "leg1", "leg2", "leg3"}));
  EXPECT_EQ(footprint_kind(t.objects[t.find("leg2")]), "a face");
  EXPECT_EQ(t.contacts.size(), 4u);  // the top touches each leg: touching and resting
  // A resting light.
  const Scene l = read_scene(data("resting/floor_lamp.json"));
  EXPECT_EQ(names(l), (std::vector<std::string>{"lamp", "wall"}));
  EXPECT_TRUE(read_scene(data("single_occluder.json")).resting.empty());
  EXPECT_EQ(resting_objects(t), t.resting);
}
// The shadow map of `classify --method map` refuses resting objects as not supported
// (require_no_contacts; the check runs from the vertices, so a scene edited by hand is refused
// too); the skeleton and shadows accept them.
TEST(SceneIo, RestingObjectsAreNotSupportedByShadows) {
  Scene s = read_scene(data("resting/cube_small_light.json"));
  try {
    require_no_contacts(s, "shadows");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), Error_kind::not_supported);
    expect_all(e.what(), {"object 'cube' rests on the receiving plane (1 resting object)",
                          "shadows of objects resting on the receiving plane: not supported yet"});
  }
  s.resting.clear();
  EXPECT_THROW(require_no_resting(s, "the skeleton"), Error);
  EXPECT_NO_THROW(require_no_contacts(read_scene(data("single_occluder.json")), "shadows"));
}
TEST(SceneIo, WrongSide) {
  expect_all(error_of("wrong_side.json"), {"wrong_side.json:5: object 'O'", "wrong side"});
  // Every vertex below or on the plane, some on it: the wrong side too.
  expect_all(error_of("below_touching.json"), {"below_touching.json:5: object 'O'", "wrong side"});
}
TEST(SceneIo, NoLight) { expect_all(error_of("no_light.json"), {"no_light.json", "no light"}); }
TEST(SceneIo, UnknownKey) {
  expect_all(error_of("unknown_key.json"), {"unknown_key.json:5:", "object 'O'", "unknown key \"vertexes\""});
}
TEST(SceneIo, DuplicateName) {
  expect_all(error_of("duplicate_name.json"), {"duplicate_name.json:5: object 'L'", "already used", "duplicate_name.json:4"});
}
TEST(SceneIo, MissingMesh) {
  expect_all(error_of("missing_mesh.json"), {"missing_mesh.json:5:", "object 'O'", "no-such-file.off", "does not exist"});
}
TEST(SceneIo, BadPoint) { expect_all(error_of("bad_point.json"), {"bad_point.json:5:", "object 'O' vertex 1", "3 numbers"}); }
TEST(SceneIo, ParallelAxes) { expect_all(error_of("parallel_axes.json"), {"parallel_axes.json:3:", "parallel"}); }
TEST(SceneIo, MissingFile) {
  try {
    read_scene("/nonexistent/scene.json");
    FAIL();
  } catch (const Scene_error& e) {
    expect_all(e.what(), {"/nonexistent/scene.json", "cannot open"});
  }
}
TEST(SceneIo, DuplicateKey) {
  try {
    parse_scene("{\"objects\": [],\n \"objects\": []}", "dup.json");
    FAIL();
  } catch (const Scene_error& e) {
    expect_all(e.what(), {"dup.json", "duplicate key \"objects\"", "2"});
  }
}

// 1,000 copies of one tetrahedron (a black-box fuzz case of issue 14 that ran past 20 s in `check`:
// every pair was tested). The smallest overlapping pair in the objects' order is the one named,
// whatever the sweep visits first; a light sits above them.
TEST(SceneIo, ThousandCopiesOfAnObjectAreRefusedNamingTheFirstPair) {
  std::string text = "{\"objects\": [\n{\"name\": \"L\", \"light\": true, \"vertices\": [[0,0,50],[1,0,50],[0,1,50]]}";
  for (int i = 0; i < 1000; ++i)
    text += ",\n{\"name\": \"c" + std::to_string(i) + "\", \"vertices\": [[0,0,1],[2,0,1],[0,2,1],[0,0,3]]}";
  text += "]}";
  try {
    parse_scene(text, "copies.json");
    FAIL() << "overlapping copies accepted";
  } catch (const Scene_error& e) {
    const std::string msg = e.what();
    expect_all(msg, {"copies.json:3: object 'c0'", "copies.json:4: object 'c1'", "intersect"});
    EXPECT_EQ(msg.find("'c2'"), std::string::npos) << msg;
  }
}

TEST(SceneIo, WriteAtomicallyLeavesNoPartialFile) {
  const std::string dir = penumbra::testing::temp_dir();
  write_file_atomically(dir + "/a.txt", "hello");
  EXPECT_TRUE(std::filesystem::exists(dir + "/a.txt"));
  EXPECT_THROW(write_file_atomically(dir + "/missing-dir/b.txt", "x"), Output_error);
  std::size_t n = 0;
  for (auto& e : std::filesystem::directory_iterator(dir)) {
    (void)e;
    ++n;
  }
  EXPECT_EQ(n, 1u);  // no temporary left behind
}

TEST(SceneIo, ReadsObjExactlyAndPlyThroughCgal) {
  const Scene s = read_scene(data("mesh_formats.json"));
  const auto& obj = s.objects[s.find("tetra-obj")].shape.vertices;
  const auto& ply = s.objects[s.find("tetra-ply")].shape.vertices;
  ASSERT_EQ(obj.size(), 4u);
  ASSERT_EQ(ply.size(), 4u);
  EXPECT_NE(std::find(obj.begin(), obj.end(), Point_3(Rational(1, 10), 0, 4)), obj.end());
  EXPECT_NE(std::find(obj.begin(), obj.end(), Point_3(0, 1, Rational(43, 10))), obj.end());
  EXPECT_NE(std::find(ply.begin(), ply.end(), Point_3(Rational(17, 4), Rational(1, 2), 6)), ply.end());
}
