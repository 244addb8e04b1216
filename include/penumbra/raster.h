// penumbra/raster.h -- reference images: one exact classification per pixel centre.
//
// Concept: the window [x0, x1] x [y0, y1] of the receiving plane (plane coordinates) is cut into
// width x height pixels; pixel (i, j) (column i from the left, row j from the top) has the exact
// centre x = x0 + (i + 1/2)(x1 - x0)/width, y = y1 - (j + 1/2)(y1 - y0)/height, and its label is
// View_classifier's, exact. Rows are shared among threads; the image does not depend on the
// thread count. Colours: colour.h; PNG bytes: png.h.
#pragma once

#include "penumbra/kernel.h"
#include "penumbra/view.h"

#include <string>
#include <utility>
#include <vector>

namespace penumbra {

struct Raster_options {
  Rational x0 = -1, y0 = -1, x1 = 1, y1 = 1;
  int width = 256, height = 256;
  int light_rank = -1;   // a light's rank (a position in Scene::light_indices()), or -1 for the combined labels
  int threads = 0;       // 0: all hardware threads
  bool progress = false; // draw a progress bar on standard error (when it is a terminal)
};

struct Raster {
  int width = 0, height = 0;
  std::vector<Label> labels;  // row-major, row 0 at the top (y1)
  Label at(int i, int j) const { return labels[static_cast<std::size_t>(j) * width + i]; }
};

// Exact centre of pixel (i, j).
std::pair<Rational, Rational> pixel_centre(const Raster_options& opt, int i, int j);

// Throws a bad-input Error for a size that is not positive, an empty window, a light out of
// range or a thread count outside 0 .. limits::max_threads.
Raster rasterize(const View_classifier& classifier, const Raster_options& opt);

// PNG bytes of the labels in the colours of colour.h.
std::string raster_png(const Raster& raster);

// PNG file of the labels, written atomically (temporary file, then rename; files.h).
void write_png(const Raster& raster, const std::string& path);

}  // namespace penumbra
