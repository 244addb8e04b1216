// penumbra/io.h -- reading and writing scenes, and writing output files safely.
//
// Concept: the JSON scene format of docs/scene-format.md. Numbers are read exactly as written
// (a JSON decimal is an exact decimal; a string "1/3" is a rational). An object is given by its
// points ("vertices") or by a mesh file ("mesh": OFF, OBJ or PLY, read by CGAL), and is the convex
// hull of those points. Unknown keys are errors.
// Errors: every problem throws Scene_error whose message starts "FILE:LINE: " and names the object.
// Output files are written to a temporary file in the same directory and renamed into place, so
// a failed run never leaves a partial file.
#pragma once

#include "penumbra/error.h"
#include "penumbra/scene.h"

#include <stdexcept>
#include <string>

namespace penumbra {

// Reads, builds and validates a scene file (validate_scene). Warnings (points not in convex
// position) are collected in Scene::warnings.
Scene read_scene(const std::string& path);

// Same from text; `source` names the text in messages and `base_dir` resolves mesh paths.
Scene parse_scene(const std::string& text, const std::string& source, const std::string& base_dir = ".");

// The scene as JSON in the same format (world coordinates, exact rationals as strings).
std::string scene_to_json(const Scene& scene);

// A file that cannot be written. A bad-input Error (error.h): the output path is wrong.
class Output_error : public Error {
 public:
  explicit Output_error(const std::string& what) : Error(Error_kind::bad_input, what) {}
};

// Writes `contents` to `path` through a temporary file and a rename. Throws Output_error
// naming the path on failure (and removes the temporary file).
void write_file_atomically(const std::string& path, const std::string& contents);

}  // namespace penumbra
