#include "penumbra/shadows.h"

#include "penumbra/raster.h"
#include "penumbra/regions.h"

#include "json_tree.h"
#include "parallel.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <functional>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace penumbra {

namespace {

constexpr int kUmbra = static_cast<int>(Label::umbra);
constexpr int kPenumbra = static_cast<int>(Label::penumbra);
constexpr int kFull = static_cast<int>(Label::full);

Rational floor_to(const Rational& x, int denominator) {
  const double d = std::floor(CGAL::to_double(x) * denominator) - 1;
  Rational r = Rational(d) / denominator;
  while (r > x) r -= Rational(1, denominator);
  return r;
}
Rational ceil_to(const Rational& x, int denominator) {
  const double d = std::ceil(CGAL::to_double(x) * denominator) + 1;
  Rational r = Rational(d) / denominator;
  while (r < x) r += Rational(1, denominator);
  return r;
}

std::string point_text(const Rational& x, const Rational& y) {
  std::ostringstream os;
  os << "(" << CGAL::to_double(x) << ", " << CGAL::to_double(y) << ")";
  return os.str();
}

// A face sample must not lie on a boundary the arrangement lacks.
int checked(Label l, const Rational& x, const Rational& y, const char* what) {
  if (l == Label::penumbra_full)
    throw std::logic_error(std::string("shadows: the sample point ") + point_text(x, y) + " of a face of " + what +
                           " lies on a penumbra/full-light boundary that is not in the arrangement");
  return static_cast<int>(l);
}

Arrangement_counts counts(const Plane_arrangement& arr, std::size_t traces) {
  const Arrangement_stats s = arr.stats();
  Arrangement_counts c;
  c.traces = traces;
  c.vertices = s.vertices;
  c.edges = arr.edge_count();  // the curves' edges: the window's sides are not part of the arrangement
  c.faces = s.faces;
  return c;
}

std::vector<Shadow_layer::Marked_curve> edge_polylines(const Plane_arrangement& arr, double tol) {
  std::vector<Shadow_layer::Marked_curve> out;
  for (const Boundary_edge& e : arr.edges(tol, false)) {
    Shadow_layer::Marked_curve m;
    m.polyline = e.polyline;
    const Curve_info& c = arr.curves().at(e.curve);
    for (int i = 0; i < 6; ++i) m.conic[i] = CGAL::to_double(c.conic[i]);
    m.lit_side = c.lit_side;
    out.push_back(std::move(m));
  }
  return out;
}

// Side marks from the exact local view (the germ made visible): at the trace q0 of an arc's
// sample line, from q0 +- delta grad F(q0), the part of the light near the ray's direction is
// compared (View_classifier::local_visibility); the side that sees more of it is the lit side.
void mark_sides(const Skeleton& sk, const View_classifier& vc, int li, std::vector<Trace>& traces, const Rational& delta) {
  using L = View_classifier::Local;
  const Rational r(1, 1000);
  const auto mark = [&](Trace& tr) {
    for (int ai : tr.arcs) {
      const Skeleton_arc& a = sk.arcs[ai];
      if (a.up < 0) continue;
      const Vector_3 D = a.up == 0 ? a.sample.direction : -a.sample.direction;
      const Point_3& P = a.sample.point;
      const Point_3 q0 = P - (P.z() / D.z()) * D;
      const auto& c = tr.conic;
      if (conic_value(c, q0.x(), q0.y()) != 0) continue;  // another piece of the arc's chain
      Rational gx = 2 * c[0] * q0.x() + c[2] * q0.y() + c[3], gy = 2 * c[1] * q0.y() + c[2] * q0.x() + c[4];
      const Rational m = CGAL::max(CGAL::abs(gx), CGAL::abs(gy));
      if (m == 0) continue;
      gx /= m;
      gy /= m;
      const L plus = vc.local_visibility(li, q0.x() + delta * gx, q0.y() + delta * gy, D, r);
      const L minus = vc.local_visibility(li, q0.x() - delta * gx, q0.y() - delta * gy, D, r);
      if (plus == minus) continue;
      tr.lit_side = static_cast<int>(plus) > static_cast<int>(minus) ? 1 : -1;
      return;
    }
  };
  // The classifier is thread-safe and each trace is written by one thread: all cores.
  std::atomic<std::size_t> next{0};
  const auto work = [&]() {
    for (std::size_t i = next++; i < traces.size(); i = next++) mark(traces[i]);
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < std::max(1u, std::thread::hardware_concurrency()); ++t) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
}

void fill_layer(Shadow_layer& layer, const Plane_arrangement& map, double tol) {
  Shadow_region regions[3];
  for (int k = 0; k < 3; ++k) regions[k].kind = static_cast<Label>(k);
  for (auto& [label, rings] : map.faces(tol)) {
    if (label < 0 || label > 2) throw std::logic_error("shadows: bad face label");
    regions[label].polygons.push_back(std::move(rings));
  }
  for (auto& r : regions) layer.regions.push_back(std::move(r));
  for (const Boundary_edge& e : map.edges(tol)) {
    Shadow_boundary_curve c;
    const Curve_info& info = map.curves().at(e.curve);
    c.conic = !info.linear;
    c.lit_side = info.lit_side;
    c.coefficients = info.conic;
    c.source = e.source;
    c.target = e.target;
    c.polyline = e.polyline;
    const int lo = std::min(e.label_left, e.label_right), hi = std::max(e.label_left, e.label_right);
    if (lo == kUmbra && hi == kPenumbra) layer.umbra_penumbra.push_back(std::move(c));
    else if (lo == kPenumbra && hi == kFull) layer.penumbra_full.push_back(std::move(c));
    else if (lo == kUmbra && hi == kFull) layer.umbra_full.push_back(std::move(c));
    else throw std::logic_error("shadows: a kept edge between equal labels");
  }
}

// Locates a grid of the window in `map` (one point per cell, see below) and compares with `truth`.
void verify(const Plane_arrangement& map, const Window& w, int n, const std::string& layer,
            const std::function<Label(const Rational&, const Rational&)>& truth) {
  if (n <= 0) return;
  std::vector<std::pair<Rational, Rational>> pts;
  const Rational dx = (w.x1 - w.x0) / n, dy = (w.y1 - w.y0) / n;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      // Offsets with large prime denominators keep the points off the scene's rational lines;
      // each column shares its x and each row its y, so that the point location reuses its
      // analyses of the query lines against the curves (half the cost of a jittered grid).
      const Rational fx = Rational(1, 2) + Rational((i * 7919) % 997, 2 * 997 + 1) - Rational(1, 4);
      const Rational fy = Rational(1, 2) + Rational((j * 7907) % 991, 2 * 991 + 1) - Rational(1, 4);
      pts.emplace_back(w.x0 + (i + fx) * dx, w.y0 + (j + fy) * dy);
    }
  const std::vector<int> got = map.labels_at(pts);
  for (std::size_t k = 0; k < pts.size(); ++k) {
    if (got[k] < 0) continue;  // on an edge
    const Label want = truth(pts[k].first, pts[k].second);
    if (want == Label::penumbra_full) continue;
    if (static_cast<int>(want) != got[k])
      throw Inconsistent_shadows("shadows: the exact map of light " + layer + " says " +
                                 label_name(static_cast<Label>(got[k])) + " at " + point_text(pts[k].first, pts[k].second) +
                                 " but the classifier says " + label_name(want) +
                                 ": a boundary is missing (is the scene in general position? see `penumbra check`)");
  }
}

}  // namespace

Window default_window(const View_classifier& vc) {
  const Scene& scene = vc.scene();
  bool any = false;
  Rational x0, y0, x1, y1;
  const auto grow = [&](const Rational& x, const Rational& y) {
    if (!any) {
      x0 = x1 = x;
      y0 = y1 = y;
      any = true;
      return;
    }
    x0 = CGAL::min(x0, x);
    x1 = CGAL::max(x1, x);
    y0 = CGAL::min(y0, y);
    y1 = CGAL::max(y1, y);
  };
  for (const Scene_object& o : scene.objects)
    for (const Point_3& p : o.shape.vertices) grow(p.x(), p.y());
  if (!any) return Window{Rational(-1), Rational(-1), Rational(1), Rational(1)};
  // Bounded not-fully-lit regions: clip to a box far larger than the scene; a region reaching
  // the far box is unbounded there and only its other vertices count.
  const Rational size = CGAL::max(x1 - x0, y1 - y0) + 1;
  const Window far{x0 - 1000 * size, y0 - 1000 * size, x1 + 1000 * size, y1 + 1000 * size};
  // Each (light, occluder) pair on its own (exact clipping, on all cores), merged in order.
  const std::size_t nl = vc.lights().size(), no = scene.objects.size();
  std::vector<std::vector<std::pair<Rational, Rational>>> extra(nl * no);
  detail::parallel_for(nl * no, [&](std::size_t k) {
    const int li = static_cast<int>(k / no), o = static_cast<int>(k % no);
    if (o == vc.lights()[li]) return;
    bool never = false;
    const auto hp = vc.not_fully_lit_region(li, o, never);
    if (never) return;
    for (const auto& p : clip_to_half_planes(far, hp))
      if (p.x() != far.x0 && p.x() != far.x1 && p.y() != far.y0 && p.y() != far.y1) extra[k].emplace_back(p.x(), p.y());
  });
  for (const auto& pts : extra)
    for (const auto& [x, y] : pts) grow(x, y);
  const Rational margin = CGAL::max(x1 - x0, y1 - y0) / 10 + Rational(1, 64);
  return Window{floor_to(x0 - margin, 64), floor_to(y0 - margin, 64), ceil_to(x1 + margin, 64), ceil_to(y1 + margin, 64)};
}

std::string inconsistency_message(const Scene& scene, const Skeleton& sk, const Inconsistent_shadows& e) {
  std::string msg = scene.source + ": " + e.what();
  if (!sk.degeneracies.empty())
    msg += "; the skeleton skipped " + std::to_string(sk.degeneracies.size()) +
           " degenerate configuration(s), first: " + sk.degeneracies[0].kind + ": " + sk.degeneracies[0].description;
  const auto defects = general_position_report(scene).defects;
  if (!defects.empty())
    msg += "; the scene is not in general position: " + defects[0].kind + ": " + defects[0].description +
           (defects.size() > 1 ? " (and " + std::to_string(defects.size() - 1) + " more)" : "");
  return msg;
}

Shadow_result compute_shadows(const Scene& scene, const Skeleton& sk, const View_classifier& vc, const Shadow_options& opt) {
  Shadow_result res;
  res.window = opt.window ? *opt.window : default_window(vc);
  const Window& w = res.window;
  if (!(w.x0 < w.x1) || !(w.y0 < w.y1)) throw std::invalid_argument("shadows: the window is empty (x0 < x1 and y0 < y1 are needed)");
  const double diag = std::hypot(CGAL::to_double(w.x1 - w.x0), CGAL::to_double(w.y1 - w.y0));
  res.tolerance = opt.tolerance > 0 ? opt.tolerance : diag / 2000;
  res.skeleton_arcs = sk.arcs.size();
  res.skeleton_nodes = sk.nodes.size();
  res.skeleton_full = sk.scope == Skeleton_scope::full;
  const double tol = res.tolerance;
  auto t0 = std::chrono::steady_clock::now();
  const auto say = [&](const std::string& what) {
    if (opt.progress) opt.progress(what);
  };
  const auto lap = [&](const std::string& what) {
    const auto t1 = std::chrono::steady_clock::now();
    bool found = false;
    for (auto& [name, s] : res.timings)
      if (name == what) {
        s += std::chrono::duration<double>(t1 - t0).count();
        found = true;
      }
    if (!found) res.timings.emplace_back(what, std::chrono::duration<double>(t1 - t0).count());
    t0 = t1;
  };

  const std::vector<int> lights = scene.light_indices();
  if (opt.light >= static_cast<int>(lights.size())) throw std::invalid_argument("shadows: no such light");
  std::vector<Plane_arrangement> maps;
  // Traces of every light at once (one pass over the arcs), then split by light.
  std::vector<std::vector<Trace>> by_light(lights.size());
  for (Trace& t : traces_on_plane(scene, sk, opt.light)) by_light.at(t.light).push_back(std::move(t));
  lap("traces");
  for (int li = 0; li < static_cast<int>(lights.size()); ++li) {
    if (opt.light >= 0 && li != opt.light) continue;
    Shadow_layer layer;
    layer.light = scene.objects[lights[li]].name;
    std::vector<Trace> ta, tb;
    for (Trace& t : by_light[li]) (t.arrangement == Trace_arrangement::a ? ta : tb).push_back(std::move(t));
    for (const Trace& t : ta) layer.arcs_a += t.arcs.size();
    if (std::getenv("PENUMBRA_ARR_TIMES")) {
      std::size_t n[2][4] = {{0, 0, 0, 0}, {0, 0, 0, 0}};
      for (const Trace& t : ta) ++n[t.linear ? 0 : 1][t.type];
      std::fprintf(stderr, "(a) traces: linear type1 %zu type3 %zu; conic type1 %zu type3 %zu\n", n[0][1], n[0][3], n[1][1], n[1][3]);
    }
    for (const Trace& t : tb) layer.arcs_b += t.arcs.size();
    // What the light's vertices, as point lights, prove cannot be on a boundary goes first.
    layer.traces_before_trim_a = ta.size();
    layer.traces_before_trim_b = tb.size();
    ta = trim_by_light_vertices(scene, ta);
    tb = trim_by_light_vertices(scene, tb);
    lap("trim");

    if (opt.keep_arrangement_curves) {
      say("light " + layer.light + ": side marks of " + std::to_string(ta.size() + tb.size()) + " traces");
      const Rational delta = simplest_rational(Rational(diag) / Rational(2000000000), Rational(diag) / Rational(1000000000));
      mark_sides(sk, vc, li, ta, delta);
      mark_sides(sk, vc, li, tb, delta);
      lap("side_marks");
    }
    Plane_arrangement arr_a(w), arr_b(w);
    say("light " + layer.light + ": arrangement (a) of " + std::to_string(ta.size()) + " traces");
    arr_a.insert_traces(ta);
    layer.a = counts(arr_a, ta.size());
    lap("arrangement_a");
    say("light " + layer.light + ": labelling the faces of (a)");
    arr_a.label_faces([&](const Rational& x, const Rational& y) {
      return vc.classify_light(li, x, y) == Label::umbra ? kUmbra : kPenumbra;
    });
    if (opt.keep_arrangement_curves) layer.curves_a = edge_polylines(arr_a, tol);
    arr_a.remove_unlabelled_edges();
    layer.a.kept_edges = arr_a.edge_count();
    lap("filter_a");

    say("light " + layer.light + ": arrangement (b) of " + std::to_string(tb.size()) + " traces");
    arr_b.insert_traces(tb);
    layer.b = counts(arr_b, tb.size());
    lap("arrangement_b");
    arr_b.label_faces([&](const Rational& x, const Rational& y) {
      const Label l = vc.classify_light(li, x, y);
      return checked(l, x, y, "arrangement (b)") == kFull ? kFull : kPenumbra;
    });
    if (opt.keep_arrangement_curves) layer.curves_b = edge_polylines(arr_b, tol);
    arr_b.remove_unlabelled_edges();
    layer.b.kept_edges = arr_b.edge_count();
    lap("filter_b");

    say("light " + layer.light + ": its map");
    Plane_arrangement map(w);
    map.insert_edges_of(arr_a);
    map.insert_edges_of(arr_b);
    layer.map = counts(map, 0);
    map.label_faces([&](const Rational& x, const Rational& y) { return checked(vc.classify_light(li, x, y), x, y, "the light's map"); });
    map.remove_unlabelled_edges();
    layer.map.kept_edges = map.edge_count();
    lap("map");
    verify(map, w, opt.verify_grid, layer.light, [&](const Rational& x, const Rational& y) { return vc.classify_light(li, x, y); });
    lap("verify");
    fill_layer(layer, map, tol);
    lap("output");
    res.layers.push_back(std::move(layer));
    maps.push_back(std::move(map));
  }


  // The combined map.
  Shadow_layer all;
  all.light = "*";
  say("the combined map");
  Plane_arrangement combined(w);
  for (const Plane_arrangement& m : maps) combined.insert_edges_of(m);
  all.map = counts(combined, 0);
  const bool single = opt.light >= 0 || lights.size() == 1;
  combined.label_faces([&](const Rational& x, const Rational& y) {
    if (single) {
      const int li = opt.light >= 0 ? opt.light : 0;
      return checked(vc.classify_light(li, x, y), x, y, "the combined map");
    }
    return checked(vc.classify(x, y).combined, x, y, "the combined map");
  });
  combined.remove_unlabelled_edges();
  all.map.kept_edges = combined.edge_count();
  lap("combined");
  if (single) {
    // One light: the combined map has the light's map's edges and labels, checked and drawn
    // already; its regions and boundaries are the light's.
    const Shadow_layer& only = res.layers.back();
    all.regions = only.regions;
    all.umbra_penumbra = only.umbra_penumbra;
    all.penumbra_full = only.penumbra_full;
    all.umbra_full = only.umbra_full;
  } else {
    verify(combined, w, opt.verify_grid, "*", [&](const Rational& x, const Rational& y) { return vc.classify(x, y).combined; });
    lap("verify");
    fill_layer(all, combined, tol);
    lap("output");
  }
  res.layers.push_back(std::move(all));
  res.maps = std::move(maps);
  res.maps.push_back(std::move(combined));
  return res;
}

namespace {

// A streaming writer for the large parts of result.json (polylines, rings, exact end points):
// building them as a JSON tree cost more than computing them. Doubles in the shortest form that
// reads back exactly; strings escaped.
class Json_out {
 public:
  std::string s;
  void raw(const char* t) { s += t; }
  void str(const std::string& t) { s += detail::json_string(t); }
  void num(double v) {
    if (!std::isfinite(v)) {
      s += "null";
      return;
    }
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    s.append(buf, r.ptr);
  }
  void point(const std::array<double, 2>& p) {
    s += '[';
    num(p[0]);
    s += ',';
    num(p[1]);
    s += ']';
  }
  void points(const Polyline_2& pl, bool close) {
    s += '[';
    for (std::size_t i = 0; i < pl.size(); ++i) {
      if (i) s += ',';
      point(pl[i]);
    }
    if (close && !pl.empty()) {
      s += ',';
      point(pl.front());  // GeoJSON rings are closed
    }
    s += ']';
  }
  void coordinate(const Exact_coordinate& c) {
    raw("{\"polynomial\":[");
    for (std::size_t i = 0; i < c.polynomial.size(); ++i) {
      if (i) s += ',';
      str(c.polynomial[i]);
    }
    raw("],\"interval\":[");
    str(c.lo);
    s += ',';
    str(c.hi);
    raw("],\"approx\":");
    num(c.approx);
    s += '}';
  }
  void curves(const std::vector<Shadow_boundary_curve>& cs) {
    s += '[';
    for (std::size_t k = 0; k < cs.size(); ++k) {
      const Shadow_boundary_curve& c = cs[k];
      raw(k ? ",\n{" : "\n{");
      raw("\"type\":");
      str(c.conic ? "conic" : "segment");
      // The side where the light is locally more visible: "+" where the polynomial is positive.
      raw(",\"lit_side\":");
      raw(c.lit_side > 0 ? "\"+\"" : c.lit_side < 0 ? "\"-\"" : "null");
      raw(",\"conic\":[");
      for (int i = 0; i < 6; ++i) {
        if (i) s += ',';
        str(to_string(c.coefficients[i]));
      }
      raw("],\"source\":{\"x\":");
      coordinate(c.source[0]);
      raw(",\"y\":");
      coordinate(c.source[1]);
      raw("},\"target\":{\"x\":");
      coordinate(c.target[0]);
      raw(",\"y\":");
      coordinate(c.target[1]);
      raw("},\"source_approx\":");
      point({c.source[0].approx, c.source[1].approx});
      raw(",\"target_approx\":");
      point({c.target[0].approx, c.target[1].approx});
      raw(",\"polyline\":");
      points(c.polyline, false);
      s += '}';
    }
    s += ']';
  }
};

nlohmann::json counts_json(const Arrangement_counts& c) {
  return {{"traces", c.traces}, {"vertices", c.vertices}, {"edges", c.edges}, {"faces", c.faces}, {"kept_edges", c.kept_edges}};
}

}  // namespace

std::string shadows_to_json(const Shadow_result& r) {
  Json_out o;
  o.raw("{\"format\":\"penumbra-shadows-1\",\n\"window\":[");
  const Rational* w[4] = {&r.window.x0, &r.window.y0, &r.window.x1, &r.window.y1};
  for (int i = 0; i < 4; ++i) {
    if (i) o.raw(",");
    o.num(CGAL::to_double(*w[i]));
  }
  o.raw("],\n\"window_exact\":[");
  for (int i = 0; i < 4; ++i) {
    if (i) o.raw(",");
    o.str(to_string(*w[i]));
  }
  o.raw("],\n\"tolerance\":");
  o.num(r.tolerance);
  o.raw(",\n\"regions\":[");
  bool first = true;
  nlohmann::json layers = nlohmann::json::array();
  for (const Shadow_layer& L : r.layers) {
    for (const Shadow_region& reg : L.regions) {
      o.raw(first ? "\n{\"light\":" : ",\n{\"light\":");
      first = false;
      o.str(L.light);
      o.raw(",\"kind\":");
      o.str(label_name(reg.kind));
      o.raw(",\"geometry\":{\"type\":\"MultiPolygon\",\"coordinates\":[");
      for (std::size_t p = 0; p < reg.polygons.size(); ++p) {
        if (p) o.raw(",");
        o.raw("[");
        for (std::size_t k = 0; k < reg.polygons[p].size(); ++k) {
          if (k) o.raw(",");
          o.points(reg.polygons[p][k], true);
        }
        o.raw("]");
      }
      o.raw("]}}");
    }
  }
  o.raw("],\n\"boundaries\":[");
  first = true;
  for (const Shadow_layer& L : r.layers) {
    const std::pair<const char*, const std::vector<Shadow_boundary_curve>*> kinds[3] = {
        {"umbra-penumbra", &L.umbra_penumbra}, {"penumbra-full", &L.penumbra_full}, {"umbra-full", &L.umbra_full}};
    for (const auto& [kind, cs] : kinds) {
      if (cs == &L.umbra_full && cs->empty()) continue;
      o.raw(first ? "\n{\"light\":" : ",\n{\"light\":");
      first = false;
      o.str(L.light);
      o.raw(",\"kind\":");
      o.str(kind);
      o.raw(",\"curves\":");
      o.curves(*cs);
      o.raw("}");
    }
    nlohmann::json s;
    s["light"] = L.light;
    if (L.light != "*") {
      s["arcs_a"] = L.arcs_a;
      s["arcs_b"] = L.arcs_b;
      s["traces_before_trim_a"] = L.traces_before_trim_a;
      s["traces_before_trim_b"] = L.traces_before_trim_b;
      s["arrangement_a"] = counts_json(L.a);
      s["arrangement_b"] = counts_json(L.b);
      // gain3 = (e - f) / e: edges of the arrangement vs edges kept after the filter.
      s["gain3_a"] = L.a.edges ? double(L.a.edges - L.a.kept_edges) / double(L.a.edges) : 0.0;
      s["gain3_b"] = L.b.edges ? double(L.b.edges - L.b.kept_edges) / double(L.b.edges) : 0.0;
      if (r.skeleton_arcs && r.skeleton_full) {
        s["gain2_a"] = double(r.skeleton_arcs - L.arcs_a) / double(r.skeleton_arcs);
        s["gain2_b"] = double(r.skeleton_arcs - L.arcs_b) / double(r.skeleton_arcs);
      }
    }
    s["map"] = counts_json(L.map);
    s["boundary_curves"] = {{"umbra-penumbra", L.umbra_penumbra.size()}, {"penumbra-full", L.penumbra_full.size()}, {"umbra-full", L.umbra_full.size()}};
    layers.push_back(std::move(s));
  }
  nlohmann::json timings = nlohmann::json::object();
  for (const auto& [name, s] : r.timings) timings[name] = s;
  const nlohmann::json stats = {{"skeleton_nodes", r.skeleton_nodes}, {"skeleton_arcs", r.skeleton_arcs},
                                {"skeleton_scope", r.skeleton_full ? "full" : "shadows"}, {"layers", layers}, {"seconds", timings}};
  o.raw("],\n\"stats\":");
  o.s += stats.dump(1);
  o.raw("}\n");
  return std::move(o.s);
}

Drawing shadows_drawing(const Shadow_result& r, const std::string& layer_name, bool curves) {
  const Shadow_layer* L = nullptr;
  for (const Shadow_layer& l : r.layers)
    if (l.light == layer_name) L = &l;
  if (!L) throw std::invalid_argument("shadows: no layer called '" + layer_name + "'");
  Drawing d;
  d.x0 = CGAL::to_double(r.window.x0);
  d.y0 = CGAL::to_double(r.window.y0);
  d.x1 = CGAL::to_double(r.window.x1);
  d.y1 = CGAL::to_double(r.window.y1);
  d.title = "penumbra: exact shadows, light " + L->light;
  for (const Shadow_region& reg : L->regions) {
    Drawing_region dr;
    dr.rgb = label_colour(reg.kind);
    dr.name = label_name(reg.kind);
    dr.polygons = reg.polygons;
    d.regions.push_back(std::move(dr));
  }
  if (curves) {
    // The unfiltered arrangements of the light (or of every light for "*").
    for (const Shadow_layer& l : r.layers) {
      if (l.light == "*" || (L->light != "*" && &l != L)) continue;
      // Each curve with short ticks on its lit side (the paper's shading), every ~1/80 of the window.
      const double tick = 0.004 * std::hypot(d.x1 - d.x0, d.y1 - d.y0), every = 3 * tick;
      const auto draw = [&](const Shadow_layer::Marked_curve& m, std::array<std::uint8_t, 3> rgb) {
        d.curves.push_back({rgb, 1.0, false, m.polyline});
        if (m.lit_side == 0) return;
        const auto& c = m.conic;
        double acc = 0, next_at = every / 2;
        for (std::size_t k = 0; k + 1 < m.polyline.size(); ++k) {
          const auto& p = m.polyline[k];
          const auto& q = m.polyline[k + 1];
          const double len = std::hypot(q[0] - p[0], q[1] - p[1]);
          for (; len > 0 && next_at <= acc + len; next_at += every) {
            const double f = (next_at - acc) / len;
            const double x = p[0] + (q[0] - p[0]) * f, y = p[1] + (q[1] - p[1]) * f;
            double gx = 2 * c[0] * x + c[2] * y + c[3], gy = 2 * c[1] * y + c[2] * x + c[4];
            const double gl = std::hypot(gx, gy);
            if (!(gl > 0)) continue;
            gx *= m.lit_side * tick / gl;
            gy *= m.lit_side * tick / gl;
            d.curves.push_back({rgb, 1.0, false, {{x, y}, {x + gx, y + gy}}});
          }
          acc += len;
        }
      };
      for (const auto& m : l.curves_a) draw(m, {220, 40, 40});
      for (const auto& m : l.curves_b) draw(m, {40, 90, 230});
    }
    d.legend.push_back({"arrangement (a), ticks on the lit side", {220, 40, 40}});
    d.legend.push_back({"arrangement (b), ticks on the lit side", {40, 90, 230}});
  }
  for (const auto* cs : {&L->umbra_penumbra, &L->penumbra_full, &L->umbra_full})
    for (const Shadow_boundary_curve& c : *cs) d.curves.push_back({{0, 0, 0}, curves ? 2.5 : 1.5, false, c.polyline});
  d.legend.push_back({"boundary", {0, 0, 0}});
  return d;
}

}  // namespace penumbra
