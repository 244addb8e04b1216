// Reference images: exact pixel centres, labels equal to the classifier's, independence from the
// thread count, a readable PNG.
#include "penumbra/colour.h"
#include "penumbra/raster.h"
#include "test_support.h"

#include <png.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

using namespace penumbra;

TEST(Raster, PixelCentresAreExact) {
  Raster_options o;
  o.x0 = -1;
  o.x1 = 2;
  o.y0 = 0;
  o.y1 = 1;
  o.width = 3;
  o.height = 4;
  EXPECT_EQ(pixel_centre(o, 0, 0), std::make_pair(Rational(-1, 2), Rational(7, 8)));
  EXPECT_EQ(pixel_centre(o, 2, 3), std::make_pair(Rational(3, 2), Rational(1, 8)));
}

TEST(Raster, LabelsAreTheClassifiersAndDoNotDependOnThreads) {
  const Scene s = penumbra::testing::load("single_occluder.json");
  const View_classifier vc(s);
  Raster_options o;
  o.x0 = -4;
  o.x1 = 4;
  o.y0 = -4;
  o.y1 = 4;
  o.width = 33;
  o.height = 17;
  o.threads = 1;
  const Raster one = rasterize(vc, o);
  o.threads = 3;
  const Raster three = rasterize(vc, o);
  EXPECT_EQ(one.labels, three.labels);
  int counts[4] = {0, 0, 0, 0};
  for (int j = 0; j < o.height; ++j)
    for (int i = 0; i < o.width; ++i) {
      const auto [x, y] = pixel_centre(o, i, j);
      ASSERT_EQ(one.at(i, j), vc.classify(x, y).combined);
      ++counts[static_cast<int>(one.at(i, j))];
      // The known answer of this scene.
      const Rational m = std::max(CGAL::abs(x), CGAL::abs(y));
      const Label expect = m <= 1 ? Label::umbra : m < 3 ? Label::penumbra : m == 3 ? Label::penumbra_full : Label::full;
      ASSERT_EQ(one.at(i, j), expect) << x << " " << y;
    }
  EXPECT_GT(counts[0], 0);
  EXPECT_GT(counts[1], 0);
  EXPECT_GT(counts[2], 0);
}

TEST(Raster, WritesAPngWithTheLegendColours) {
  Raster r;
  r.width = 2;
  r.height = 1;
  r.labels = {Label::umbra, Label::full};
  const std::string path = penumbra::testing::temp_dir() + "/r.png";
  write_png(r, path);
  FILE* f = std::fopen(path.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  png_read_info(png, info);
  EXPECT_EQ(png_get_image_width(png, info), 2u);
  EXPECT_EQ(png_get_image_height(png, info), 1u);
  std::vector<png_byte> row(png_get_rowbytes(png, info));
  png_read_row(png, row.data(), nullptr);
  const auto u = label_colour(Label::umbra), fl = label_colour(Label::full);
  EXPECT_EQ(row[0], u[0]);
  EXPECT_EQ(row[1], u[1]);
  EXPECT_EQ(row[5], fl[2]);
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
}
