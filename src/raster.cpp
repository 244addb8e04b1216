#include "penumbra/raster.h"

#include "penumbra/colour.h"
#include "penumbra/error.h"
#include "penumbra/files.h"
#include "penumbra/limits.h"
#include "penumbra/png.h"
#include "penumbra/progress.h"

#include "parallel.h"

#include <algorithm>
#include <atomic>
#include <thread>

namespace penumbra {

std::pair<Rational, Rational> pixel_centre(const Raster_options& o, int i, int j) {
  const Rational x = o.x0 + (Rational(2 * i + 1) * (o.x1 - o.x0)) / Rational(2 * o.width);
  const Rational y = o.y1 - (Rational(2 * j + 1) * (o.y1 - o.y0)) / Rational(2 * o.height);
  return {x, y};
}

Raster rasterize(const View_classifier& vc, const Raster_options& opt) {
  if (opt.width <= 0 || opt.height <= 0) throw Error(Error_kind::bad_input, "raster size must be positive");
  if (!(opt.x0 < opt.x1) || !(opt.y0 < opt.y1))
    throw Error(Error_kind::bad_input, "raster window must have x0 < x1 and y0 < y1");
  if (opt.light_rank >= static_cast<int>(vc.lights().size())) throw Error(Error_kind::bad_input, "no such light");
  if (opt.threads < 0 || opt.threads > limits::max_threads)
    throw Error(Error_kind::bad_input, "threads: " + std::to_string(opt.threads) + " is not 0 (every core) or 1 .. " +
                                           std::to_string(limits::max_threads));
  Raster r;
  r.width = opt.width;
  r.height = opt.height;
  r.labels.assign(static_cast<std::size_t>(opt.width) * opt.height, Label::full);
  int nthreads = opt.threads > 0 ? opt.threads : static_cast<int>(std::thread::hardware_concurrency());
  if (nthreads <= 0) nthreads = 1;
  nthreads = std::min(nthreads, opt.height);
  Progress bar("raster", static_cast<std::size_t>(opt.height), opt.progress && stderr_is_terminal());
  // `nthreads` workers (parallel_for runs at most one per core) share the rows.
  std::atomic<int> next_row{0};
  detail::parallel_for(static_cast<std::size_t>(nthreads), [&](std::size_t) {
    for (int j = next_row++; j < opt.height; j = next_row++) {
      for (int i = 0; i < opt.width; ++i) {
        const auto [x, y] = pixel_centre(opt, i, j);
        r.labels[static_cast<std::size_t>(j) * opt.width + i] =
            opt.light_rank < 0 ? vc.classify(x, y).combined : vc.classify_light(opt.light_rank, x, y);
      }
      bar.advance();
    }
  });
  bar.finish();
  return r;
}

std::string raster_png(const Raster& r) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(r.width) * r.height * 3);
  for (std::size_t k = 0; k < r.labels.size(); ++k) {
    const auto c = label_colour(r.labels[k]);
    rgb[3 * k] = c[0];
    rgb[3 * k + 1] = c[1];
    rgb[3 * k + 2] = c[2];
  }
  return encode_png(r.width, r.height, rgb);
}

void write_png(const Raster& r, const std::string& path) { write_file_atomically(path, raster_png(r)); }

}  // namespace penumbra
