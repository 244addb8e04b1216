#include "penumbra/raster.h"

#include "penumbra/io.h"
#include "penumbra/progress.h"

#include <png.h>

#include <atomic>
#include <stdexcept>
#include <thread>

namespace penumbra {

std::pair<Rational, Rational> pixel_centre(const Raster_options& o, int i, int j) {
  const Rational x = o.x0 + (Rational(2 * i + 1) * (o.x1 - o.x0)) / Rational(2 * o.width);
  const Rational y = o.y1 - (Rational(2 * j + 1) * (o.y1 - o.y0)) / Rational(2 * o.height);
  return {x, y};
}

Raster rasterize(const View_classifier& vc, const Raster_options& opt) {
  if (opt.width <= 0 || opt.height <= 0) throw std::invalid_argument("raster size must be positive");
  if (!(opt.x0 < opt.x1) || !(opt.y0 < opt.y1)) throw std::invalid_argument("raster window must have x0 < x1 and y0 < y1");
  if (opt.light >= static_cast<int>(vc.lights().size())) throw std::invalid_argument("no such light");
  Raster r;
  r.width = opt.width;
  r.height = opt.height;
  r.labels.assign(static_cast<std::size_t>(opt.width) * opt.height, Label::full);
  int nthreads = opt.threads > 0 ? opt.threads : static_cast<int>(std::thread::hardware_concurrency());
  if (nthreads <= 0) nthreads = 1;
  nthreads = std::min(nthreads, opt.height);
  Progress bar("raster", static_cast<std::size_t>(opt.height), opt.progress && stderr_is_terminal());
  std::atomic<int> next_row{0};
  auto work = [&]() {
    for (int j = next_row++; j < opt.height; j = next_row++) {
      for (int i = 0; i < opt.width; ++i) {
        const auto [x, y] = pixel_centre(opt, i, j);
        r.labels[static_cast<std::size_t>(j) * opt.width + i] =
            opt.light < 0 ? vc.classify(x, y).combined : vc.classify_light(opt.light, x, y);
      }
      bar.advance();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < nthreads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  bar.finish();
  return r;
}

std::array<std::uint8_t, 3> label_colour(Label l) {
  switch (l) {
    case Label::umbra: return {32, 32, 48};
    case Label::penumbra: return {128, 128, 150};
    case Label::full: return {250, 245, 220};
    case Label::penumbra_full: return {230, 60, 40};
  }
  return {0, 0, 0};
}

namespace {
void png_append(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), n);
}
void png_flush_noop(png_structp) {}
}  // namespace

std::string encode_png(int width, int height, const std::vector<std::uint8_t>& rgb) {
  if (rgb.size() != static_cast<std::size_t>(width) * height * 3) throw std::invalid_argument("encode_png: bad buffer size");
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) throw std::runtime_error("libpng: cannot create a write structure");
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("libpng: encoding failed");
  }
  png_set_write_fn(png, &out, png_append, png_flush_noop);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int j = 0; j < height; ++j)
    png_write_row(png, const_cast<png_bytep>(rgb.data() + static_cast<std::size_t>(j) * width * 3));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

void write_png(const Raster& r, const std::string& path) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(r.width) * r.height * 3);
  for (std::size_t k = 0; k < r.labels.size(); ++k) {
    const auto c = label_colour(r.labels[k]);
    rgb[3 * k] = c[0];
    rgb[3 * k + 1] = c[1];
    rgb[3 * k + 2] = c[2];
  }
  write_file_atomically(path, encode_png(r.width, r.height, rgb));
}

}  // namespace penumbra
