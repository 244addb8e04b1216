// penumbra/exr.h -- OpenEXR bytes of float images (linear values, one named channel each).
//
// Concept: a scanline OpenEXR file (ZIP compression) of `width` x `height` pixels, row 0 at the
// top, with one 32-bit float channel per (name, values) pair, values row-major. Encoded in
// memory (so that files are written atomically by files.h) and decoded back (for tests and
// tools). Built when CMake finds OpenEXR (Debian's libopenexr-dev, `make deps` installs it);
// otherwise `exr_supported()` is false and both functions throw a not-supported Error.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace penumbra {

struct Exr_channel {
  std::string name;
  std::vector<float> values;  // width * height, row-major, row 0 at the top
};

bool exr_supported();

// Channels are written in the order given (OpenEXR lists them sorted by name in the header).
std::string encode_exr(int width, int height, const std::vector<Exr_channel>& channels);

// Decodes bytes produced by encode_exr (or any scanline/tiled EXR with float channels): the
// size and every channel, sorted by name.
void decode_exr(const std::string& bytes, int& width, int& height, std::vector<Exr_channel>& channels);

}  // namespace penumbra
