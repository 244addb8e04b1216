// Tests of irradiance_image.h and exr.h: irradiance images.
// 1. Pixel placement and the stored guarantee: over a lone square light parallel to the plane,
//    every pixel's total is within its stored error of the closed form at the pixel's centre
//    (computed here from the corner formula of a rectangle, independently of the library); the
//    window is asymmetric, so a flipped or transposed image fails.
// 2. Zero exactly in the umbra (value and error), the unoccluded closed form in full light.
// 3. Two lights: the total is the sum of the channels within the error; one light selected.
// 4. Threads: the same image on one and two threads.
// 5. OpenEXR: decode(encode(image)) gives the same floats, channels named after the lights.
// 6. The PNG has the image's size plus the colour bar.
#include "penumbra/exr.h"
#include "penumbra/irradiance_image.h"
#include "penumbra/generate.h"

#include "test_support.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace penumbra;
using penumbra::testing::load;

namespace {

// Irradiance (unit radiance, cosine-weighted solid angle) at q = origin from the rectangle
// [0, x] x [0, y] parallel to the plane at height h, one corner above q (the classical form
// factor times pi); odd in x and in y, so that a rectangle anywhere is the signed sum over its
// corners.
double corner(double x, double y, double h) {
  const double X = x / h, Y = y / h;
  const double sx = std::sqrt(1 + X * X), sy = std::sqrt(1 + Y * Y);
  return 0.5 * (X / sx * std::atan(Y / sx) + Y / sy * std::atan(X / sy));
}

double rectangle(double x0, double y0, double x1, double y1, double h, double qx, double qy) {
  x0 -= qx;
  x1 -= qx;
  y0 -= qy;
  y1 -= qy;
  return corner(x1, y1, h) - corner(x0, y1, h) - corner(x1, y0, h) + corner(x0, y0, h);
}

Raster_options grid(double x0, double y0, double x1, double y1, int w, int h) {
  Raster_options o;
  o.x0 = x0;
  o.y0 = y0;
  o.x1 = x1;
  o.y1 = y1;
  o.width = w;
  o.height = h;
  return o;
}

double centre_x(const Raster_options& o, int i) { return to_double(pixel_centre(o, i, 0).first); }
double centre_y(const Raster_options& o, int j) { return to_double(pixel_centre(o, 0, j).second); }

}  // namespace

TEST(IrradianceImage, LoneSquareLightMatchesTheClosedFormAtEveryPixelCentre) {
  // Light [-1,1]^2 at height 2 (tests/data/irradiance/square_light.json).
  const Scene s = load("irradiance/square_light.json");
  const View_classifier vc(s);
  const Raster_options o = grid(-3, -1, 5, 4, 9, 7);
  const Irradiance_image img = irradiance_image(vc, o);
  ASSERT_EQ(img.width, 9);
  ASSERT_EQ(img.height, 7);
  ASSERT_EQ(img.light_names, std::vector<std::string>{"L"});
  for (int j = 0; j < 7; ++j)
    for (int i = 0; i < 9; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * 9 + i;
      const double want = rectangle(-1, -1, 1, 1, 2, centre_x(o, i), centre_y(o, j));
      EXPECT_LE(std::abs(img.total[k] - want), img.error[k] + 1e-15) << i << "," << j;
      EXPECT_GT(img.error[k], 0);
      EXPECT_LE(img.error[k], 1e-7 * want + 1e-30);  // float rounding dominates the certified 1e-9
      EXPECT_EQ(img.per_light[0][k], img.total[k]);
    }
  // Row 0 is the top (y1): the brightest pixel is the one nearest (0, 0): column 3, row 5 (x = 1/9, y = 1/14).
  std::size_t best = 0;
  for (std::size_t k = 0; k < img.total.size(); ++k)
    if (img.total[k] > img.total[best]) best = k;
  const double bx = centre_x(o, static_cast<int>(best % 9)), by = centre_y(o, static_cast<int>(best / 9));
  EXPECT_LT(std::abs(bx), 0.5) << bx;
  EXPECT_LT(std::abs(by), 0.5) << by;
}

TEST(IrradianceImage, ZeroInTheUmbraClosedFormInFullLight) {
  // Square light [-1,1]^2 at z = 10 over the square [-1,1]^2 at z = 5: umbra |x|,|y| <= 1,
  // full light beyond max(|x|,|y|) = 3 (tests/data/single_occluder.json's comment).
  const Scene s = load("single_occluder.json");
  const View_classifier vc(s);
  const Raster_options o = grid(-5, -5, 5, 5, 20, 20);
  const Irradiance_image img = irradiance_image(vc, o);
  int umbra = 0, full = 0;
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * 20 + i;
      const double x = centre_x(o, i), y = centre_y(o, j), m = std::max(std::abs(x), std::abs(y));
      if (m < 1) {
        ++umbra;
        EXPECT_EQ(img.total[k], 0.0f);
        EXPECT_EQ(img.error[k], 0.0f);
      } else if (m > 3) {
        ++full;
        EXPECT_LE(std::abs(img.total[k] - rectangle(-1, -1, 1, 1, 10, x, y)), img.error[k] + 1e-15);
      } else {
        EXPECT_GT(img.total[k], 0.0f);
        EXPECT_LT(img.total[k], rectangle(-1, -1, 1, 1, 10, x, y));
      }
    }
  EXPECT_EQ(umbra, 16);
  EXPECT_GT(full, 100);
}

TEST(IrradianceImage, TwoLightsOneLightAndThreads) {
  Generator_options g = penumbra::testing::generator_options(Scene_family::cube, 6, 6, 2, 2);
  const Scene s = generate_scene(g);
  const View_classifier vc(s);
  Raster_options o = grid(-2, -2, 12, 12, 12, 10);
  o.threads = 2;
  const Irradiance_image two = irradiance_image(vc, o);
  ASSERT_EQ(two.per_light.size(), 2u);
  o.threads = 1;
  const Irradiance_image one_thread = irradiance_image(vc, o);
  EXPECT_EQ(two.total, one_thread.total);
  EXPECT_EQ(two.error, one_thread.error);
  double sum = 0;
  for (std::size_t k = 0; k < two.total.size(); ++k) {
    const double parts = static_cast<double>(two.per_light[0][k]) + two.per_light[1][k];
    EXPECT_LE(std::abs(two.total[k] - parts), two.error[k] + 1e-7 * parts + 1e-30) << k;
    sum += two.total[k];
  }
  EXPECT_GT(sum, 0);
  o.light_rank = 1;
  const Irradiance_image only = irradiance_image(vc, o);
  ASSERT_EQ(only.per_light.size(), 1u);
  EXPECT_EQ(only.light_names[0], two.light_names[1]);
  EXPECT_EQ(only.per_light[0], two.per_light[1]);
  EXPECT_EQ(only.total, two.per_light[1]);
  o.light_rank = 2;
  EXPECT_THROW(irradiance_image(vc, o), Error);
  o.light_rank = -1;
  o.width = 0;
  EXPECT_THROW(irradiance_image(vc, o), Error);
}

TEST(IrradianceImage, OpenExrRoundTripAndPng) {
  if (!exr_supported()) GTEST_SKIP() << "built without OpenEXR";
  const Scene s = load("single_occluder.json");
  const View_classifier vc(s);
  const Irradiance_image img = irradiance_image(vc, grid(-5, -4, 5, 5, 11, 8));
  int w = 0, h = 0;
  std::vector<Exr_channel> ch;
  decode_exr(irradiance_exr(img, true), w, h, ch);
  EXPECT_EQ(w, 11);
  EXPECT_EQ(h, 8);
  ASSERT_EQ(ch.size(), 3u);  // sorted by name
  EXPECT_EQ(ch[0].name, "L");
  EXPECT_EQ(ch[1].name, "error");
  EXPECT_EQ(ch[2].name, "total");
  EXPECT_EQ(ch[0].values, img.per_light[0]);
  EXPECT_EQ(ch[1].values, img.error);
  EXPECT_EQ(ch[2].values, img.total);
  decode_exr(irradiance_exr(img, false), w, h, ch);
  EXPECT_EQ(ch.size(), 2u);
  EXPECT_THROW(decode_exr("not an EXR file", w, h, ch), Error);
  // The PNG: 8 rows, wider than the image by the colour bar; its IHDR says so.
  const std::string png = irradiance_png(img);
  ASSERT_GT(png.size(), 24u);
  const auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned>(static_cast<unsigned char>(png[at])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(png[at + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(png[at + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(png[at + 3]));
  };
  EXPECT_GT(be32(16), 11u);
  EXPECT_EQ(be32(20), 8u);
}
