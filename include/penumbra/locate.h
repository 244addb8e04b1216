// penumbra/locate.h -- classification of many plane points: the exact classifier on every core,
// or exact point location in the exact shadow map.
//
// Concept: classify_many answers, for each query point (x, y), exactly what View_classifier::
// classify answers (view.h), in input order. Two methods give the same labels:
//   classifier  View_classifier::classify per point, on `threads` workers.
//   map         the exact maps of the shadows pipeline (shadows_of_scene, pipeline.h) are built
//               once, for every light, over a window around the points, and indexed by a grid of
//               square cells (Shadow_locator). A cell is free when no edge of any light's map can
//               meet it (closed cell against each edge's enclosing box, refined by an interval
//               evaluation of the edge's supporting conic over the cell: conservative); 4-connected
//               free cells lie in one face of every map, and each such group of cells is labelled
//               once by exact point location (Plane_arrangement::labels_at: CGAL's point location
//               on the project's arrangement with its parametrised-arc traits) at a rational point
//               of its first cell. A point strictly inside the window and in a free cell (found
//               exactly: the cell's sides are rationals compared with the point's coordinates) gets
//               its group's labels. Every other point (near an edge or a vertex of a map) is
//               located exactly in each light's map (labels_at, one batched sweep per light); for a
//               light whose map has it on an edge or a vertex (the umbra/penumbra and penumbra/full
//               points are there), or outside the window or on its sides, the classifier answers
//               (View_classifier::classify_light: the fallback). The combined label is
//               combine_labels of the per-light labels, as View_classifier::classify does.
// automatic picks the map when the scene is one the shadows pipeline accepts (a light, no
// contacts, no objects resting on the plane, general position) and there are many points: at
// least Locate_options::map_points_per_object times the number of objects (docs/classifier.md,
// "Many points"). When the pipeline refuses the scene (not_supported, or bad_input for the window),
// automatic answers with the classifier and says why in Locate_stats::map_refused (an internal
// error of the pipeline too, with a warning); the map method throws that Error instead.
//
// Invariants: the labels never depend on the method, the number of threads or the window. Two
// self-checks, which general position makes pass: each group's labels from the map equal the
// classifier's at its rational point, and every Locate_options::spot_check-th located point is
// classified too; on a disagreement every point is answered by the classifier and
// Locate_stats::mismatch is set (with a warning naming the point).
//
// Exact: the maps are exact arrangements labelled by the exact classifier (shadows.h); the free
// cells are certified by interval arithmetic that encloses the exact curves; point-in-cell tests
// and the window test are exact rational comparisons; the points near edges are located exactly;
// the fallback is the exact classifier.
// Doubles choose the grid (its lines are dyadic rationals) and a point's candidate cell (then
// checked exactly); they never decide a label.
// Threads: the classifier, the point-in-cell tests and the fallbacks run on `threads` workers; the
// maps are not thread-safe and are used on the calling thread only.
#pragma once

#include "penumbra/io.h"
#include "penumbra/kernel.h"
#include "penumbra/scene.h"
#include "penumbra/shadows.h"
#include "penumbra/view.h"
#include "penumbra/window.h"

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace penumbra {

enum class Locate_method { automatic, classifier, map };

// "auto", "classifier", "map"; parse_locate_method throws a bad-input Error for anything else.
const char* locate_method_name(Locate_method m);
Locate_method parse_locate_method(const std::string& s);

struct Locate_options {
  Locate_method method = Locate_method::automatic;
  int threads = 0;  // 0: every core; else 1 .. limits::max_threads
  // automatic uses the map when points >= map_points_per_object * objects (and the scene is one
  // the pipeline accepts); see docs/classifier.md, "Many points".
  std::size_t map_points_per_object = 10000;
  // The map's window; default: the bounding box of the points, widened by 1/16 of its larger
  // side (at least 1/64) on each side and rounded outward to multiples of 1/64.
  std::optional<Window> window;
  int spot_check = 1000;  // 0: off
};

struct Locate_stats {
  Locate_method used = Locate_method::classifier;  // classifier or map
  std::string map_refused;  // automatic only: why the pipeline refused the scene (empty otherwise)
  std::size_t points = 0;
  std::size_t located = 0;    // map: points in free cells (answered by their group's labels)
  std::size_t fallbacks = 0;  // map: points outside free cells (located exactly, see on_boundaries)
  std::size_t cells = 0, free_cells = 0, groups = 0;  // map: the grid index
  bool mismatch = false;      // a self-check found a disagreement (all points then reclassified)
  std::vector<std::string> warnings;  // for the user: the mismatch, naming the point
  double map_s = 0;           // building the maps (skeleton, arrangements, labels)
  std::vector<std::pair<std::string, double>> map_timings;  // its phases (Shadow_result::timings)
  double index_s = 0;         // the grid: free cells, groups and their exact location
  double locate_s = 0;        // point-in-cell tests
  double exact_location_s = 0;  // exact point location of the points outside free cells
  std::size_t on_boundaries = 0;  // (point, light) pairs on a map's edge or vertex, or outside the window
  double classify_s = 0;      // classifier calls: every point (classifier), boundaries and spot checks (map)
};

// The exact maps of a scene over a window, with the grid index described above. Construction
// runs the shadows pipeline (shadows_of_scene) for every light and throws its Errors
// (not_supported for a scene it cannot handle, bad_input for a bad window). `cells`: about how
// many grid cells (the side is the power of two that gives at most that many).
// map_labels and the constructor use the maps: not thread-safe; group_of is thread-safe.
class Shadow_locator {
 public:
  Shadow_locator(const View_classifier& classifier, const Window& window, int threads = 0,
                 std::size_t cells = std::size_t(1) << 23);
  ~Shadow_locator();
  Shadow_locator(const Shadow_locator&) = delete;
  Shadow_locator& operator=(const Shadow_locator&) = delete;

  // For each light rank l (a position in Scene::light_indices()) and point i, the label of the
  // face of light l's map containing point i: 0 umbra, 1 penumbra, 2 full (Label values), -2 on
  // an edge or a vertex, -1 outside the window (exact point location, no grid).
  std::vector<std::vector<int>> map_labels(const std::vector<std::pair<Rational, Rational>>& points) const;

  // The group of free cells containing (x, y) strictly inside the window, or -1 (not in a free
  // cell: the caller asks the classifier). Exact. Thread-safe.
  int group_of(const Rational& x, const Rational& y) const;
  // The per-light labels of a group (from the maps; equal to the classifier's unless
  // consistent() is false).
  const std::vector<Label>& group_labels(int group) const;
  // Whether every group's labels from the maps equal the classifier's at its point.
  bool consistent() const;
  // The first group point where they differ (when not consistent()).
  std::pair<Rational, Rational> inconsistent_point() const;

  std::size_t cells() const;
  std::size_t free_cells() const;
  std::size_t groups() const;
  double index_seconds() const;

  const Shadow_result& result() const { return result_; }
  const Window& window() const { return result_.window; }

  struct Grid;  // src/locate.cpp

 private:
  const View_classifier& vc_;
  Shadow_result result_;
  std::unique_ptr<Grid> grid_;
};

// The default map window for `points` (see Locate_options::window). Needs a point.
Window locate_window(const std::vector<std::pair<Rational, Rational>>& points);

// read_points(path) (io.h) on `threads` workers (0: every core), with the same result and the same
// errors: the text is read whole, cut into blocks of lines and each block parsed by read_points; on
// any error the whole text is parsed again by read_points for its message. (Belongs next to
// read_points in io.h; kept here to keep the change within these files.)
std::vector<Plane_point> read_points_threads(const std::string& path, int threads = 0);

// The classify command's output, "x y COMBINED NAME=LABEL ..." per point (the coordinates as
// written, the lights in the order of Scene::light_indices()), formatted on `threads` workers.
std::string classification_lines(const Scene& scene, const std::vector<Plane_point>& points,
                                 const std::vector<Classification>& labels, int threads = 0);

// View_classifier::classify(x, y) for every point, in order, by the method of `options`.
std::vector<Classification> classify_many(const View_classifier& classifier,
                                          const std::vector<std::pair<Rational, Rational>>& points,
                                          const Locate_options& options, Locate_stats* stats = nullptr);

}  // namespace penumbra
