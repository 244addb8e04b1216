// Shared by the benchmark binaries: machine description and peak memory.
#pragma once

#include "penumbra/generate.h"

#include <chrono>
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

// Peak resident memory of this process in MB (VmHWM).
inline double peak_memory_mb() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0;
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
    if (a == "--k") c.g.k = std::stoi(next());
    else if (a == "--p") c.g.p = std::stoi(next());
    else if (a == "--seed") c.g.seed = std::stoull(next());
    else if (lights_option && a == "--lights") c.g.lights = std::stoi(next());
    else if (a == "--family") c.family = next();
    else if (a == "--threads") c.threads = std::stoi(next());
    else if (a == "--commit") c.commit = next();
    else if (a == "--no-header") c.header = false;
    else if (!extra(a, next)) {
      std::cerr << "usage: " << prog << " " << usage << "\n";
      return false;
    }
  }
  c.g.family = parse_family(c.family);
  return true;
}

}  // namespace penumbra::bench
