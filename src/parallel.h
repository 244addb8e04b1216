// parallel.h (private) -- f(0), ..., f(n - 1) on the machine's cores, for work on plain exact
// numbers (GMP rationals and intervals; never CGAL's curve kernel, whose caches are not
// thread-safe). The calls may run in any order; an exception thrown by a call is rethrown here,
// the one of the smallest index first, so the outcome does not depend on the scheduling.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace penumbra::detail {

template <class F>
void parallel_for(std::size_t n, const F& f) {
  std::vector<std::exception_ptr> failed(n);
  std::atomic<std::size_t> next{0};
  const auto work = [&]() {
    for (std::size_t i = next++; i < n; i = next++) {
      try {
        f(i);
      } catch (...) {
        failed[i] = std::current_exception();
      }
    }
  };
  const std::size_t threads = std::min<std::size_t>(n, std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
}

}  // namespace penumbra::detail
