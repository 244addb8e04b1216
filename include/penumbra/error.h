// penumbra/error.h -- the one error model of the library.
//
// Concept: every failure the library reports is a penumbra::Error with a kind:
//   bad_input      the input (a scene, a mesh, a points file, an option, an output path) is
//                  wrong; the message names the file, the line where known, the object and
//                  the problem;
//   not_supported  the input is valid but outside what penumbra handles (yet); the message
//                  says what it is;
//   internal       an invariant of penumbra itself failed: a bug.
// The kind is mapped once to an exit status (exit_status: 2, 2, 1; the CLI) and once to a
// Python exception (ValueError, ValueError, RuntimeError; src/python/module.cpp).
// Errors of other types escaping the library (std::bad_alloc, a CGAL precondition) are
// internal errors.
#pragma once

#include <stdexcept>
#include <string>

namespace penumbra {

enum class Error_kind { bad_input, not_supported, internal };

class Error : public std::runtime_error {
 public:
  Error(Error_kind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  Error_kind kind() const noexcept { return kind_; }

 private:
  Error_kind kind_;
};

// "bad input", "not supported", "internal error".
inline const char* error_kind_name(Error_kind k) {
  switch (k) {
    case Error_kind::bad_input: return "bad input";
    case Error_kind::not_supported: return "not supported";
    case Error_kind::internal: return "internal error";
  }
  return "internal error";
}

// The process exit status for an error of kind `k`: 2 for bad input and not supported, 1 for
// an internal error.
inline int exit_status(Error_kind k) { return k == Error_kind::internal ? 1 : 2; }

}  // namespace penumbra
