// Classification of many points (locate.h): the classifier on every core, or exact point location
// in the shadows pipeline's maps with the classifier as the fallback on boundaries.
#include "penumbra/locate.h"

#include "penumbra/error.h"
#include "penumbra/irradiance.h"  // release_thread_caches
#include "penumbra/limits.h"
#include "penumbra/pipeline.h"
#include "parallel.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <CGAL/FPU.h>
#include <thread>

namespace penumbra {

namespace {

using Points = std::vector<std::pair<Rational, Rational>>;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

constexpr std::size_t kBlock = 512;  // points per unit of parallel work

// f(i) for i = 0 .. n - 1 on `threads` workers (0: every core), in blocks of kBlock; each worker
// frees its thread caches when it is done (release_thread_caches).
template <class F>
void blocked_parallel(int threads, std::size_t n, const F& f) {
  if (n == 0) return;
  int t = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  t = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(t), blocks));
  if (t <= 1) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  detail::parallel_for_workers(t, static_cast<std::size_t>(t), [&](int, std::size_t) {
    for (std::size_t b = next++; b < blocks; b = next++)
      for (std::size_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) f(i);
    release_thread_caches();
  });
}

std::vector<Classification> classify_all(const View_classifier& vc, const Points& pts, int threads) {
  std::vector<Classification> out(pts.size());
  blocked_parallel(threads, pts.size(), [&](std::size_t i) { out[i] = vc.classify(pts[i].first, pts[i].second); });
  return out;
}

// A multiple of 1/64 at or below (down) or at or above v: chosen in doubles, checked exactly.
Rational round_64(const Rational& v, bool down) {
  double d = std::floor(CGAL::to_double(v) * 64);
  if (!down) d = std::ceil(CGAL::to_double(v) * 64);
  Rational r(d);
  r /= 64;
  while (down ? r > v : r < v) r += Rational(down ? -1 : 1, 64);
  return r;
}

// A short decimal, -?[0-9]{1,9}(.[0-9]{1,14})? with at most 18 digits, parsed straight into `r` (the value parse_rational
// gives: m / 10^f in lowest terms; within the coordinate limits, limits.h). False for anything
// else (the caller then uses read_points).
bool short_decimal(const char* b, const char* e, Rational& r) {
  const char* p = b;
  const bool neg = p < e && *p == '-';
  if (neg) ++p;
  long long m = 0;
  int id = 0, fd = 0;
  for (; p < e && *p >= '0' && *p <= '9'; ++p, ++id) m = m * 10 + (*p - '0');
  if (id == 0 || id > 9) return false;
  if (p < e && *p == '.') {
    ++p;
    for (; p < e && *p >= '0' && *p <= '9'; ++p, ++fd) m = m * 10 + (*p - '0');
    if (fd == 0 || fd > 14 || id + fd > 18) return false;
  }
  if (p != e) return false;
  long long d = 1;
  for (int k = 0; k < fd; ++k) d *= 10;
  r = Rational();
  mpq_ptr q = r.mpq();
  mpz_set_si(mpq_numref(q), static_cast<long>(neg ? -m : m));
  mpz_set_si(mpq_denref(q), static_cast<long>(d));
  mpq_canonicalize(q);
  return true;
}

// The points of one block of lines when every line is "x y" of two short decimals between
// spaces or tabs; false otherwise.
bool short_block(const std::string& text, std::size_t begin, std::size_t end, int first_line, std::vector<Plane_point>& out) {
  int line = first_line;
  for (std::size_t pos = begin; pos < end;) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos || nl > end) nl = end;
    const char* p = text.data() + pos;
    const char* e = text.data() + nl;
    const auto blank = [](char c) { return c == ' ' || c == '\t'; };
    while (p < e && blank(*p)) ++p;
    const char* a0 = p;
    while (p < e && !blank(*p)) ++p;
    const char* a1 = p;
    while (p < e && blank(*p)) ++p;
    const char* b0 = p;
    while (p < e && !blank(*p)) ++p;
    const char* b1 = p;
    while (p < e && blank(*p)) ++p;
    if (p != e || a0 == a1 || b0 == b1) return false;
    Plane_point q;
    if (!short_decimal(a0, a1, q.x) || !short_decimal(b0, b1, q.y)) return false;
    q.x_text.assign(a0, a1);
    q.y_text.assign(b0, b1);
    q.line = ++line;
    out.push_back(std::move(q));
    pos = nl + 1;
  }
  return true;
}

[[noreturn]] void unsupported(const std::string& what) { throw Error(Error_kind::not_supported, what); }

}  // namespace

std::vector<Plane_point> read_points_threads(const std::string& path, int threads) {
  std::string text, source = path;
  if (path == "-") {
    source = "<stdin>";
    std::ostringstream ss;
    ss << std::cin.rdbuf();
    text = ss.str();
    if (std::cin.bad()) throw Error(Error_kind::bad_input, source + ": read error");
  } else {
    if (path.find('\0') != std::string::npos) throw Error(Error_kind::bad_input, "a points file name contains a NUL byte");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(Error_kind::bad_input, path + ": cannot open the points file");
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw Error(Error_kind::bad_input, path + ": read error");
    text = ss.str();
  }
  // Blocks of about 64 KiB, cut after a newline; the line number each starts at.
  std::vector<std::size_t> starts{0};
  std::vector<int> first_line{0};
  int lines = 0;
  for (std::size_t pos = 0; pos < text.size();) {
    const std::size_t target = std::min(text.size(), pos + (std::size_t(1) << 16));
    std::size_t cut = target >= text.size() ? text.size() : text.find('\n', target);
    cut = cut == std::string::npos ? text.size() : cut + 1;
    lines += static_cast<int>(std::count(text.begin() + static_cast<std::ptrdiff_t>(pos), text.begin() + static_cast<std::ptrdiff_t>(cut), '\n'));
    pos = cut;
    starts.push_back(pos);
    first_line.push_back(lines);
  }
  const std::size_t blocks = starts.size() - 1;
  std::vector<std::vector<Plane_point>> parts(blocks);
  std::vector<char> failed(blocks, 0);
  int t = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  detail::parallel_for_workers(t, blocks, [&](int, std::size_t b) {
    try {
      parts[b].reserve(static_cast<std::size_t>(first_line[b + 1] - first_line[b] + 1));
      if (short_block(text, starts[b], starts[b + 1], first_line[b], parts[b])) return;
      parts[b].clear();
      std::istringstream in(text.substr(starts[b], starts[b + 1] - starts[b]));
      parts[b] = read_points(in, source);
      for (Plane_point& p : parts[b]) p.line += first_line[b];
    } catch (const Error&) {
      failed[b] = 1;
    }
  });
  if (std::find(failed.begin(), failed.end(), 1) != failed.end()) {
    std::istringstream in(text);
    read_points(in, source);  // throws the message of the first bad line
    throw Error(Error_kind::internal, source + ": a block of points failed to parse, the whole text did not");
  }
  std::vector<Plane_point> out;
  std::size_t n = 0;
  for (const auto& p : parts) n += p.size();
  out.reserve(n);
  for (auto& p : parts)
    for (Plane_point& q : p) out.push_back(std::move(q));
  return out;
}

std::string classification_lines(const Scene& scene, const std::vector<Plane_point>& pts,
                                 const std::vector<Classification>& cs, int threads) {
  const auto lights = scene.light_indices();
  const std::size_t per = 8192, blocks = (pts.size() + per - 1) / per;
  std::vector<std::string> parts(blocks);
  int t = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  detail::parallel_for_workers(t, blocks, [&](int, std::size_t b) {
    std::string& out = parts[b];
    for (std::size_t k = b * per; k < std::min(pts.size(), (b + 1) * per); ++k) {
      const Plane_point& p = pts[k];
      const Classification& c = cs[k];
      out += p.x_text;
      out += ' ';
      out += p.y_text;
      out += ' ';
      out += label_name(c.combined);
      for (std::size_t i = 0; i < lights.size(); ++i) {
        out += ' ';
        out += scene.objects[lights[i]].name;
        out += '=';
        out += label_name(c.per_light[i]);
      }
      out += '\n';
    }
  });
  std::size_t n = 0;
  for (const auto& p : parts) n += p.size();
  std::string out;
  out.reserve(n);
  for (const auto& p : parts) out += p;
  return out;
}

const char* locate_method_name(Locate_method m) {
  switch (m) {
    case Locate_method::automatic: return "auto";
    case Locate_method::classifier: return "classifier";
    case Locate_method::map: return "map";
  }
  return "?";
}

Locate_method parse_locate_method(const std::string& s) {
  if (s == "auto") return Locate_method::automatic;
  if (s == "classifier") return Locate_method::classifier;
  if (s == "map") return Locate_method::map;
  throw Error(Error_kind::bad_input, "--method: '" + s + "' is not auto, classifier or map");
}

Window locate_window(const Points& pts) {
  if (pts.empty()) throw Error(Error_kind::internal, "locate_window: no points");
  Rational x0 = pts[0].first, x1 = x0, y0 = pts[0].second, y1 = y0;
  for (const auto& [x, y] : pts) {
    if (x < x0) x0 = x;
    if (x > x1) x1 = x;
    if (y < y0) y0 = y;
    if (y > y1) y1 = y;
  }
  // The pad: 1/16 of the larger side, at least 1/64 and at least 2^-16 of the largest coordinate
  // (the pipeline refuses windows thinner than 1e-6 of their size, pipeline_limits).
  const Rational big = CGAL::max(CGAL::max(CGAL::abs(x0), CGAL::abs(x1)), CGAL::max(CGAL::abs(y0), CGAL::abs(y1)));
  Rational pad = CGAL::max(x1 - x0, y1 - y0) / 16;
  pad = CGAL::max(pad, Rational(1, 64));
  pad = CGAL::max(pad, big / 65536);
  return Window{round_64(x0 - pad, true), round_64(y0 - pad, true), round_64(x1 + pad, false), round_64(y1 + pad, false)};
}

struct Shadow_locator::Grid {
  bool usable = false;        // false: every point goes to the classifier
  double gx0 = 0, gy0 = 0, h = 1;  // dyadic: cell (i, j) is [gx0 + i h, gx0 + (i+1) h] x [...]
  int nx = 0, ny = 0;
  std::vector<Rational> bx, by;  // the grid lines, exactly
  std::vector<double> bxd, byd;  // the same as doubles (NaN where not exact: the filter then fails)
  std::vector<int> group;        // per cell (j * nx + i): its group, -1 when not free
  std::vector<std::vector<Label>> labels;  // per group, per light
  std::size_t free_cells = 0;
  bool consistent = true;
  std::pair<Rational, Rational> bad_point;
  double seconds = 0;
};

namespace {

// The cells that edge box `b` on conic `f` (intervals r, s, t, u, v, w) may meet: the box's cells
// (with a margin of one), then halves of the region as long as f over the region's box may be 0.
void mark_edge(Shadow_locator::Grid& g, std::vector<char>& dirty, const Plane_arrangement::Edge_box& b,
               const std::array<Interval, 6>& f, bool use_f) {
  const double fx0 = std::floor((b.x0 - g.gx0) / g.h), fx1 = std::floor((b.x1 - g.gx0) / g.h);
  const double fy0 = std::floor((b.y0 - g.gy0) / g.h), fy1 = std::floor((b.y1 - g.gy0) / g.h);
  if (!(fx1 >= -1 && fx0 <= g.nx && fy1 >= -1 && fy0 <= g.ny)) {
    if (std::isfinite(fx0) && std::isfinite(fx1) && std::isfinite(fy0) && std::isfinite(fy1)) return;  // outside the grid
  }
  const auto clampi = [](double v, int n) { return v < 0 ? 0 : v > n - 1 ? n - 1 : static_cast<int>(v); };
  const int i0 = std::isfinite(fx0) ? clampi(fx0 - 1, g.nx) : 0, i1 = std::isfinite(fx1) ? clampi(fx1 + 1, g.nx) : g.nx - 1;
  const int j0 = std::isfinite(fy0) ? clampi(fy0 - 1, g.ny) : 0, j1 = std::isfinite(fy1) ? clampi(fy1 + 1, g.ny) : g.ny - 1;
  struct Region {
    int i0, i1, j0, j1;
  };
  std::vector<Region> stack{{i0, i1, j0, j1}};
  const Interval H(g.h), X0(g.gx0), Y0(g.gy0);
  while (!stack.empty()) {
    const Region r = stack.back();
    stack.pop_back();
    if (use_f) {
      const Interval X = X0 + Interval(r.i0, r.i1 + 1) * H, Y = Y0 + Interval(r.j0, r.j1 + 1) * H;
      const Interval v = f[0] * CGAL::square(X) + f[1] * CGAL::square(Y) + f[2] * X * Y + f[3] * X + f[4] * Y + f[5];
      if (v.inf() > 0 || v.sup() < 0) continue;  // the curve misses the region
    }
    if (r.i0 == r.i1 && r.j0 == r.j1) {
      dirty[static_cast<std::size_t>(r.j0) * g.nx + r.i0] = 1;
      continue;
    }
    if (r.i1 - r.i0 >= r.j1 - r.j0) {
      const int m = (r.i0 + r.i1) / 2;
      stack.push_back({r.i0, m, r.j0, r.j1});
      stack.push_back({m + 1, r.i1, r.j0, r.j1});
    } else {
      const int m = (r.j0 + r.j1) / 2;
      stack.push_back({r.i0, r.i1, r.j0, m});
      stack.push_back({r.i0, r.i1, m + 1, r.j1});
    }
  }
}

}  // namespace

Shadow_locator::Shadow_locator(const View_classifier& vc, const Window& window, int threads, std::size_t cells)
    : vc_(vc), grid_(std::make_unique<Grid>()) {
  const Scene& scene = vc.scene();
  if (scene.light_indices().empty()) unsupported(scene.source + ": the scene has no light, so it has no shadow map");
  require_no_contacts(scene, "the shadow map (classify --method map)");
  // shadows_of_scene (pipeline.h) with this classifier (it would build a second one).
  Pipeline_options o;
  o.window = window;
  o.threads = threads;
  validate_pipeline_options(o);
  Shadow_options so;
  so.window = window;
  Skeleton_options sko;
  sko.threads = threads;
  sko.scope = Skeleton_scope::shadows;
  const auto t_sk = std::chrono::steady_clock::now();
  const Skeleton sk = compute_skeleton(scene, sko);
  const double skeleton_s = seconds_since(t_sk);
  // A scene out of general position (degenerate configurations, resolved or skipped) may have
  // umbra of dimension 0 or 1 (a point, a segment: tests/data/degenerate/segment_umbra.json) that
  // the map does not hold yet (docs/shadows.md): its free cells would give the face's label there.
  if (!sk.degeneracies.empty())
    unsupported(scene.source + ": the shadow map of a scene out of general position (" +
                std::to_string(sk.degeneracies.size()) + " degenerate configuration(s), first: " +
                sk.degeneracies[0].kind + ") may lack umbra points and segments; classify uses the classifier");
  try {
    result_ = compute_shadows(scene, sk, vc, so);
  } catch (const Inconsistent_shadows& e) {
    throw Error(Error_kind::not_supported, inconsistency_message(scene, sk, e));
  } catch (const Error& e) {
    if (e.kind() == Error_kind::internal) throw;
    throw Error(e.kind(), scene.source + ": " + e.what());
  }
  result_.timings.insert(result_.timings.begin(), {"skeleton", skeleton_s});
  const std::size_t nl = vc.lights().size();
  if (result_.maps.size() != nl + 1)
    throw Error(Error_kind::internal, "Shadow_locator: the pipeline returned " + std::to_string(result_.maps.size()) + " maps");

  const auto t0 = std::chrono::steady_clock::now();
  Grid& g = *grid_;
  const Window& w = result_.window;
  g.gx0 = CGAL::to_double(w.x0);
  g.gy0 = CGAL::to_double(w.y0);
  const double wx = CGAL::to_double(w.x1 - w.x0), wy = CGAL::to_double(w.y1 - w.y0);
  if (Rational(g.gx0) != w.x0 || Rational(g.gy0) != w.y0 || !(wx > 0) || !(wy > 0) || !std::isfinite(wx * wy) || cells == 0) {
    g.seconds = seconds_since(t0);
    return;  // not a dyadic corner: no grid (every point to the classifier)
  }
  g.h = std::exp2(std::ceil(std::log2(std::sqrt(wx * wy / static_cast<double>(cells)))));
  while (std::ceil(wx / g.h) * std::ceil(wy / g.h) > static_cast<double>(cells)) g.h *= 2;
  g.nx = std::max(1, static_cast<int>(std::ceil(wx / g.h)));
  g.ny = std::max(1, static_cast<int>(std::ceil(wy / g.h)));
  const Rational hq(g.h);
  for (int i = 0; i <= g.nx; ++i) g.bx.push_back(w.x0 + hq * Rational(i));
  for (int j = 0; j <= g.ny; ++j) g.by.push_back(w.y0 + hq * Rational(j));
  const auto as_doubles = [](const std::vector<Rational>& v) {
    std::vector<double> d;
    for (const Rational& r : v) {
      const double x = CGAL::to_double(r);
      d.push_back(Rational(x) == r ? x : std::nan(""));
    }
    return d;
  };
  g.bxd = as_doubles(g.bx);
  g.byd = as_doubles(g.by);
  const std::size_t n = static_cast<std::size_t>(g.nx) * g.ny;
  std::vector<char> dirty(n, 0);
  // Cells reaching beyond the window are not free.
  for (int i = 0; i < g.nx; ++i)
    if (g.bx[i + 1] > w.x1)
      for (int j = 0; j < g.ny; ++j) dirty[static_cast<std::size_t>(j) * g.nx + i] = 1;
  for (int j = 0; j < g.ny; ++j)
    if (g.by[j + 1] > w.y1)
      for (int i = 0; i < g.nx; ++i) dirty[static_cast<std::size_t>(j) * g.nx + i] = 1;
  {
    CGAL::Protect_FPU_rounding<true> guard;
    for (std::size_t l = 0; l < nl; ++l) {
      const Plane_arrangement& map = result_.maps[l];
      const auto& curves = map.curves();
      for (const Plane_arrangement::Edge_box& b : map.edge_boxes()) {
        std::array<Interval, 6> f;
        bool use_f = b.curve >= 0 && b.curve < static_cast<int>(curves.size());
        if (use_f)
          for (int k = 0; k < 6; ++k) {
            f[k] = CGAL::to_interval(curves[b.curve].conic[k]);
            if (!std::isfinite(f[k].inf()) || !std::isfinite(f[k].sup())) use_f = false;
          }
        mark_edge(g, dirty, b, f, use_f);
      }
    }
  }
  // Groups: 4-connected free cells.
  g.group.assign(n, -1);
  std::vector<std::size_t> first_cell, queue;
  for (std::size_t c = 0; c < n; ++c) {
    if (dirty[c] || g.group[c] >= 0) continue;
    const int id = static_cast<int>(first_cell.size());
    first_cell.push_back(c);
    g.group[c] = id;
    queue.assign(1, c);
    while (!queue.empty()) {
      const std::size_t k = queue.back();
      queue.pop_back();
      ++g.free_cells;
      const int i = static_cast<int>(k % g.nx), j = static_cast<int>(k / g.nx);
      const auto visit = [&](int a, int b) {
        if (a < 0 || b < 0 || a >= g.nx || b >= g.ny) return;
        const std::size_t m = static_cast<std::size_t>(b) * g.nx + a;
        if (dirty[m] || g.group[m] >= 0) return;
        g.group[m] = id;
        queue.push_back(m);
      };
      visit(i - 1, j);
      visit(i + 1, j);
      visit(i, j - 1);
      visit(i, j + 1);
    }
  }
  // Each group's labels: exact location of the centre of its first cell in every light's map,
  // checked against the classifier there.
  std::vector<std::pair<Rational, Rational>> reps;
  for (std::size_t c : first_cell) {
    const int i = static_cast<int>(c % g.nx), j = static_cast<int>(c / g.nx);
    reps.emplace_back((g.bx[i] + g.bx[i + 1]) / 2, (g.by[j] + g.by[j + 1]) / 2);
  }
  const std::vector<std::vector<int>> located = map_labels(reps);
  g.labels.assign(reps.size(), std::vector<Label>(nl, Label::full));
  std::vector<char> off(reps.size(), 0);
  for (std::size_t k = 0; k < reps.size(); ++k)
    for (std::size_t l = 0; l < nl; ++l) {
      const int v = located[l][k];
      if (v >= 0 && v <= 2) g.labels[k][l] = static_cast<Label>(v);
      else off[k] = 1;  // on an edge: cannot happen for a free cell; the group is not used
    }
  std::vector<char> differs(reps.size(), 0);
  blocked_parallel(threads, reps.size(), [&](std::size_t k) {
    if (!off[k]) differs[k] = vc.classify(reps[k].first, reps[k].second).per_light != g.labels[k];
  });
  for (std::size_t k = 0; k < reps.size(); ++k)
    if (differs[k] && g.consistent) {
      g.consistent = false;
      g.bad_point = reps[k];
    }
  for (std::size_t c = 0; c < n; ++c)
    if (g.group[c] >= 0 && off[static_cast<std::size_t>(g.group[c])]) {
      g.group[c] = -1;
      --g.free_cells;
    }
  g.usable = true;
  g.seconds = seconds_since(t0);
}

Shadow_locator::~Shadow_locator() = default;

int Shadow_locator::group_of(const Rational& x, const Rational& y) const {
  const Grid& g = *grid_;
  if (!g.usable) return -1;
  const Window& w = result_.window;
  if (!(w.x0 < x && x < w.x1 && w.y0 < y && y < w.y1)) return -1;
  // The cell column (row) of v: a candidate from doubles; certain when the double enclosure of v
  // (to_double is within one unit in the last place) lies strictly between the cell's lines,
  // else decided by exact comparisons.
  const auto index = [](const Rational& v, double o, double h, const std::vector<Rational>& lines,
                        const std::vector<double>& ld) {
    const int n = static_cast<int>(lines.size()) - 1;
    const double d = CGAL::to_double(v);
    const double f = std::floor((d - o) / h);
    int i = !(f >= 0) ? 0 : f > n - 1 ? n - 1 : static_cast<int>(f);
    if (ld[i] < std::nextafter(d, -HUGE_VAL) && std::nextafter(d, HUGE_VAL) < ld[i + 1]) return i;
    while (i > 0 && v < lines[i]) --i;
    while (i < n - 1 && v > lines[i + 1]) ++i;
    return (lines[i] <= v && v <= lines[i + 1]) ? i : -1;
  };
  const int i = index(x, g.gx0, g.h, g.bx, g.bxd), j = index(y, g.gy0, g.h, g.by, g.byd);
  if (i < 0 || j < 0) return -1;
  return g.group[static_cast<std::size_t>(j) * g.nx + i];
}

const std::vector<Label>& Shadow_locator::group_labels(int group) const { return grid_->labels.at(static_cast<std::size_t>(group)); }
bool Shadow_locator::consistent() const { return grid_->consistent; }
std::pair<Rational, Rational> Shadow_locator::inconsistent_point() const { return grid_->bad_point; }
std::size_t Shadow_locator::cells() const { return grid_->group.size(); }
std::size_t Shadow_locator::free_cells() const { return grid_->free_cells; }
std::size_t Shadow_locator::groups() const { return grid_->labels.size(); }
double Shadow_locator::index_seconds() const { return grid_->seconds; }

std::vector<std::vector<int>> Shadow_locator::map_labels(const Points& pts) const {
  std::vector<std::vector<int>> out;
  for (std::size_t l = 0; l < vc_.lights().size(); ++l) out.push_back(result_.maps[l].labels_at(pts));
  return out;
}

std::vector<Classification> classify_many(const View_classifier& vc, const Points& pts, const Locate_options& o,
                                          Locate_stats* stats) {
  Locate_stats local;
  Locate_stats& st = stats ? *stats : local;
  st = Locate_stats{};
  st.points = pts.size();
  if (o.threads < 0 || o.threads > limits::max_threads)
    throw Error(Error_kind::bad_input, "threads: " + std::to_string(o.threads) + " is not 0 (every core) or 1 .. " +
                                           std::to_string(limits::max_threads));
  const Scene& scene = vc.scene();
  const auto run_classifier = [&]() {
    st.used = Locate_method::classifier;
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<Classification> out = classify_all(vc, pts, o.threads);
    st.classify_s += seconds_since(t0);
    return out;
  };
  if (pts.empty()) return {};
  bool use_map = o.method == Locate_method::map;
  if (o.method == Locate_method::automatic)
    use_map = pts.size() >= o.map_points_per_object * scene.objects.size() && !scene.light_indices().empty() &&
              scene.contacts.empty() && scene.resting.empty();
  if (!use_map) return run_classifier();

  auto t0 = std::chrono::steady_clock::now();
  std::optional<Shadow_locator> loc;
  try {
    loc.emplace(vc, o.window ? *o.window : locate_window(pts), o.threads);
  } catch (const Error& e) {
    st.map_s = seconds_since(t0);
    // automatic: any refusal (not supported, or a window the pipeline will not take) means the
    // classifier; an internal error too, with a warning (the labels do not depend on the method).
    if (o.method != Locate_method::automatic) throw;
    st.map_refused = e.what();
    if (e.kind() == Error_kind::internal)
      st.warnings.push_back(scene.source + ": warning: the shadow map failed (" + std::string(e.what()) +
                            "); every point was answered by the classifier");
    return run_classifier();
  }
  st.map_s = seconds_since(t0) - loc->index_seconds();
  st.index_s = loc->index_seconds();
  st.map_timings = loc->result().timings;
  st.used = Locate_method::map;
  st.cells = loc->cells();
  st.free_cells = loc->free_cells();
  st.groups = loc->groups();
  const auto mismatch = [&](const std::pair<Rational, Rational>& q) {
    st.mismatch = true;
    st.warnings.push_back(scene.source + ": warning: the shadow map disagrees with the classifier at (" + to_string(q.first) +
                          ", " + to_string(q.second) + ") (a degenerate configuration); every point was answered by the classifier");
    std::vector<Classification> again = run_classifier();
    st.used = Locate_method::map;
    return again;
  };
  if (!loc->consistent()) return mismatch(loc->inconsistent_point());

  t0 = std::chrono::steady_clock::now();
  std::vector<int> group(pts.size());
  std::vector<Classification> out(pts.size());
  blocked_parallel(o.threads, pts.size(), [&](std::size_t i) {
    group[i] = loc->group_of(pts[i].first, pts[i].second);
    if (group[i] < 0) return;
    out[i].per_light = loc->group_labels(group[i]);
    out[i].combined = combine_labels(out[i].per_light);
  });
  std::vector<std::size_t> fallback, spots;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (group[i] < 0) {
      fallback.push_back(i);
      continue;
    }
    if (o.spot_check > 0 && st.located % static_cast<std::size_t>(o.spot_check) == 0) spots.push_back(i);
    ++st.located;
  }
  st.fallbacks = fallback.size();
  st.locate_s = seconds_since(t0);

  // Points outside free cells: exact location in the maps first (one batched sweep per light, on
  // this thread); a point on an edge or a vertex of a light's map, or outside the window, is
  // answered for that light by the classifier.
  t0 = std::chrono::steady_clock::now();
  std::vector<std::pair<std::size_t, int>> to_classify;  // (point, light rank)
  if (!fallback.empty()) {
    std::vector<std::pair<Rational, Rational>> fq;
    fq.reserve(fallback.size());
    for (std::size_t i : fallback) fq.push_back(pts[i]);
    const std::vector<std::vector<int>> fl = loc->map_labels(fq);
    for (std::size_t k = 0; k < fallback.size(); ++k) {
      Classification& c = out[fallback[k]];
      c.per_light.assign(vc.lights().size(), Label::full);
      for (std::size_t l = 0; l < c.per_light.size(); ++l) {
        const int v = fl[l][k];
        if (v >= 0 && v <= 2) c.per_light[l] = static_cast<Label>(v);
        else to_classify.emplace_back(fallback[k], static_cast<int>(l));
      }
    }
  }
  st.exact_location_s = seconds_since(t0);
  st.on_boundaries = to_classify.size();
  t0 = std::chrono::steady_clock::now();
  blocked_parallel(o.threads, to_classify.size(), [&](std::size_t k) {
    const auto [i, l] = to_classify[k];
    out[i].per_light[static_cast<std::size_t>(l)] = vc.classify_light(l, pts[i].first, pts[i].second);
  });
  for (std::size_t i : fallback) out[i].combined = combine_labels(out[i].per_light);
  std::vector<char> bad(spots.size(), 0);
  blocked_parallel(o.threads, spots.size(), [&](std::size_t k) {
    const std::size_t i = spots[k];
    bad[k] = vc.classify(pts[i].first, pts[i].second).per_light != out[i].per_light;
  });
  st.classify_s = seconds_since(t0);
  if (const auto it = std::find(bad.begin(), bad.end(), 1); it != bad.end())
    return mismatch(pts[spots[static_cast<std::size_t>(it - bad.begin())]]);
  return out;
}

}  // namespace penumbra
