// phase_timer.h (private) -- wall-clock seconds per named phase of a pipeline stage, shared by
// the skeleton and the shadows stages. Timings are for reports (result.json "seconds", the
// skeleton's timings, benchmark CSV) and never change a result.
#pragma once

#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace penumbra::detail {

class Phase_timer {
 public:
  using Timings = std::vector<std::pair<std::string, double>>;

  Phase_timer() : t0_(std::chrono::steady_clock::now()) {}

  // Ends the current phase under `name` (adding to an earlier phase of the same name) and
  // starts the next one.
  void lap(const std::string& name) {
    const auto t1 = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(t1 - t0_).count();
    bool found = false;
    for (auto& [n, v] : timings_)
      if (n == name) {
        v += s;
        found = true;
      }
    if (!found) timings_.emplace_back(name, s);
    t0_ = t1;
  }

  // Restarts the clock without recording (time spent between phases that is not reported).
  void restart() { t0_ = std::chrono::steady_clock::now(); }

  const Timings& timings() const { return timings_; }
  Timings take() { return std::move(timings_); }

 private:
  std::chrono::steady_clock::time_point t0_;
  Timings timings_;
};

}  // namespace penumbra::detail
