// points_fuzz -- libFuzzer target: the bytes as a points file of `penumbra classify`.
//
// read_points (io.h, src/points_io.cpp) on the bytes; every point it accepts must print and
// convert without trouble, and carry the line it came from. Every std::exception is an answer
// (bad input is refused by throwing); only signals, sanitizer reports, leaks, timeouts and a
// violated invariant (abort) are findings. docs/reliability.md.
#include "penumbra/io.h"
#include "penumbra/kernel.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::istringstream in(text);
  try {
    const std::vector<penumbra::Plane_point> pts = penumbra::read_points(in, "<fuzz>");
    int last_line = 0;
    for (const penumbra::Plane_point& p : pts) {
      // Points come in the order of their lines, each from a line of the text.
      if (p.line <= last_line) std::abort();
      last_line = p.line;
      (void)penumbra::to_string(p.x);
      (void)penumbra::to_double(p.y);
      (void)penumbra::to_interval(p.x);
    }
  } catch (const std::exception&) {
    // an answer, not a finding
  }
  return 0;
}
