// penumbra/files.h -- writing output files safely: one file, or every output of one command.
//
// Concept: an output goes to a temporary file in its own directory and is renamed into place, so
// a failed run never leaves a partial file. write_files_atomically does that for a set of files
// at once: every temporary is written before any is renamed, and on any failure every temporary
// (and every output already renamed by the same call) is removed, so a command leaves all its
// outputs or none. Errors are Output_error, a bad-input Error (error.h) naming the path.
#pragma once

#include "penumbra/error.h"

#include <string>
#include <utility>
#include <vector>

namespace penumbra {

// A file that cannot be written (a missing directory, no permission, a full disk).
class Output_error : public Error {
 public:
  explicit Output_error(const std::string& what) : Error(Error_kind::bad_input, what) {}
};

// Writes `contents` to `path` through a temporary file and a rename. Throws Output_error
// naming the path on failure (and removes the temporary file).
void write_file_atomically(const std::string& path, const std::string& contents);

// Writes every (path, contents) pair all or nothing: first all temporaries, then all renames.
// Throws Output_error naming the first path that fails (and leaves none of the outputs), or
// when two outputs name the same file.
void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace penumbra
