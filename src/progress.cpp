#include "penumbra/progress.h"

#include <cstdio>
#include <unistd.h>

namespace penumbra {

bool stderr_is_terminal() { return ::isatty(2) == 1; }

Progress::Progress(std::string label, std::size_t total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled) {
  start_ = last_ = std::chrono::steady_clock::now();
}

Progress::~Progress() { finish(); }

void Progress::advance(std::size_t n) {
  done_ += n;
  if (!enabled_) return;
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  draw(false);
}

void Progress::draw(bool final) {
  const std::size_t d = done_.load();
  const double frac = total_ ? static_cast<double>(d) / static_cast<double>(total_) : 1.0;
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const int width = 30;
  const int fill = static_cast<int>(frac * width + 0.5);
  std::string bar(static_cast<std::size_t>(fill), '#');
  bar.resize(width, '.');
  const double eta = frac > 0 ? secs * (1 - frac) / frac : 0;
  std::fprintf(stderr, "\r%s [%s] %5.1f%%  %.1fs elapsed, %.1fs left ", label_.c_str(), bar.c_str(), 100 * frac, secs,
               final ? 0.0 : eta);
  if (final) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  draw(true);
}

}  // namespace penumbra
