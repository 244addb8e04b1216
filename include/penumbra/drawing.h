// penumbra/drawing.h -- pictures of labelled regions and curves, written as SVG or PNG.
//
// Concept: a Drawing is a 2D picture of the window [x0, x1] x [y0, y1] of the plane (plane
// coordinates, y axis pointing up): filled regions (each a GeoJSON-like set of polygons with holes,
// filled with the even-odd rule over all its rings) and polylines, with a title and a legend.
// Doubles only, for drawing: nothing exact is decided here, and a picture never feeds a decision.
// Pixels follow raster.h: pixel (i, j) (column i from the left, row j from the top) has the centre
// x = x0 + (i + 1/2)(x1 - x0)/width, y = y1 - (j + 1/2)(y1 - y0)/height.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace penumbra {

// One filled region (a GeoJSON-like polygon set).
struct Drawing_region {
  std::array<std::uint8_t, 3> rgb{};  // fill colour
  std::string name;                   // legend text, e.g. "umbra"
  // Polygons; each polygon = rings; ring 0 outer (counter-clockwise), others holes (clockwise).
  // Rings are closed implicitly (last point != first point is fine; equal is fine too).
  // Filling is even-odd over all rings of the region, so orientation does not change the picture.
  std::vector<std::vector<std::vector<std::array<double, 2>>>> polygons;
};

// One polyline, stroked with round caps and joins.
struct Drawing_curve {
  std::array<std::uint8_t, 3> rgb{};
  double width_px = 1.5;  // stroke width in output pixels (PNG: at least 1 pixel is drawn)
  bool dashed = false;    // 6 px on, 4 px off, along the polyline
  std::vector<std::array<double, 2>> polyline;
};

struct Drawing {
  double x0 = 0, y0 = 0, x1 = 1, y1 = 1;  // the window in plane coordinates (x0<x1, y0<y1); y axis points UP
  std::string title;                      // drawn at the top (SVG: <title> and a text line; PNG: omitted)
  std::vector<Drawing_region> regions;    // drawn in order (later ones on top)
  std::vector<Drawing_curve> curves;      // drawn after the regions
  std::vector<std::pair<std::string, std::array<std::uint8_t, 3>>> legend;  // extra legend entries for curves
};

// Height in pixels of a picture of the window `width_px` wide: round(width_px * (y1-y0)/(x1-x0)),
// at least 1. Throws a bad-input Error (error.h) on a bad window (not finite, x0 >= x1 or y0 >= y1) or a
// bad size (width or height not in [1, 16384]).
int drawing_height_px(const Drawing& d, int width_px);

// SVG text. Width in px = width_px, height from the window's aspect ratio (drawing_height_px);
// viewBox "0 0 width height" in output pixels. Plane y up -> SVG y down (plane y1 is SVG y 0).
// Regions as <path> with fill-rule="evenodd" (all rings of a region in one path), curves as
// <polyline>, the title as <title> and a text line at the top, and a legend box in the top right
// corner (one swatch + name per region, plus `legend` entries). Throws a bad-input Error on a
// bad window or width, or on a non-finite coordinate.
std::string drawing_to_svg(const Drawing& d, int width_px = 800);

// RGB raster (row-major from the top, width*height*3 bytes), background white. Each pixel centre is
// tested against each region with the even-odd rule over all its rings (scanline fill; a centre on
// an edge belongs to the region when the region lies to its right or above it), then curves are
// drawn as anti-aliasing-free thick lines of width_px (pixels whose centre is within width_px/2 of
// the polyline; dashed: 6 px on, 4 px off). No title, no legend. Sets height_px. Throws as
// drawing_to_svg.
std::vector<std::uint8_t> drawing_to_rgb(const Drawing& d, int width_px, int& height_px);

// PNG bytes of drawing_to_rgb (png.h). Throws as drawing_to_svg.
std::string drawing_to_png(const Drawing& d, int width_px = 1024);

// Writers through penumbra::write_file_atomically (files.h), so a failure throws penumbra::Output_error
// and leaves no file. Throw a bad-input Error on a bad window or width (before touching the file
// system). For several outputs of one command written all or nothing, write the bytes of
// drawing_to_svg / drawing_to_png with write_files_atomically (files.h).
void write_svg(const Drawing& d, const std::string& path, int width_px = 800);
void write_png(const Drawing& d, const std::string& path, int width_px = 1024);

}  // namespace penumbra
