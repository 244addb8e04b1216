// parallel.h (private) -- loops over indices on several threads, for work on plain exact numbers
// (GMP rationals and intervals; never CGAL's curve kernel, whose caches are not thread-safe).
// The calls may run in any order; an exception thrown by a call is rethrown here, the one of the
// smallest index first, so the outcome does not depend on the scheduling. Callers that collect
// results per worker must put them in an order that does not depend on the scheduling either
// (the skeleton sorts everything by descriptor).
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace penumbra::detail {

// f(worker, i) for i = 0, ..., n - 1 on `workers` threads (at least one; the calling thread is
// worker 0, and no more threads than indices are started). Each worker takes the next index in
// turn, so f may keep per-worker state indexed by `worker` (0 <= worker < workers).
template <class F>
void parallel_for_workers(int workers, std::size_t n, const F& f) {
  std::vector<std::exception_ptr> failed(n);
  std::atomic<std::size_t> next{0};
  const auto work = [&](int worker) {
    for (std::size_t i = next++; i < n; i = next++) {
      try {
        f(worker, i);
      } catch (...) {
        failed[i] = std::current_exception();
      }
    }
  };
  const int threads = static_cast<int>(std::min<std::size_t>(n, static_cast<std::size_t>(std::max(1, workers))));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
}

// f(0), ..., f(n - 1) on the machine's cores.
template <class F>
void parallel_for(std::size_t n, const F& f) {
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  parallel_for_workers(hw, n, [&](int, std::size_t i) { f(i); });
}

}  // namespace penumbra::detail
