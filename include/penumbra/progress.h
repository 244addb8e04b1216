// penumbra/progress.h -- a progress bar on standard error for long runs.
//
// Concept: a counter advanced from any thread; the bar is drawn only when standard error is a
// terminal (never into logs or CI output), at most ten times a second, and erased at the end.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace penumbra {

class Progress {
 public:
  Progress(std::string label, std::size_t total, bool enabled);
  ~Progress();
  void advance(std::size_t n = 1);  // thread-safe
  void finish();

 private:
  void draw(bool final);
  std::string label_;
  std::size_t total_;
  bool enabled_;
  bool finished_ = false;
  std::atomic<std::size_t> done_{0};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_, last_;
};

// Whether standard error is a terminal.
bool stderr_is_terminal();

}  // namespace penumbra
