#include "penumbra/irradiance_image.h"

#include "penumbra/error.h"
#include "penumbra/exr.h"
#include "penumbra/irradiance.h"
#include "penumbra/limits.h"
#include "penumbra/png.h"
#include "penumbra/progress.h"

#include "parallel.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>

namespace penumbra {

float Irradiance_image::max_total() const {
  float m = 0;
  for (float v : total) m = std::max(m, v);
  return m;
}

namespace {

// The smallest float >= d (d >= 0 finite).
float float_above(double d) {
  float f = static_cast<float>(d);
  if (static_cast<double>(f) < d) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

// Stores a certified enclosure as a float and bounds the distance of the exact value to it.
void store(const Irradiance_interval& b, float& value, float& error) {
  value = static_cast<float>(b.value());
  const double v = static_cast<double>(value);
  // The exact value is in [lo, hi]; the difference is rounded to nearest, so step up once.
  const double d = std::max(b.hi - v, v - b.lo);
  error = d > 0 ? float_above(std::nextafter(d, std::numeric_limits<double>::infinity())) : 0.0f;
}

}  // namespace

Irradiance_image irradiance_image(const View_classifier& vc, const Raster_options& grid) {
  if (grid.width <= 0 || grid.height <= 0) throw Error(Error_kind::bad_input, "irradiance image size must be positive");
  if (!(grid.x0 < grid.x1) || !(grid.y0 < grid.y1))
    throw Error(Error_kind::bad_input, "irradiance image window must have x0 < x1 and y0 < y1");
  const int nl = static_cast<int>(vc.lights().size());
  if (grid.light_rank >= nl) throw Error(Error_kind::bad_input, "no such light");
  if (grid.threads < 0 || grid.threads > limits::max_threads)
    throw Error(Error_kind::bad_input, "threads: " + std::to_string(grid.threads) + " is not 0 (every core) or 1 .. " +
                                           std::to_string(limits::max_threads));
  const Scene& scene = vc.scene();
  std::vector<int> ranks;
  for (int l = 0; l < nl; ++l)
    if (grid.light_rank < 0 || grid.light_rank == l) ranks.push_back(l);
  Irradiance_image img;
  img.width = grid.width;
  img.height = grid.height;
  const std::size_t n = static_cast<std::size_t>(grid.width) * grid.height;
  for (int l : ranks) img.light_names.push_back(scene.objects[scene.light_indices()[l]].name);
  img.per_light.assign(ranks.size(), std::vector<float>(n, 0.0f));
  img.total.assign(n, 0.0f);
  img.error.assign(n, 0.0f);
  int nthreads = grid.threads > 0 ? grid.threads : static_cast<int>(std::thread::hardware_concurrency());
  nthreads = std::max(1, std::min(nthreads, grid.height));
  Progress bar("irradiance", static_cast<std::size_t>(grid.height), grid.progress && stderr_is_terminal());
  std::atomic<int> next_row{0};
  detail::parallel_for(static_cast<std::size_t>(nthreads), [&](std::size_t) {
    for (int j = next_row++; j < grid.height; j = next_row++) {
      for (int i = 0; i < grid.width; ++i) {
        const auto [x, y] = pixel_centre(grid, i, j);
        const std::size_t k = static_cast<std::size_t>(j) * grid.width + i;
        Irradiance_interval sum;
        for (std::size_t r = 0; r < ranks.size(); ++r) {
          const Light_irradiance li = light_irradiance(vc, ranks[r], x, y);
          float unused;
          store(li.bound, img.per_light[r][k], unused);
          sum.lo += li.bound.lo;  // a sum of certified enclosures, rounded outwards below
          sum.hi += li.bound.hi;
        }
        if (ranks.size() > 1) {
          sum.lo = std::nextafter(sum.lo, -1.0) > 0 ? std::nextafter(sum.lo, -1.0) : 0.0;
          sum.hi = sum.hi > 0 ? std::nextafter(sum.hi, 1e300) : 0.0;
        }
        store(sum, img.total[k], img.error[k]);
      }
      bar.advance();
    }
    release_thread_caches();
  });
  bar.finish();
  return img;
}

std::string irradiance_exr(const Irradiance_image& img, bool with_error) {
  std::vector<Exr_channel> ch;
  ch.push_back({"total", img.total});
  for (std::size_t l = 0; l < img.per_light.size(); ++l) {
    const std::string& name = img.light_names[l];
    ch.push_back({name == "total" || name == "error" || name.rfind("light.", 0) == 0 ? "light." + name : name,
                  img.per_light[l]});
  }
  if (with_error) ch.push_back({"error", img.error});
  return encode_exr(img.width, img.height, ch);
}

namespace {

// A perceptual map from black through purple and orange to pale yellow (after matplotlib's
// "inferno"), linear between nine samples: drawing only.
std::array<std::uint8_t, 3> colour_map(double t) {
  static const double c[9][3] = {{0, 0, 4},       {31, 12, 72},   {85, 15, 109},  {136, 34, 106}, {186, 54, 85},
                                 {227, 89, 51},   {249, 140, 10}, {249, 201, 50}, {252, 255, 164}};
  t = std::clamp(t, 0.0, 1.0) * 8;
  const int a = std::min(7, static_cast<int>(t));
  const double f = t - a;
  std::array<std::uint8_t, 3> out;
  for (int k = 0; k < 3; ++k) out[k] = static_cast<std::uint8_t>(std::lround(c[a][k] + f * (c[a + 1][k] - c[a][k])));
  return out;
}

// Digits and the characters of "%.3g" in a 3 x 5 pixel font (rows top to bottom, 3 bits each).
const std::array<int, 5>* glyph(char ch) {
  static const std::array<int, 5> digits[10] = {{7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7},
                                                {5, 5, 7, 1, 1}, {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1},
                                                {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7}};
  static const std::array<int, 5> dot{0, 0, 0, 0, 2}, minus{0, 0, 7, 0, 0}, plus{0, 2, 7, 2, 0}, e{0, 7, 7, 4, 7};
  if (ch >= '0' && ch <= '9') return &digits[ch - '0'];
  if (ch == '.') return &dot;
  if (ch == '-') return &minus;
  if (ch == '+') return &plus;
  if (ch == 'e') return &e;
  return nullptr;
}

void draw_text(std::vector<std::uint8_t>& rgb, int W, int H, int x, int y, const std::string& s, int scale) {
  for (char ch : s) {
    if (const auto* g = glyph(ch))
      for (int r = 0; r < 5; ++r)
        for (int c = 0; c < 3; ++c)
          if ((*g)[r] >> (2 - c) & 1)
            for (int dy = 0; dy < scale; ++dy)
              for (int dx = 0; dx < scale; ++dx) {
                const int px = x + c * scale + dx, py = y + r * scale + dy;
                if (px < 0 || py < 0 || px >= W || py >= H) continue;
                for (int k = 0; k < 3; ++k) rgb[3 * (static_cast<std::size_t>(py) * W + px) + k] = 20;
              }
    x += 4 * scale;
  }
}

}  // namespace

std::string irradiance_png(const Irradiance_image& img) {
  const int scale = std::max(1, std::min(img.height / 120, 4));
  const int bar_w = 12 * scale, margin = 6 * scale, label_w = 4 * scale * 9;
  const int W = img.width + margin + bar_w + margin + label_w, H = img.height;
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(W) * H * 3, 255);
  const double top = img.max_total() > 0 ? img.max_total() : 1.0;
  for (int j = 0; j < img.height; ++j)
    for (int i = 0; i < img.width; ++i) {
      const auto c = colour_map(img.total[static_cast<std::size_t>(j) * img.width + i] / top);
      for (int k = 0; k < 3; ++k) rgb[3 * (static_cast<std::size_t>(j) * W + i) + k] = c[k];
    }
  const int bx = img.width + margin;
  for (int j = 0; j < H; ++j) {
    const auto c = colour_map(H > 1 ? 1.0 - static_cast<double>(j) / (H - 1) : 1.0);
    for (int i = bx; i < bx + bar_w; ++i)
      for (int k = 0; k < 3; ++k) rgb[3 * (static_cast<std::size_t>(j) * W + i) + k] = c[k];
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", static_cast<double>(img.max_total()));
  draw_text(rgb, W, H, bx + bar_w + margin, 0, buf, scale);
  draw_text(rgb, W, H, bx + bar_w + margin, H - 5 * scale, "0", scale);
  return encode_png(W, H, rgb);
}

}  // namespace penumbra
