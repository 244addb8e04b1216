// number_fuzz -- libFuzzer target: the bytes as a number.
//
// parse_rational (kernel.h); a number it accepts must print and convert without trouble. Every
// std::exception is an answer; only signals, sanitizer reports, leaks and timeouts are findings.
// The points files of `classify` have their own target, points_fuzz.cpp. docs/reliability.md.
#include "penumbra/kernel.h"

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const penumbra::Rational r = penumbra::parse_rational(text);
    (void)penumbra::to_string(r);
    (void)penumbra::to_double(r);
    (void)penumbra::to_interval(r);
    (void)penumbra::sign_of(r);
  } catch (const std::exception&) {
    // an answer, not a finding
  }
  return 0;
}
