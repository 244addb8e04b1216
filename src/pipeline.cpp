// shadows_of_scene (pipeline.h): options checked once, then skeleton -> classifier -> shadows.
#include "penumbra/pipeline.h"

#include "penumbra/limits.h"
#include "penumbra/view.h"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace penumbra {

namespace {

std::string number_text(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

[[noreturn]] void bad(const std::string& what) { throw Error(Error_kind::bad_input, what); }

void check_coordinate(const Rational& v, const char* name) {
  const Rational a = CGAL::abs(v);
  if (a > Rational(limits::max_coordinate) || (a != 0 && a < Rational(limits::min_coordinate)))
    bad(std::string("window: ") + name + " = " + number_text(CGAL::to_double(v)) + " is outside the coordinate range (0, or " +
        number_text(limits::min_coordinate) + " <= |x| <= " + number_text(limits::max_coordinate) + ")");
}

void check_window(const Window& w) {
  check_coordinate(w.x0, "x0");
  check_coordinate(w.y0, "y0");
  check_coordinate(w.x1, "x1");
  check_coordinate(w.y1, "y1");
  if (!(w.x0 < w.x1) || !(w.y0 < w.y1)) bad("window: need x0 < x1 and y0 < y1");
  const Rational width = w.x1 - w.x0, height = w.y1 - w.y0;
  const Rational size = CGAL::max(CGAL::max(CGAL::max(CGAL::abs(w.x0), CGAL::abs(w.x1)), CGAL::max(CGAL::abs(w.y0), CGAL::abs(w.y1))),
                                  CGAL::max(width, height));
  const Rational floor = size * Rational(pipeline_limits::min_window_side_ratio);
  if (width < floor || height < floor)
    bad("window: " + std::string(width < floor ? "the width " + number_text(CGAL::to_double(width))
                                                : "the height " + number_text(CGAL::to_double(height))) +
        " is below " + number_text(pipeline_limits::min_window_side_ratio) + " of the window's size " +
        number_text(CGAL::to_double(size)) + " (the largest of |x0|, |y0|, |x1|, |y1|, width, height)");
}

double diagonal(const Window& w) { return std::hypot(CGAL::to_double(w.x1 - w.x0), CGAL::to_double(w.y1 - w.y0)); }

}  // namespace

void validate_tolerance(double tolerance, const Window& w) {
  if (tolerance == 0) return;
  const double floor = diagonal(w) * pipeline_limits::min_tolerance_ratio;
  if (tolerance < floor)
    bad("tolerance: " + number_text(tolerance) + " is below " + number_text(pipeline_limits::min_tolerance_ratio) +
        " of the window's diagonal (" + number_text(floor) + "; 0 gives the default, 1/2000 of the diagonal)");
}

void validate_pipeline_options(const Pipeline_options& o) {
  if (o.threads < 0 || o.threads > limits::max_threads)
    bad("threads: " + std::to_string(o.threads) + " is not 0 (every core) or 1 .. " + std::to_string(limits::max_threads));
  if (!std::isfinite(o.tolerance) || o.tolerance < 0)
    bad("tolerance: " + number_text(o.tolerance) + " is not a finite positive number (0: the default)");
  if (o.light_rank < -1) bad("light: " + std::to_string(o.light_rank) + " is not a light's rank");
  if (o.verify_grid < 0 || o.verify_grid > 1000)
    bad("verify grid: " + std::to_string(o.verify_grid) + " is not 0 (off) or 1 .. 1000");
  if (o.window) {
    check_window(*o.window);
    validate_tolerance(o.tolerance, *o.window);
  }
}

Shadow_result shadows_of_scene(const Scene& scene, const Pipeline_options& o) {
  validate_pipeline_options(o);
  const std::vector<int> lights = scene.light_indices();
  if (lights.empty()) bad(scene.source + ": the scene has no light (set \"light\": true on an object)");
  if (o.light_rank >= static_cast<int>(lights.size()))
    bad("light: rank " + std::to_string(o.light_rank) + " but " + scene.source + " has " + std::to_string(lights.size()) + " light(s)");

  const View_classifier vc(scene);
  Shadow_options so;
  std::vector<std::string> window_notes;
  so.window = o.window ? *o.window : default_window(vc, &window_notes);
  validate_tolerance(o.tolerance, *so.window);
  so.tolerance = o.tolerance;
  so.light_rank = o.light_rank;
  so.keep_arrangement_curves = o.keep_arrangement_curves;
  so.verify_grid = o.verify_grid;
  so.progress = o.progress;

  Skeleton_options sko;
  sko.threads = o.threads;
  sko.scope = o.full_skeleton || o.discontinuity_mesh ? Skeleton_scope::full : Skeleton_scope::shadows;
  sko.light_rank = o.light_rank;  // the skeleton of that light's shadows only (shadows scope)
  if (o.progress) o.progress("skeleton of " + std::to_string(scene.objects.size()) + " objects");
  const auto t0 = std::chrono::steady_clock::now();
  const Skeleton sk = compute_skeleton(scene, sko);
  const double t_skeleton = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  Shadow_result res;
  try {
    res = compute_shadows(scene, sk, vc, so);
  } catch (const Inconsistent_shadows& e) {
    throw Error(Error_kind::not_supported, inconsistency_message(scene, sk, e));  // names what causes it
  } catch (const Error& e) {
    // Bad input or not supported (say a degenerate family of traces, traces.cpp): named after
    // the scene. An internal error as it is.
    if (e.kind() == Error_kind::internal) throw;
    throw Error(e.kind(), scene.source + ": " + e.what());
  }
  if (!sk.degeneracies.empty()) {
    // Resolved ones end with "; resolved: ..." (docs/skeleton.md, "Degenerate configurations").
    std::size_t resolved = 0;
    const Degeneracy* skipped = nullptr;
    for (const Degeneracy& d : sk.degeneracies) {
      if (d.description.find("; resolved: ") != std::string::npos) ++resolved;
      else if (!skipped) skipped = &d;
    }
    std::string w = scene.source + ": warning: the scene is degenerate: the skeleton resolved " + std::to_string(resolved) +
                    " degenerate configuration(s) by exact candidate curves and skipped " +
                    std::to_string(sk.degeneracies.size() - resolved);
    const Degeneracy& first = skipped ? *skipped : sk.degeneracies[0];
    w += " (first " + std::string(skipped ? "skipped" : "resolved") + ": " + first.kind + ": " + first.description + ")";
    w += o.verify_grid > 0 ? "; the result passed the self-check on a " + std::to_string(o.verify_grid) + " x " +
                                 std::to_string(o.verify_grid) + " grid and beside the boundary of every face"
                           : "; the self-check was off";
    res.warnings.push_back(std::move(w));
  }
  for (std::string& n : window_notes) res.warnings.push_back(scene.source + ": note: " + n);
  res.timings.insert(res.timings.begin(), {"skeleton", t_skeleton});
  if (o.discontinuity_mesh) {
    if (o.progress) o.progress("discontinuity mesh");
    const auto t1 = std::chrono::steady_clock::now();
    for (int li = 0; li < static_cast<int>(lights.size()); ++li)
      if (o.light_rank < 0 || li == o.light_rank)
        res.discontinuity_meshes.push_back(discontinuity_mesh(scene, sk, vc, li, res.window, res.tolerance));
    res.timings.emplace_back("discontinuity_mesh", std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count());
  }
  return res;
}

}  // namespace penumbra
