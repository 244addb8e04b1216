// interval_filter.h (private) -- the interval-filter pattern, written once: run a computation in
// interval arithmetic (CGAL::Interval_nt, rounding towards +infinity); an uncertain comparison
// throws CGAL::Uncertain_conversion_exception, and then the exact (or the conservative) answer is
// taken instead. Doubles never decide: a filtered answer is either certain or recomputed.
#pragma once

#include "penumbra/kernel.h"

#include <CGAL/FPU.h>

#include <CGAL/Uncertain.h>

#include <type_traits>
#include <utility>

namespace penumbra::detail {

template <class T>
struct Is_uncertain : std::false_type {};
template <class T>
struct Is_uncertain<CGAL::Uncertain<T>> : std::true_type {};

// in_intervals() with rounding upwards; otherwise() when some interval comparison was uncertain.
// The result has the type of otherwise(), and in_intervals()'s value is converted to it inside
// the filter (an interval comparison, CGAL::Uncertain<bool>, throws there if it is uncertain).
template <class I, class E>
auto filtered(I&& in_intervals, E&& otherwise) -> decltype(otherwise()) {
  using R = decltype(otherwise());
  static_assert(!Is_uncertain<R>::value, "the fallback must give a certain answer");
  try {
    CGAL::Protect_FPU_rounding<true> guard;
    return R(in_intervals());
  } catch (const CGAL::Uncertain_conversion_exception&) {
  }
  return otherwise();
}

// The same for a caller that already holds a CGAL::Protect_FPU_rounding<true> guard (inner loops,
// where switching the rounding mode per call would cost more than the arithmetic).
template <class I, class E>
auto filtered_unguarded(I&& in_intervals, E&& otherwise) -> decltype(otherwise()) {
  using R = decltype(otherwise());
  static_assert(!Is_uncertain<R>::value, "the fallback must give a certain answer");
  try {
    return R(in_intervals());
  } catch (const CGAL::Uncertain_conversion_exception&) {
  }
  return otherwise();
}

// A culling test: test() in intervals, and "maybe" (true) when the intervals cannot tell.
// False is certain.
template <class I>
bool maybe(I&& test) {
  return filtered(std::forward<I>(test), [] { return true; });
}
template <class I>
bool maybe_unguarded(I&& test) {
  return filtered_unguarded(std::forward<I>(test), [] { return true; });
}

// f(Interval()) in intervals (the argument only selects the number type), and f(Rational()) when
// some comparison was uncertain: one generic predicate, filtered.
template <class F>
auto interval_then_exact(F&& f) {
  return filtered([&] { return f(Interval()); }, [&] { return f(Rational()); });
}

}  // namespace penumbra::detail
