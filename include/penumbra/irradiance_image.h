// penumbra/irradiance_image.h -- irradiance images: one certified irradiance per pixel centre.
//
// Concept: the pixels of a window as in raster.h (pixel (i, j) has the exact centre
// pixel_centre(grid, i, j); row 0 at the top), and at each centre the certified irradiance of
// irradiance.h: per light and in total. Values are stored as 32-bit floats (the nearest float to
// the certified midpoint); `error` holds, per pixel, a float upper bound of |exact total - stored
// total| (the certified bound plus the rounding to float, rounded up), so that every stored value
// comes with a guarantee. Rows are shared among threads; the image does not depend on the thread
// count. Pictures: a linear OpenEXR file (exr.h: a channel per light and "total", optionally an
// "error" channel) and a tone-mapped PNG with a colour bar (doubles: drawing only).
#pragma once

#include "penumbra/raster.h"
#include "penumbra/view.h"

#include <string>
#include <vector>

namespace penumbra {

struct Irradiance_image {
  int width = 0, height = 0;
  std::vector<std::string> light_names;       // the channels' lights, in Scene::light_indices() order
  std::vector<std::vector<float>> per_light;  // one image per light (all of them, or the one of grid.light_rank)
  std::vector<float> total;                   // the sum over those lights
  std::vector<float> error;                   // upper bound of |exact total - total|, per pixel
  float max_total() const;
};

// The irradiance at every pixel centre of `grid` (grid.light_rank >= 0: that light only; the same
// validation as rasterize: a bad-input Error for a bad size, window, light or thread count).
// grid.progress draws a progress bar on standard error when it is a terminal.
Irradiance_image irradiance_image(const View_classifier& vc, const Raster_options& grid);

// OpenEXR bytes: channels "total" and one per light (named after it; a light named "total" or
// "error" gets the prefix "light."), and "error" when `with_error`.
std::string irradiance_exr(const Irradiance_image& img, bool with_error);

// PNG bytes: the total, tone-mapped linearly from 0 (black) to the image's maximum through a
// perceptual colour map, with a colour bar and its end values on the right.
std::string irradiance_png(const Irradiance_image& img);

}  // namespace penumbra
