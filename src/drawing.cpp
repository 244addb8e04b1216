// Drawings as SVG text and RGB rasters (doubles only; nothing exact is decided here).
#include "penumbra/drawing.h"

#include "penumbra/error.h"
#include "penumbra/files.h"
#include "penumbra/png.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace penumbra {
namespace {

constexpr int kMaxSide = 16384;

// The window mapped to output pixels: u = (x - x0) * su (right), v = (y1 - y) * sv (down).
struct Pixel_map {
  double x0, y1, su, sv;
  int width, height;

  std::array<double, 2> operator()(const std::array<double, 2>& p, const char* what) const {
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]))
      throw Error(Error_kind::bad_input, std::string("drawing: non-finite coordinate in ") + what);
    const std::array<double, 2> q{(p[0] - x0) * su, (y1 - p[1]) * sv};
    if (!std::isfinite(q[0]) || !std::isfinite(q[1]))
      throw Error(Error_kind::bad_input, std::string("drawing: coordinate too large for the window in ") + what);
    return q;
  }
};

Pixel_map pixel_map(const Drawing& d, int width_px) {
  const int h = drawing_height_px(d, width_px);
  return {d.x0, d.y1, width_px / (d.x1 - d.x0), h / (d.y1 - d.y0), width_px, h};
}

// ---------------------------------------------------------------------------------------------
// Scanline fill.

struct Edge {
  double vmin, vmax;  // vmin < vmax
  double u_at_vmin;   // u at v = vmin
  double dudv;        // du / dv
};

// All non-horizontal edges of all rings of a region that cross some row centre line, sorted by vmin.
std::vector<Edge> region_edges(const Drawing_region& r, const Pixel_map& m) {
  std::vector<Edge> edges;
  std::vector<std::array<double, 2>> ring_px;
  for (const auto& polygon : r.polygons)
    for (const auto& ring : polygon) {
      ring_px.clear();
      for (const auto& p : ring) ring_px.push_back(m(p, "a region"));
      const std::size_t n = ring_px.size();
      if (n < 2) continue;
      for (std::size_t k = 0; k < n; ++k) {
        const auto& a = ring_px[k];
        const auto& b = ring_px[(k + 1) % n];  // closed implicitly; a repeated first point gives a null edge
        if (a[1] == b[1]) continue;
        const auto& lo = a[1] < b[1] ? a : b;
        const auto& hi = a[1] < b[1] ? b : a;
        // Rows whose centre v = j + 1/2 satisfies vmin < v <= vmax; skip edges that meet none.
        if (hi[1] < 0.5 || lo[1] >= m.height - 0.5) continue;
        edges.push_back({lo[1], hi[1], lo[0], (hi[0] - lo[0]) / (hi[1] - lo[1])});
      }
    }
  std::sort(edges.begin(), edges.end(), [](const Edge& e, const Edge& f) { return e.vmin < f.vmin; });
  return edges;
}

// Even-odd fill: a centre (u, v) is inside when the number of edges with vmin < v <= vmax crossing
// the row to its left-or-at is odd, i.e. spans [u_2k, u_2k+1) of the sorted crossings. In the plane
// that is: a centre on an edge belongs to the region when the region lies to its right or above.
void fill_region(const Drawing_region& r, const Pixel_map& m, std::vector<std::uint8_t>& rgb) {
  const std::vector<Edge> edges = region_edges(r, m);
  if (edges.empty()) return;
  std::vector<const Edge*> active;
  std::vector<double> xs;
  std::size_t next = 0;
  for (int j = 0; j < m.height; ++j) {
    const double vc = j + 0.5;
    while (next < edges.size() && edges[next].vmin < vc) active.push_back(&edges[next++]);
    active.erase(std::remove_if(active.begin(), active.end(), [vc](const Edge* e) { return e->vmax < vc; }),
                 active.end());
    if (active.empty()) {
      if (next == edges.size()) break;
      continue;
    }
    xs.clear();
    for (const Edge* e : active) xs.push_back(e->u_at_vmin + (vc - e->vmin) * e->dudv);
    std::sort(xs.begin(), xs.end());
    std::uint8_t* row = rgb.data() + static_cast<std::size_t>(j) * m.width * 3;
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      // Centres i + 1/2 in [xs[k], xs[k+1]).
      const double a = std::max(std::ceil(xs[k] - 0.5), 0.0);
      const double b = std::min(std::ceil(xs[k + 1] - 0.5), static_cast<double>(m.width));
      if (!(a < b)) continue;
      for (int i = static_cast<int>(a); i < static_cast<int>(b); ++i) {
        row[3 * i] = r.rgb[0];
        row[3 * i + 1] = r.rgb[1];
        row[3 * i + 2] = r.rgb[2];
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Thick lines: the pixels whose centre is within radius r of a segment (a capsule), row by row.

using P2 = std::array<double, 2>;

void paint_span(std::vector<std::uint8_t>& rgb, const Pixel_map& m, int j, double lo, double hi,
                const std::array<std::uint8_t, 3>& c) {
  // Centres i + 1/2 in [lo, hi].
  const double a = std::max(std::ceil(lo - 0.5), 0.0);
  const double b = std::min(std::floor(hi - 0.5), m.width - 1.0);
  if (!(a <= b)) return;
  std::uint8_t* row = rgb.data() + static_cast<std::size_t>(j) * m.width * 3;
  for (int i = static_cast<int>(a); i <= static_cast<int>(b); ++i) {
    row[3 * i] = c[0];
    row[3 * i + 1] = c[1];
    row[3 * i + 2] = c[2];
  }
}

void draw_capsule(const P2& a, const P2& b, double r, const std::array<std::uint8_t, 3>& c, const Pixel_map& m,
                  std::vector<std::uint8_t>& rgb) {
  const double umin = std::min(a[0], b[0]) - r, umax = std::max(a[0], b[0]) + r;
  const double vmin = std::min(a[1], b[1]) - r, vmax = std::max(a[1], b[1]) + r;
  if (umax < 0 || umin > m.width || vmax < 0 || vmin > m.height) return;
  const int j0 = static_cast<int>(std::max(0.0, std::ceil(vmin - 0.5)));
  const int j1 = static_cast<int>(std::min(m.height - 1.0, std::floor(vmax - 0.5)));
  // The rectangle part: corners a + r n, b + r n, b - r n, a - r n.
  const double du = b[0] - a[0], dv = b[1] - a[1], len = std::hypot(du, dv);
  std::array<P2, 4> quad{};
  const bool has_quad = len > 0;
  if (has_quad) {
    const double nu = -dv / len * r, nv = du / len * r;
    quad = {P2{a[0] + nu, a[1] + nv}, P2{b[0] + nu, b[1] + nv}, P2{b[0] - nu, b[1] - nv}, P2{a[0] - nu, a[1] - nv}};
  }
  for (int j = j0; j <= j1; ++j) {
    const double vc = j + 0.5;
    double lo = INFINITY, hi = -INFINITY;
    for (const P2* p : {&a, &b}) {
      const double dy = vc - (*p)[1];
      if (std::abs(dy) <= r) {
        const double h = std::sqrt(r * r - dy * dy);
        lo = std::min(lo, (*p)[0] - h);
        hi = std::max(hi, (*p)[0] + h);
      }
    }
    if (has_quad)
      for (int k = 0; k < 4; ++k) {
        const P2& p = quad[k];
        const P2& q = quad[(k + 1) % 4];
        if ((p[1] <= vc && vc <= q[1]) || (q[1] <= vc && vc <= p[1])) {
          if (p[1] == q[1]) {
            lo = std::min({lo, p[0], q[0]});
            hi = std::max({hi, p[0], q[0]});
          } else {
            const double x = p[0] + (vc - p[1]) * (q[0] - p[0]) / (q[1] - p[1]);
            lo = std::min(lo, x);
            hi = std::max(hi, x);
          }
        }
      }
    if (lo <= hi) paint_span(rgb, m, j, lo, hi, c);
  }
}

// The part [t0, t1] of the segment a + t (b - a), t in [0, 1], inside the box (Liang-Barsky);
// false when it misses the box.
bool clip_segment(const P2& a, const P2& b, double lo_u, double lo_v, double hi_u, double hi_v, double& t0,
                  double& t1) {
  t0 = 0;
  t1 = 1;
  const double d[2] = {b[0] - a[0], b[1] - a[1]};
  const double lo[2] = {lo_u, lo_v}, hi[2] = {hi_u, hi_v};
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - a[k]) / d[k], tb = (hi[k] - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

P2 lerp(const P2& a, const P2& b, double t) {
  // From the nearer end, so a far endpoint costs as little precision as possible.
  if (t <= 0.5) return {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])};
  return {b[0] - (1 - t) * (b[0] - a[0]), b[1] - (1 - t) * (b[1] - a[1])};
}

void draw_curve(const Drawing_curve& cv, const Pixel_map& m, std::vector<std::uint8_t>& rgb) {
  if (cv.polyline.empty()) return;
  if (!std::isfinite(cv.width_px)) throw Error(Error_kind::bad_input, "drawing: non-finite curve width");
  const double r = std::max(cv.width_px, 1.0) / 2;
  std::vector<P2> pts;
  pts.reserve(cv.polyline.size());
  for (const auto& p : cv.polyline) pts.push_back(m(p, "a curve"));
  if (pts.size() == 1) {
    draw_capsule(pts[0], pts[0], r, cv.rgb, m, rgb);
    return;
  }
  // Segments are clipped to the image grown by r + 2: what is cut off cannot reach a pixel centre.
  const double margin = r + 2;
  const double bu0 = -margin, bv0 = -margin, bu1 = m.width + margin, bv1 = m.height + margin;
  // Dashes: 6 px on, 4 px off, measured along the polyline; `phase` in [0, 10) carries over vertices
  // and is exactly 0 or 6 at the ends of dashes and gaps.
  constexpr double on = 6, period = 10;
  double phase = 0;
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
    const P2& a = pts[k];
    const P2& b = pts[k + 1];
    const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
    if (len == 0) continue;
    double t0, t1;
    const bool visible = clip_segment(a, b, bu0, bv0, bu1, bv1, t0, t1);
    if (!cv.dashed) {
      if (visible) draw_capsule(lerp(a, b, t0), lerp(a, b, t1), r, cv.rgb, m, rgb);
      continue;
    }
    if (!visible) {
      phase = std::fmod(phase + len, period);
      continue;
    }
    phase = std::fmod(phase + t0 * len, period);
    const P2 e = lerp(a, b, t0), f = lerp(a, b, t1);
    const double vis = std::hypot(f[0] - e[0], f[1] - e[1]);
    const P2 dir{(f[0] - e[0]) / vis, (f[1] - e[1]) / vis};
    double pos = 0, rem = vis;
    while (rem > 0) {
      const double to_boundary = phase < on ? on - phase : period - phase;
      const double step = std::min(rem, to_boundary);
      if (phase < on)
        draw_capsule(P2{e[0] + pos * dir[0], e[1] + pos * dir[1]},
                     P2{e[0] + (pos + step) * dir[0], e[1] + (pos + step) * dir[1]}, r, cv.rgb, m, rgb);
      if (step == to_boundary)
        phase = phase < on ? on : 0;
      else
        phase += step;
      rem = step == rem ? 0 : rem - step;
      pos += step;
    }
    phase = std::fmod(phase + (1 - t1) * len, period);
  }
}

// ---------------------------------------------------------------------------------------------
// SVG text.

void append_number(std::string& out, double x) {
  if (x == 0) x = 0;  // no "-0"
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  out += buf;
}

std::string hex_colour(const std::array<std::uint8_t, 3>& c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

// Length of a valid UTF-8 sequence starting at s[i] (0 if invalid).
std::size_t utf8_length(const std::string& s, std::size_t i) {
  const auto c = static_cast<unsigned char>(s[i]);
  std::size_t n;
  unsigned min;
  if (c < 0x80) return 1;
  if ((c & 0xE0) == 0xC0) n = 2, min = 0x80;
  else if ((c & 0xF0) == 0xE0) n = 3, min = 0x800;
  else if ((c & 0xF8) == 0xF0) n = 4, min = 0x10000;
  else return 0;
  if (i + n > s.size()) return 0;
  unsigned cp = c & (0x7F >> n);
  for (std::size_t k = 1; k < n; ++k) {
    const auto d = static_cast<unsigned char>(s[i + k]);
    if ((d & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (d & 0x3F);
  }
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF) || cp == 0xFFFE || cp == 0xFFFF) return 0;
  return n;
}

// Text as XML character data / attribute value: markup escaped, characters XML 1.0 forbids
// (control characters, invalid UTF-8) replaced by '?'.
std::string xml_escape(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    const char c = s[i];
    const std::size_t n = utf8_length(s, i);
    if (n == 0) {
      out += '?';
      ++i;
      continue;
    }
    if (n > 1) {
      out.append(s, i, n);
      i += n;
      continue;
    }
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        out += (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7F ? '?' : c;
    }
    ++i;
  }
  return out;
}

std::size_t utf8_chars(const std::string& s) {
  std::size_t n = 0;
  for (const char c : s) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return n;
}

}  // namespace

int drawing_height_px(const Drawing& d, int width_px) {
  if (!std::isfinite(d.x0) || !std::isfinite(d.y0) || !std::isfinite(d.x1) || !std::isfinite(d.y1) ||
      !(d.x0 < d.x1) || !(d.y0 < d.y1) || !std::isfinite(d.x1 - d.x0) || !std::isfinite(d.y1 - d.y0))
    throw Error(Error_kind::bad_input, "drawing: the window must be finite with x0 < x1 and y0 < y1");
  if (width_px < 1 || width_px > kMaxSide)
    throw Error(Error_kind::bad_input, "drawing: the width must be between 1 and " + std::to_string(kMaxSide) + " pixels");
  const double h = std::round(width_px * ((d.y1 - d.y0) / (d.x1 - d.x0)));
  if (!(h <= kMaxSide))
    throw Error(Error_kind::bad_input, "drawing: the window's aspect ratio makes the picture taller than " +
                                std::to_string(kMaxSide) + " pixels");
  return std::max(1, static_cast<int>(h));
}

std::string drawing_to_svg(const Drawing& d, int width_px) {
  const Pixel_map m = pixel_map(d, width_px);
  std::string out;
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(m.width) + "\" height=\"" +
         std::to_string(m.height) + "\" viewBox=\"0 0 " + std::to_string(m.width) + " " + std::to_string(m.height) +
         "\">\n";
  if (!d.title.empty()) out += "<title>" + xml_escape(d.title) + "</title>\n";
  out += "<rect x=\"0\" y=\"0\" width=\"" + std::to_string(m.width) + "\" height=\"" + std::to_string(m.height) +
         "\" fill=\"#ffffff\"/>\n";

  for (const Drawing_region& r : d.regions) {
    out += "<path fill=\"" + hex_colour(r.rgb) + "\" fill-rule=\"evenodd\" stroke=\"none\"";
    if (!r.name.empty()) out += " data-name=\"" + xml_escape(r.name) + "\"";
    out += " d=\"";
    bool first = true;
    for (const auto& polygon : r.polygons)
      for (const auto& ring : polygon) {
        std::size_t n = ring.size();
        if (n > 1 && ring[0] == ring[n - 1]) --n;  // closed explicitly: Z closes it
        if (n == 0) continue;
        for (std::size_t k = 0; k < n; ++k) {
          const auto q = m(ring[k], "a region");
          if (!first) out += ' ';
          first = false;
          out += k == 0 ? "M" : "L";
          append_number(out, q[0]);
          out += ',';
          append_number(out, q[1]);
        }
        out += " Z";
      }
    out += "\"/>\n";
  }

  for (const Drawing_curve& c : d.curves) {
    if (!std::isfinite(c.width_px)) throw Error(Error_kind::bad_input, "drawing: non-finite curve width");
    out += "<polyline fill=\"none\" stroke=\"" + hex_colour(c.rgb) + "\" stroke-width=\"";
    append_number(out, std::max(c.width_px, 0.0));
    out += "\" stroke-linecap=\"round\" stroke-linejoin=\"round\"";
    if (c.dashed) out += " stroke-dasharray=\"6 4\"";
    out += " points=\"";
    for (std::size_t k = 0; k < c.polyline.size(); ++k) {
      const auto q = m(c.polyline[k], "a curve");
      if (k) out += ' ';
      append_number(out, q[0]);
      out += ',';
      append_number(out, q[1]);
    }
    out += "\"/>\n";
  }

  if (!d.title.empty())
    out += "<text x=\"8\" y=\"20\" font-family=\"sans-serif\" font-size=\"14\" fill=\"#000000\" stroke=\"#ffffff\" "
           "stroke-width=\"3\" paint-order=\"stroke\">" +
           xml_escape(d.title) + "</text>\n";

  // Legend: top right, one entry per region (filled swatch) and per extra entry (line swatch).
  const std::size_t entries = d.regions.size() + d.legend.size();
  if (entries > 0) {
    std::size_t longest = 0;
    for (const auto& r : d.regions) longest = std::max(longest, utf8_chars(r.name));
    for (const auto& e : d.legend) longest = std::max(longest, utf8_chars(e.first));
    const double row = 18, pad = 6, swatch = 12;
    const double box_w = pad + swatch + 6 + 7.0 * static_cast<double>(longest) + pad;
    const double box_h = pad * 2 + row * static_cast<double>(entries);
    const double bx = std::max(0.0, m.width - box_w - 8), by = 8;
    out += "<g font-family=\"sans-serif\" font-size=\"12\">\n<rect x=\"";
    append_number(out, bx);
    out += "\" y=\"";
    append_number(out, by);
    out += "\" width=\"";
    append_number(out, box_w);
    out += "\" height=\"";
    append_number(out, box_h);
    out += "\" fill=\"#ffffff\" fill-opacity=\"0.85\" stroke=\"#444444\" stroke-width=\"0.5\"/>\n";
    std::size_t k = 0;
    auto entry = [&](const std::string& name, const std::array<std::uint8_t, 3>& c, bool filled) {
      const double y = by + pad + row * static_cast<double>(k++);
      const double sx = bx + pad, sy = y + (row - swatch) / 2;
      if (filled) {
        out += "<rect x=\"";
        append_number(out, sx);
        out += "\" y=\"";
        append_number(out, sy);
        out += "\" width=\"";
        append_number(out, swatch);
        out += "\" height=\"";
        append_number(out, swatch);
        out += "\" fill=\"" + hex_colour(c) + "\" stroke=\"#444444\" stroke-width=\"0.5\"/>\n";
      } else {
        out += "<line x1=\"";
        append_number(out, sx);
        out += "\" y1=\"";
        append_number(out, y + row / 2);
        out += "\" x2=\"";
        append_number(out, sx + swatch);
        out += "\" y2=\"";
        append_number(out, y + row / 2);
        out += "\" stroke=\"" + hex_colour(c) + "\" stroke-width=\"2\"/>\n";
      }
      out += "<text x=\"";
      append_number(out, sx + swatch + 6);
      out += "\" y=\"";
      append_number(out, y + row / 2 + 4);
      out += "\">" + xml_escape(name) + "</text>\n";
    };
    for (const auto& r : d.regions) entry(r.name, r.rgb, true);
    for (const auto& e : d.legend) entry(e.first, e.second, false);
    out += "</g>\n";
  }
  out += "</svg>\n";
  return out;
}

std::vector<std::uint8_t> drawing_to_rgb(const Drawing& d, int width_px, int& height_px) {
  const Pixel_map m = pixel_map(d, width_px);
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(m.width) * m.height * 3, 255);
  for (const Drawing_region& r : d.regions) fill_region(r, m, rgb);
  for (const Drawing_curve& c : d.curves) draw_curve(c, m, rgb);
  height_px = m.height;
  return rgb;
}

std::string drawing_to_png(const Drawing& d, int width_px) {
  int h = 0;
  const std::vector<std::uint8_t> rgb = drawing_to_rgb(d, width_px, h);
  return encode_png(width_px, h, rgb);
}

void write_svg(const Drawing& d, const std::string& path, int width_px) {
  write_file_atomically(path, drawing_to_svg(d, width_px));
}

void write_png(const Drawing& d, const std::string& path, int width_px) { write_file_atomically(path, drawing_to_png(d, width_px)); }

}  // namespace penumbra
