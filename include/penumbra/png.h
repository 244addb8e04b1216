// penumbra/png.h -- PNG encoding of RGB images (libpng), for the reference rasters (raster.h)
// and the pictures of drawings (drawing.h). Bytes only: writing a file is files.h's job.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace penumbra {

// PNG bytes of an RGB image (width * height * 3 bytes, row-major from the top). Throws an
// internal Error for a buffer of the wrong size or a libpng failure.
std::string encode_png(int width, int height, const std::vector<std::uint8_t>& rgb);

}  // namespace penumbra
