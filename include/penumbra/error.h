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
// The library throws nothing else of its own (no std::invalid_argument, std::logic_error,
// std::runtime_error): a function that rejects its arguments throws bad_input, a broken
// invariant internal. Errors of other types escaping the library (std::bad_alloc, a CGAL
// precondition) are internal errors.
//
// Subclasses carry what a caller needs to catch distinctly: Scene_error (scene.h),
// Output_error (files.h), Inconsistent_shadows (shadows.h) and Precondition_error (below).
// A caller that turns one kind of failure into control flow catches its subclass, or catches
// Error and rethrows the kinds it does not handle.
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

// A violated precondition of a predicate given a configuration (the germs, germs.h: the ray is
// not tangent, two contacts coincide, ...): bad input to that function. The skeleton probes
// configurations with these predicates and catches exactly this type (a degenerate
// configuration), letting every other error through.
class Precondition_error : public Error {
 public:
  explicit Precondition_error(const std::string& what) : Error(Error_kind::bad_input, what) {}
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
