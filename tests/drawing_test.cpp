// Drawings: scanline fill with holes and the y-up convention, thick and dashed curves, SVG
// structure and coordinates, atomic writers, bad windows.
#include "penumbra/drawing.h"
#include "penumbra/io.h"
#include "penumbra/colour.h"
#include "penumbra/png.h"
#include "penumbra/raster.h"  // both write_png overloads must coexist
#include "test_support.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

using namespace penumbra;

namespace {

using Rgb = std::array<std::uint8_t, 3>;
using Ring = std::vector<std::array<double, 2>>;

const Rgb kWhite{255, 255, 255};
const Rgb kFill{32, 32, 48};
const Rgb kCurve{230, 60, 40};

Ring rect(double xa, double ya, double xb, double yb, bool clockwise = false) {
  Ring r{{xa, ya}, {xb, ya}, {xb, yb}, {xa, yb}};
  if (clockwise) std::reverse(r.begin(), r.end());
  return r;
}

Drawing window(double x0, double y0, double x1, double y1) {
  Drawing d;
  d.x0 = x0;
  d.y0 = y0;
  d.x1 = x1;
  d.y1 = y1;
  return d;
}

// Square [2,8]^2 with the hole [4,6]^2, in the window [0,10]^2.
Drawing square_with_hole() {
  Drawing d = window(0, 0, 10, 10);
  d.title = "square & hole";
  d.regions.push_back({kFill, "umbra", {{rect(2, 2, 8, 8), rect(4, 4, 6, 6, true)}}});
  return d;
}

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  Rgb at(int i, int j) const {
    const std::size_t k = 3 * (static_cast<std::size_t>(j) * width + i);
    return {rgb.at(k), rgb.at(k + 1), rgb.at(k + 2)};
  }
};

Image draw(const Drawing& d, int width) {
  Image im;
  im.width = width;
  im.rgb = drawing_to_rgb(d, width, im.height);
  EXPECT_EQ(im.rgb.size(), static_cast<std::size_t>(im.width) * im.height * 3);
  return im;
}

// The pixel containing the plane point (x, y).
Rgb at_plane(const Drawing& d, const Image& im, double x, double y) {
  const int i = static_cast<int>(std::floor((x - d.x0) / (d.x1 - d.x0) * im.width));
  const int j = static_cast<int>(std::floor((d.y1 - y) / (d.y1 - d.y0) * im.height));
  return im.at(i, j);
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

// The numbers of the `points` attribute of the k-th <polyline.
std::vector<double> polyline_numbers(const std::string& svg, std::size_t k) {
  std::size_t p = 0;
  for (std::size_t n = 0; n <= k; ++n) {
    p = svg.find("<polyline", p);
    if (p == std::string::npos) return {};
    if (n < k) ++p;
  }
  const std::size_t a = svg.find("points=\"", p) + 8;
  const std::size_t b = svg.find('"', a);
  std::string pts = svg.substr(a, b - a);
  for (char& c : pts)
    if (c == ',') c = ' ';
  std::istringstream is(pts);
  std::vector<double> v;
  for (double x; is >> x;) v.push_back(x);
  return v;
}

}  // namespace

TEST(Drawing, SquareWithHoleIsFilledEvenOdd) {
  const Drawing d = square_with_hole();
  const Image im = draw(d, 100);
  EXPECT_EQ(im.height, 100);
  EXPECT_EQ(at_plane(d, im, 3, 3), kFill);
  EXPECT_EQ(at_plane(d, im, 7, 5), kFill);
  EXPECT_EQ(at_plane(d, im, 5, 5), kWhite);  // the hole
  EXPECT_EQ(at_plane(d, im, 9, 9), kWhite);
  EXPECT_EQ(at_plane(d, im, 1, 5), kWhite);
  // Exactly the pixels whose centre is in [2,8]^2 minus [4,6]^2: 60*60 - 20*20.
  int filled = 0;
  for (int j = 0; j < im.height; ++j)
    for (int i = 0; i < im.width; ++i) filled += im.at(i, j) == kFill;
  EXPECT_EQ(filled, 60 * 60 - 20 * 20);
}

TEST(Drawing, HoleOrientationAndExplicitClosingDoNotMatter) {
  Drawing d = window(0, 0, 10, 10);
  Ring outer = rect(2, 2, 8, 8);
  outer.push_back(outer.front());  // closed explicitly
  d.regions.push_back({kFill, "r", {{outer, rect(4, 4, 6, 6, /*clockwise=*/false)}}});
  const Image im = draw(d, 100);
  EXPECT_EQ(at_plane(d, im, 3, 3), kFill);
  EXPECT_EQ(at_plane(d, im, 5, 5), kWhite);
}

TEST(Drawing, HeightFollowsTheAspectRatio) {
  Drawing d = square_with_hole();
  EXPECT_EQ(draw(d, 100).height, 100);
  d.x1 = 20;  // 2:1
  const Image im = draw(d, 100);
  EXPECT_EQ(im.height, 50);
  EXPECT_EQ(at_plane(d, im, 3, 3), kFill);
  EXPECT_EQ(at_plane(d, im, 5, 5), kWhite);
  EXPECT_EQ(at_plane(d, im, 15, 5), kWhite);
  EXPECT_EQ(drawing_height_px(d, 100), 50);
}

TEST(Drawing, YAxisPointsUp) {
  Drawing d = window(0, 0, 10, 10);
  d.regions.push_back({kFill, "top", {{rect(0, 5, 10, 10)}}});
  const Image im = draw(d, 100);
  EXPECT_EQ(im.at(50, 10), kFill);   // near the top
  EXPECT_EQ(im.at(50, 90), kWhite);  // near the bottom
  EXPECT_EQ(im.at(50, 49), kFill);
  EXPECT_EQ(im.at(50, 50), kWhite);
}

TEST(Drawing, LaterRegionsAreOnTop) {
  Drawing d = window(0, 0, 10, 10);
  const Rgb second{1, 2, 3};
  d.regions.push_back({kFill, "a", {{rect(0, 0, 10, 10)}}});
  d.regions.push_back({second, "b", {{rect(0, 0, 5, 10)}}});
  const Image im = draw(d, 100);
  EXPECT_EQ(at_plane(d, im, 2, 5), second);
  EXPECT_EQ(at_plane(d, im, 8, 5), kFill);
}

TEST(Drawing, ThickHorizontalCurveColoursTheMiddleRow) {
  Drawing d = window(0, 0, 10, 10);
  d.curves.push_back({kCurve, 3.0, false, {{1, 5}, {9, 5}}});
  const Image im = draw(d, 100);
  // y = 5 is the boundary between rows 49 and 50; width 3 covers rows 48..51.
  for (int j = 48; j <= 51; ++j) EXPECT_EQ(im.at(50, j), kCurve) << "row " << j;
  EXPECT_EQ(im.at(50, 46), kWhite);
  EXPECT_EQ(im.at(50, 53), kWhite);
  EXPECT_EQ(im.at(50, 10), kWhite);
  EXPECT_EQ(im.at(5, 50), kWhite);   // before the start (x = 0.55 < 1 - 1.5 px)
  EXPECT_EQ(im.at(95, 50), kWhite);  // after the end
  // Curves are drawn after the regions.
  d.regions.push_back({kFill, "all", {{rect(0, 0, 10, 10)}}});
  const Image over = draw(d, 100);
  EXPECT_EQ(over.at(50, 50), kCurve);
  EXPECT_EQ(over.at(50, 10), kFill);
}

TEST(Drawing, ThinDiagonalCurveIsConnected) {
  Drawing d = window(0, 0, 10, 10);
  d.curves.push_back({kCurve, 1.0, false, {{0, 0}, {10, 10}}});
  const Image im = draw(d, 100);
  for (int j = 0; j < 100; ++j) EXPECT_EQ(im.at(99 - j, j), kCurve) << "row " << j;
  EXPECT_EQ(im.at(10, 10), kWhite);
}

TEST(Drawing, DashedCurveIsSixOnFourOff) {
  Drawing d = window(0, 0, 100, 10);  // 1 px per unit
  d.curves.push_back({kCurve, 1.0, true, {{0, 5.5}, {40, 5.5}, {100, 5.5}}});  // through the centres of row 4
  const Image im = draw(d, 100);
  ASSERT_EQ(im.height, 10);
  // Dashes [10k, 10k + 6] with round caps of radius 1/2 (the phase carries over the vertex at 40):
  // centres i + 1/2 in [10k - 1/2, 10k + 13/2] are on; i = 10k + 7, 10k + 8 are off; i = 10k + 6 and
  // 10k + 9 are exactly at distance 1/2 (not checked).
  for (int i = 0; i < 100; ++i) {
    const int r = i % 10;
    if (r == 7 || r == 8) {
      EXPECT_EQ(im.at(i, 4), kWhite) << "column " << i;
    } else if (r <= 5) {
      EXPECT_EQ(im.at(i, 4), kCurve) << "column " << i;
    }
  }
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(im.at(i, 3), kWhite);
    EXPECT_EQ(im.at(i, 5), kWhite);
  }
  // Not dashed: the whole row.
  d.curves[0].dashed = false;
  const Image solid = draw(d, 100);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(solid.at(i, 4), kCurve) << "column " << i;
}

TEST(Drawing, CurvesFarOutsideTheWindowAreCheap) {
  Drawing d = window(0, 0, 10, 10);
  d.curves.push_back({kCurve, 2.0, true, {{-1e13, 5}, {1e13, 5}}});
  d.curves.push_back({kCurve, 2.0, true, {{-1e13, -1e13}, {-1e13, 1e13}}});
  const auto t0 = std::chrono::steady_clock::now();
  const Image im = draw(d, 100);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  int on = 0;
  for (int i = 0; i < 100; ++i) on += im.at(i, 50) == kCurve;
  EXPECT_GT(on, 20);
  EXPECT_LT(on, 100);
}

TEST(Drawing, ManyEdgesAreFast) {
  // A 100k-gon (a disc) and 1024 px: scanline fill must be O(rows x crossings).
  Drawing d = window(-1, -1, 1, 1);
  Ring disc;
  const int n = 100000;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * M_PI * k / n;
    disc.push_back({0.9 * std::cos(t), 0.9 * std::sin(t)});
  }
  d.regions.push_back({kFill, "disc", {{disc}}});
  const auto t0 = std::chrono::steady_clock::now();
  const Image im = draw(d, 1024);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  EXPECT_EQ(at_plane(d, im, 0, 0), kFill);
  EXPECT_EQ(at_plane(d, im, 0.85, 0), kFill);
  EXPECT_EQ(at_plane(d, im, 0.95, 0), kWhite);
  EXPECT_EQ(at_plane(d, im, 0.7, 0.7), kWhite);
  int filled = 0;
  for (int j = 0; j < im.height; ++j)
    for (int i = 0; i < im.width; ++i) filled += im.at(i, j) == kFill;
  const double expected = M_PI * 0.81 / 4 * 1024 * 1024;
  EXPECT_NEAR(filled, expected, expected * 0.01);
}

TEST(Drawing, SvgStructure) {
  Drawing d = square_with_hole();
  d.regions.push_back({{1, 2, 3}, "penumbra <&>", {{rect(0, 0, 1, 1)}, {rect(9, 9, 10, 10)}}});
  d.curves.push_back({kCurve, 2.0, false, {{0, 10}, {10, 10}, {10, 0}}});
  d.curves.push_back({{0, 0, 255}, 1.5, true, {{0, 0}, {5, 5}}});
  d.legend.push_back({"shadow boundary", kCurve});
  const std::string svg = drawing_to_svg(d, 200);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_EQ(count(svg, "<svg"), 1u);
  EXPECT_NE(svg.find("viewBox=\"0 0 200 200\""), std::string::npos);
  EXPECT_NE(svg.find("width=\"200\" height=\"200\""), std::string::npos);
  EXPECT_EQ(count(svg, "<path"), 2u);
  EXPECT_EQ(count(svg, "fill-rule=\"evenodd\""), 2u);
  EXPECT_EQ(count(svg, "<polyline"), 2u);
  EXPECT_EQ(count(svg, "stroke-dasharray"), 1u);
  EXPECT_NE(svg.find("<title>square &amp; hole</title>"), std::string::npos);
  EXPECT_NE(svg.find(">umbra</text>"), std::string::npos);
  EXPECT_NE(svg.find(">penumbra &lt;&amp;&gt;</text>"), std::string::npos);
  EXPECT_NE(svg.find(">shadow boundary</text>"), std::string::npos);
  EXPECT_EQ(svg.find("<&>"), std::string::npos);  // escaped
  EXPECT_NE(svg.find("#202030"), std::string::npos);  // kFill
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  // The hole is in the same path as the outer ring: two subpaths in the first path.
  const std::size_t p = svg.find("<path");
  const std::string path = svg.substr(p, svg.find("/>", p) - p);
  EXPECT_EQ(count(path, "M"), 2u);
  EXPECT_EQ(count(path, "Z"), 2u);
  // y flipped: plane (0,10) -> (0,0), (10,10) -> (200,0), (10,0) -> (200,200).
  EXPECT_EQ(polyline_numbers(svg, 0), (std::vector<double>{0, 0, 200, 0, 200, 200}));
  EXPECT_EQ(polyline_numbers(svg, 1), (std::vector<double>{0, 200, 100, 100}));
  // The outer ring's first point, plane (2,2) -> (40, 160).
  EXPECT_NE(path.find("M40,160"), std::string::npos) << path;
}

TEST(Drawing, SvgHeightFollowsTheAspectRatio) {
  Drawing d = window(0, 0, 20, 10);
  d.curves.push_back({kCurve, 1.5, false, {{20, 10}, {0, 0}}});
  const std::string svg = drawing_to_svg(d, 100);
  EXPECT_NE(svg.find("viewBox=\"0 0 100 50\""), std::string::npos);
  EXPECT_EQ(polyline_numbers(svg, 0), (std::vector<double>{100, 0, 0, 50}));
}

TEST(Drawing, SvgIsWellFormedXml) {
  Drawing d = square_with_hole();
  d.title = std::string("ctl\x01 bad\xff utf8 \xc3\xa9 \"q\" 'a'");
  d.legend.push_back({"x<y", kCurve});
  const std::string svg = drawing_to_svg(d, 64);
  EXPECT_EQ(svg.find('\x01'), std::string::npos);
  EXPECT_EQ(svg.find('\xff'), std::string::npos);
  EXPECT_NE(svg.find("\xc3\xa9"), std::string::npos);
  // When xmllint is installed, it must accept the file.
  if (std::system("command -v xmllint >/dev/null 2>&1") == 0) {
    const std::string dir = penumbra::testing::temp_dir();
    write_svg(d, dir + "/a.svg", 64);
    EXPECT_EQ(std::system(("xmllint --noout " + dir + "/a.svg").c_str()), 0);
    std::filesystem::remove_all(dir);
  }
}

TEST(Drawing, WritersCreateFiles) {
  const std::string dir = penumbra::testing::temp_dir();
  const Drawing d = square_with_hole();
  write_svg(d, dir + "/a.svg");
  write_png(d, dir + "/a.png", 64);
  const std::string svg = slurp(dir + "/a.svg");
  EXPECT_EQ(svg, drawing_to_svg(d));
  const std::string png = slurp(dir + "/a.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  int h = 0;
  EXPECT_EQ(png, encode_png(64, 64, drawing_to_rgb(d, 64, h)));
  // Only the two files: no temporary left behind.
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 2);
  std::filesystem::remove_all(dir);
}

TEST(Drawing, WritingIntoAMissingDirectoryThrowsAndLeavesNoFile) {
  const std::string dir = penumbra::testing::temp_dir();
  const std::string missing = dir + "/no/such/dir";
  const Drawing d = square_with_hole();
  EXPECT_THROW(write_svg(d, missing + "/a.svg"), Output_error);
  EXPECT_THROW(write_png(d, missing + "/a.png", 32), Output_error);
  EXPECT_FALSE(std::filesystem::exists(missing + "/a.svg"));
  EXPECT_FALSE(std::filesystem::exists(missing + "/a.png"));
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  std::filesystem::remove_all(dir);
}

TEST(Drawing, BadWindowOrWidthThrows) {
  int h = 0;
  Drawing d = square_with_hole();
  d.x1 = d.x0;  // x0 >= x1
  EXPECT_THROW(drawing_to_svg(d), penumbra::Error);
  EXPECT_THROW(drawing_to_rgb(d, 100, h), penumbra::Error);
  d.x1 = -1;
  EXPECT_THROW(drawing_to_svg(d), penumbra::Error);
  d = square_with_hole();
  d.y0 = 10;  // y0 >= y1
  EXPECT_THROW(drawing_to_rgb(d, 100, h), penumbra::Error);
  d = square_with_hole();
  d.x1 = NAN;
  EXPECT_THROW(drawing_to_rgb(d, 100, h), penumbra::Error);
  d = square_with_hole();
  EXPECT_THROW(drawing_to_rgb(d, 0, h), penumbra::Error);
  EXPECT_THROW(drawing_to_svg(d, -5), penumbra::Error);
  d.y1 = 1e9;  // far too tall
  EXPECT_THROW(drawing_to_rgb(d, 100, h), penumbra::Error);
  // A bad window is reported before any file is touched.
  const std::string dir = penumbra::testing::temp_dir();
  d = square_with_hole();
  d.x0 = 20;
  EXPECT_THROW(write_svg(d, dir + "/a.svg"), penumbra::Error);
  EXPECT_THROW(write_png(d, dir + "/a.png"), penumbra::Error);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  std::filesystem::remove_all(dir);
}

TEST(Drawing, NonFiniteCoordinatesThrow) {
  int h = 0;
  Drawing d = window(0, 0, 10, 10);
  d.regions.push_back({kFill, "r", {{Ring{{0, 0}, {NAN, 1}, {1, 1}}}}});
  EXPECT_THROW(drawing_to_rgb(d, 10, h), penumbra::Error);
  EXPECT_THROW(drawing_to_svg(d, 10), penumbra::Error);
  d.regions.clear();
  d.curves.push_back({kCurve, 1.5, false, {{0, 0}, {INFINITY, 1}}});
  EXPECT_THROW(drawing_to_rgb(d, 10, h), penumbra::Error);
  EXPECT_THROW(drawing_to_svg(d, 10), penumbra::Error);
}
