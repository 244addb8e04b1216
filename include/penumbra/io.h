// penumbra/io.h -- reading and writing scenes, and reading plane points.
//
// Concept: the JSON scene format of docs/scene-format.md. Numbers are read exactly as written
// (a JSON decimal is an exact decimal; a string "1/3" is a rational). An object is given by its
// points ("vertices") or by a mesh file ("mesh": OFF, OBJ or PLY, read by CGAL), and is the convex
// hull of those points. Unknown keys are errors.
// Errors: every problem throws Scene_error whose message starts "FILE:LINE: " and names the object.
// Plane points ("x y" lines, read_points) for the classifier. Output files: files.h (included
// here for the callers that write what they read).
#pragma once

#include "penumbra/files.h"
#include "penumbra/kernel.h"
#include "penumbra/scene.h"

#include <istream>
#include <string>
#include <utility>
#include <vector>

namespace penumbra {

// Reads, builds and validates a scene file (validate_scene). Warnings (points not in convex
// position) are collected in Scene::warnings.
Scene read_scene(const std::string& path);

// Same from text; `source` names the text in messages and `base_dir` resolves mesh paths.
Scene parse_scene(const std::string& text, const std::string& source, const std::string& base_dir = ".");

// The scene as JSON in the same format (world coordinates, exact rationals as strings).
std::string scene_to_json(const Scene& scene);

// One plane point of a points file: its exact coordinates and the two numbers as written.
struct Plane_point {
  Rational x, y;
  std::string x_text, y_text;
  int line = 0;  // line number in the file, from 1
};

// Points, one "x y" per line (plane coordinates, exact: 0.25, 1e-3, 1/3); '#' starts a comment
// and blank lines are skipped (src/points_io.cpp). Errors are bad-input Errors "SOURCE:LINE:
// problem": not two numbers, a number that does not parse or is beyond limits::max_coordinate,
// a NUL byte. read_points(path) reads a file ("-": standard input).
std::vector<Plane_point> read_points(std::istream& in, const std::string& source);
std::vector<Plane_point> read_points(const std::string& path);

}  // namespace penumbra
