// Shared by the benchmark binaries: machine description and peak memory.
#pragma once

#include "penumbra/generate.h"
#include "penumbra/limits.h"

#include <charconv>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>

namespace penumbra::bench {

inline std::string cpu_model() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) {
      std::string m = line.substr(line.find(':') + 2);
      for (char& c : m)
        if (c == ',') c = ' ';
      return m;
    }
  return "unknown";
}

// Wall-clock seconds since `t`.
inline double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Peak resident memory of this process in MB (VmHWM; 0 when it cannot be read).
inline double peak_memory_mb() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::strtod(line.c_str() + 6, nullptr) / 1024.0;
  return 0;
}

// The integer value of option `option` of `prog`, in [lo, hi]: the whole text must be a
// decimal integer (no sign for an unsigned range), else a message and exit status 2 (was
// std::stoi: an uncaught exception on "abc", and "12abc" read as 12).
template <class Int = long long>
inline Int int_option(const char* prog, const std::string& option, const std::string& text, Int lo, Int hi) {
  Int v{};
  const char* b = text.data();
  const char* e = b + text.size();
  const auto r = std::from_chars(b, e, v);
  if (text.empty() || r.ec != std::errc() || r.ptr != e || v < lo || v > hi) {
    std::cerr << prog << ": " << option << ": '" << text << "' is not an integer from " << lo << " to " << hi << "\n";
    std::exit(2);
  }
  return v;
}

inline const char* build_type() {
#ifdef NDEBUG
  return "release";
#else
  return "debug";
#endif
}

#if __has_include("penumbra_commit.h")
#include "penumbra_commit.h"  // generated at build time (cmake/commit_header.cmake)
#endif
#ifndef PENUMBRA_GIT_COMMIT
#define PENUMBRA_GIT_COMMIT "unknown"
#endif

// The options every benchmark binary takes: --family --k --p --seed [--lights] --threads
// --no-header --commit. `extra(option, next)` handles the binary's own ones (next() reads the
// option's value) and returns false for an unknown option. Returns false on a bad command line
// (after printing `usage`); `g.family` is set from --family on success.
struct Common_args {
  Generator_options g;
  std::string family = "cube", commit = PENUMBRA_GIT_COMMIT;
  int threads = 2;
  bool header = true;
};
inline bool parse_args(int argc, char** argv, const char* prog, bool lights_option, const std::string& usage,
                       Common_args& c, const std::function<bool(const std::string&, const std::function<std::string()>&)>& extra) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const std::function<std::string()> next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << prog << ": " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--k") c.g.k = int_option<int>(prog, a, next(), 1, limits::max_generate_k);
    else if (a == "--p") c.g.p = int_option<int>(prog, a, next(), 4, limits::max_generate_p);
    else if (a == "--seed") c.g.seed = int_option<std::uint64_t>(prog, a, next(), 0, UINT64_MAX);
    else if (lights_option && a == "--lights") c.g.lights = int_option<int>(prog, a, next(), 1, limits::max_generate_k);
    else if (a == "--family") c.family = next();
    else if (a == "--threads") c.threads = int_option<int>(prog, a, next(), 0, limits::max_threads);
    else if (a == "--commit") c.commit = next();
    else if (a == "--no-header") c.header = false;
    else if (!extra(a, next)) {
      std::cerr << "usage: " << prog << " " << usage << "\n";
      return false;
    }
  }
  if (c.family != "cube" && c.family != "slices" && c.family != "cone" && c.family != "boxes" && c.family != "city") {
    std::cerr << prog << ": --family: '" << c.family << "' is not one of cube, slices, cone, boxes, city\n";
    std::exit(2);
  }
  c.g.family = parse_family(c.family);
  // boxes and city have no p (generate.h): 0 in the CSV lines.
  const bool boxes = c.g.family == Scene_family::boxes || c.g.family == Scene_family::city;
  if (boxes) c.g.p = 0;
  if (c.g.family == Scene_family::city && c.g.lights != 1) {
    std::cerr << prog << ": the city family has one light (--lights 1)\n";
    std::exit(2);
  }
  // The generator's other bounds (generate.h), said here rather than by an exception.
  if (static_cast<long long>(c.g.k) * c.g.p > limits::max_generate_points || c.g.lights > c.g.k ||
      (c.g.family == Scene_family::cone && c.g.k < 2)) {
    std::cerr << prog << ": need k * p <= " << limits::max_generate_points << ", lights <= k and, for cone, k >= 2 (k=" << c.g.k
              << ", p=" << c.g.p << ", lights=" << c.g.lights << ")\n";
    std::exit(2);
  }
  return true;
}

}  // namespace penumbra::bench
