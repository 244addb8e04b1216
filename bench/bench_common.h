// Shared by the benchmark binaries: machine description and peak memory.
#pragma once

#include <fstream>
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

}  // namespace penumbra::bench
