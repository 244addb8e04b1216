// The Python module `penumbra._core` (nanobind; re-exported by the package python/penumbra): scenes, the exact point classifier, the skeleton and
// the exact shadows, with what the CLI writes (result.json, the skeleton's JSON) returned as
// Python dicts. Plane coordinates given to `classify` are converted to exact rationals: an int
// or a fractions.Fraction exactly, a float as the exact binary value it holds, a str as the
// decimal or fraction it spells ("0.1", "1/3"). Bad input raises ValueError with the message the
// CLI prints (file, object, problem; for a scene out of general position, what the skeleton
// skipped and the first defect); the long computations release the GIL.
// Errors: penumbra::Error (error.h) is mapped once, by the translator in NB_MODULE: bad input and
// not supported raise ValueError, internal errors RuntimeError.
#include "penumbra/error.h"
#include "penumbra/generate.h"
#include "penumbra/io.h"
#include "penumbra/irradiance.h"
#include "penumbra/irradiance_image.h"
#include "penumbra/limits.h"
#include "penumbra/locate.h"
#include "penumbra/pipeline.h"
#include "penumbra/shadows.h"
#include "penumbra/skeleton.h"
#include "penumbra/view.h"

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace nb = nanobind;
using namespace nb::literals;

namespace {

using penumbra::Rational;
using penumbra::Scene;

// str(v) of a Python object.
std::string text_of(const nb::handle& v) {
  const nb::str s = nb::steal<nb::str>(PyObject_Str(v.ptr()));
  if (!s.is_valid()) throw nb::python_error();
  return s.c_str();
}

// An exact rational from a Python int, Fraction, float or str (TypeError for anything else).
Rational exact(const nb::handle& v, const char* what) {
  if (nb::isinstance<nb::bool_>(v)) throw nb::type_error((std::string(what) + ": a number is required, not a bool").c_str());
  if (nb::isinstance<nb::int_>(v)) return penumbra::parse_rational(text_of(v));
  if (nb::isinstance<nb::float_>(v)) {
    const double d = nb::cast<double>(v);
    if (!std::isfinite(d)) throw penumbra::Error(penumbra::Error_kind::bad_input, std::string(what) + ": not a finite number");
    return Rational(d);  // exact: every double is a dyadic rational
  }
  if (nb::isinstance<nb::str>(v)) {
    try {
      return penumbra::parse_rational(text_of(v));
    } catch (const penumbra::Error& e) {  // bad input: the only error parse_rational throws
      throw penumbra::Error(penumbra::Error_kind::bad_input, std::string(what) + ": " + e.what());
    }
  }
  if (nb::hasattr(v, "numerator") && nb::hasattr(v, "denominator")) {  // fractions.Fraction
    const std::string n = text_of(v.attr("numerator"));
    const std::string d = text_of(v.attr("denominator"));
    return penumbra::parse_rational(n + "/" + d);
  }
  throw nb::type_error((std::string(what) + ": expected an int, float, str or fractions.Fraction").c_str());
}

nb::object json_loads(const std::string& text) { return nb::module_::import_("json").attr("loads")(text); }

// A scene with its classifier, built on first use (the classifier keeps a reference to the scene,
// so both live in one object).
struct Py_scene {
  Scene scene;
  std::unique_ptr<penumbra::View_classifier> vc;
  const penumbra::View_classifier& classifier() {
    if (!vc) vc = std::make_unique<penumbra::View_classifier>(scene);
    return *vc;
  }
};

std::vector<std::string> light_names(const Scene& s) {
  std::vector<std::string> out;
  for (int i : s.light_indices()) out.push_back(s.objects[i].name);
  return out;
}

int light_position(const Scene& s, const std::optional<std::string>& name) {
  if (!name) return -1;
  const int i = s.light_position(*name);
  if (i < 0)
    throw penumbra::Error(penumbra::Error_kind::bad_input,
                          s.source + ": no light named '" + *name + "' (lights: " + s.light_names() + ")");
  return i;
}

nb::dict classify(Py_scene& ps, const nb::handle& x, const nb::handle& y) {
  const Rational rx = exact(x, "x"), ry = exact(y, "y");
  const penumbra::Classification c = ps.classifier().classify(rx, ry);
  nb::dict out;
  const auto lights = ps.scene.light_indices();
  for (std::size_t i = 0; i < lights.size(); ++i)
    out[nb::str(ps.scene.objects[lights[i]].name.c_str())] = nb::str(penumbra::label_name(c.per_light[i]));
  out[nb::str("*")] = nb::str(penumbra::label_name(c.combined));
  return out;
}

// classify for many points at once (locate.h): [{light name: label, '*': combined}, ...] in order.
nb::list classify_points(Py_scene& ps, const nb::iterable& points, const std::string& method, int threads) {
  std::vector<std::pair<Rational, Rational>> q;
  std::size_t k = 0;
  for (nb::handle p : points) {
    const nb::sequence xy = nb::borrow<nb::sequence>(p);
    if (nb::len(xy) != 2) throw nb::type_error(("points[" + std::to_string(k) + "]: expected a pair (x, y)").c_str());
    const std::string wx = "points[" + std::to_string(k) + "].x", wy = "points[" + std::to_string(k) + "].y";
    q.emplace_back(exact(xy[0], wx.c_str()), exact(xy[1], wy.c_str()));
    ++k;
  }
  penumbra::Locate_options o;
  o.method = penumbra::parse_locate_method(method);
  if (threads < 0 || threads > penumbra::limits::max_threads)
    throw penumbra::Error(penumbra::Error_kind::bad_input, "threads: " + std::to_string(threads) + " is not 0 (every core) or 1 .. " +
                                                               std::to_string(penumbra::limits::max_threads));
  o.threads = threads;
  std::vector<penumbra::Classification> cs;
  {
    nb::gil_scoped_release release;
    cs = penumbra::classify_many(ps.classifier(), q, o);
  }
  const auto lights = ps.scene.light_indices();
  nb::list out;
  for (const auto& c : cs) {
    nb::dict d;
    for (std::size_t i = 0; i < lights.size(); ++i)
      d[nb::str(ps.scene.objects[lights[i]].name.c_str())] = nb::str(penumbra::label_name(c.per_light[i]));
    d[nb::str("*")] = nb::str(penumbra::label_name(c.combined));
    out.append(d);
  }
  return out;
}

// {light name: E, '*': total, 'error_bound': bound on |exact total - total|} (irradiance.h).
nb::dict irradiance_at(Py_scene& ps, const nb::handle& x, const nb::handle& y) {
  const Rational rx = exact(x, "x"), ry = exact(y, "y");
  const penumbra::View_classifier& vc = ps.classifier();  // built with the GIL held
  penumbra::Irradiance e;
  {
    nb::gil_scoped_release release;
    e = penumbra::irradiance(vc, rx, ry);
  }
  nb::dict out;
  const auto lights = ps.scene.light_indices();
  for (std::size_t i = 0; i < lights.size(); ++i) out[nb::str(ps.scene.objects[lights[i]].name.c_str())] = e.per_light[i];
  out[nb::str("*")] = e.value;
  out[nb::str("error_bound")] = e.error_bound;
  return out;
}

// The total irradiance at the pixel centres of `window` (raster.h), a float32 array of shape
// (height, width), row 0 at the top (y1).
nb::ndarray<nb::numpy, float, nb::ndim<2>> irradiance_image(Py_scene& ps, const std::vector<nb::object>& window,
                                                             const std::vector<int>& size,
                                                             const std::optional<std::string>& light, int threads) {
  if (window.size() != 4)
    throw penumbra::Error(penumbra::Error_kind::bad_input, "window: four numbers [x0, y0, x1, y1] are needed");
  if (size.size() != 1 && size.size() != 2)
    throw penumbra::Error(penumbra::Error_kind::bad_input, "size: [width] or [width, height] is needed");
  penumbra::Raster_options o;
  o.x0 = exact(window[0], "window x0");
  o.y0 = exact(window[1], "window y0");
  o.x1 = exact(window[2], "window x1");
  o.y1 = exact(window[3], "window y1");
  o.width = size[0];
  o.height = size.size() > 1 ? size[1] : size[0];
  if (o.width <= 0 || o.height <= 0 || o.width > 20000 || o.height > 20000)
    throw penumbra::Error(penumbra::Error_kind::bad_input, "size: width and height must be between 1 and 20000");
  o.light_rank = light_position(ps.scene, light);
  o.threads = threads;
  const penumbra::View_classifier& vc = ps.classifier();  // built with the GIL held
  auto* data = new std::vector<float>();
  nb::capsule owner(data, [](void* p) noexcept { delete static_cast<std::vector<float>*>(p); });
  {
    nb::gil_scoped_release release;
    *data = penumbra::irradiance_image(vc, o).total;
  }
  return nb::ndarray<nb::numpy, float, nb::ndim<2>>(data->data(), {static_cast<std::size_t>(o.height), static_cast<std::size_t>(o.width)},
                                                   owner);
}

nb::object shadows(Py_scene& ps, const std::optional<std::vector<nb::object>>& window, double tolerance,
                   const std::optional<std::string>& light, int threads, bool full_skeleton) {
  const Scene& scene = ps.scene;
  penumbra::Pipeline_options po;
  po.light_rank = light_position(scene, light);
  po.tolerance = tolerance;
  po.threads = threads;
  po.full_skeleton = full_skeleton;
  if (window) {
    if (window->size() != 4)
      throw penumbra::Error(penumbra::Error_kind::bad_input, "window: four numbers [x0, y0, x1, y1] are needed");
    po.window = penumbra::Window{exact((*window)[0], "window x0"), exact((*window)[1], "window y0"),
                                 exact((*window)[2], "window x1"), exact((*window)[3], "window y1")};
  }
  penumbra::validate_pipeline_options(po);  // with the GIL: a bad option costs nothing
  std::string text;
  std::vector<std::string> warnings;
  {
    nb::gil_scoped_release release;
    penumbra::Shadow_result r = penumbra::shadows_of_scene(scene, po);
    text = penumbra::shadows_to_json(r);
    warnings = std::move(r.warnings);
  }
  // What the CLI prints on standard error (degenerate configurations the skeleton skipped).
  for (const std::string& w : warnings)
    if (PyErr_WarnEx(PyExc_RuntimeWarning, w.c_str(), 1) != 0) throw nb::python_error();
  return json_loads(text);
}

nb::object skeleton(Py_scene& ps, int threads, bool classical) {
  if (threads < 0 || threads > penumbra::limits::max_threads)
    throw penumbra::Error(penumbra::Error_kind::bad_input, "threads: " + std::to_string(threads) + " is not 0 (every core) or 1 .. " +
                                                               std::to_string(penumbra::limits::max_threads));
  std::string text;
  {
    nb::gil_scoped_release release;
    penumbra::Skeleton_options sko;
    sko.threads = threads;
    sko.classical = classical;
    text = penumbra::skeleton_to_json(ps.scene, penumbra::compute_skeleton(ps.scene, sko));
  }
  return json_loads(text);
}

}  // namespace

NB_MODULE(_core, m) {
  m.doc() = "Exact umbra, penumbra and full-light regions cast on a plane by convex polyhedra (penumbra's C++ library).";
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const penumbra::Error& e) {
      PyErr_SetString(e.kind() == penumbra::Error_kind::internal ? PyExc_RuntimeError : PyExc_ValueError, e.what());
    }
  });

  nb::class_<Py_scene>(m, "Scene", "A validated scene: convex objects that may touch but not overlap, some of them lights, and the receiving plane.")
      .def_prop_ro("source", [](const Py_scene& s) { return s.scene.source; }, "Where the scene came from (a file name).")
      .def_prop_ro("objects", [](const Py_scene& s) {
            std::vector<std::string> out;
            for (const auto& o : s.scene.objects) out.push_back(o.name);
            return out;
          }, "The objects' names, in the file's order.")
      .def_prop_ro("lights", [](const Py_scene& s) { return light_names(s.scene); }, "The lights' names.")
      .def_prop_ro("warnings", [](const Py_scene& s) { return s.scene.warnings; }, "Warnings of the reader (points not in convex position).")
      .def_prop_ro("contacts", [](const Py_scene& s) {
            std::vector<std::pair<std::string, std::string>> out;
            for (const auto& c : s.scene.contacts) out.emplace_back(s.scene.objects[c.a].name, s.scene.objects[c.b].name);
            return out;
          }, "The touching pairs of objects, as (name, name) in file order (the blocking rule of "
             "docs/classifier.md; classify, skeleton and shadows handle them).")
      .def_prop_ro("resting", [](const Py_scene& s) {
            std::vector<std::string> out;
            for (int r : s.scene.resting) out.push_back(s.scene.objects[r].name);
            return out;
          }, "The objects resting on the receiving plane (a face, an edge or a vertex on it), in file order: their "
             "footprints are umbra for every light (classify, skeleton and shadows handle them).")
      .def("to_json", [](const Py_scene& s) { return penumbra::scene_to_json(s.scene); },
           "The scene in penumbra's JSON format (docs/scene-format.md), exact rationals as strings.")
      .def("classify", &classify, "x"_a, "y"_a,
           "Exact labels of the plane point (x, y): {light name: label, '*': combined}, labels 'umbra', "
           "'penumbra', 'full' or 'penumbra/full' (exactly on that boundary).")
      .def("classify_points", &classify_points, "points"_a, "method"_a = "auto", "threads"_a = 0,
           "classify for many points: a list of the same dicts, in order. method 'classifier' (one exact "
           "classification per point, on `threads` threads, 0: every core), 'map' (the exact shadow map, built "
           "once, answers by exact point location; the classifier answers points on its boundaries; ValueError "
           "for a scene shadows refuses) or 'auto' (the map from 10,000 points per object when the scene allows "
           "it). The labels never depend on the method (docs/classifier.md, 'Many points').")
      .def("irradiance", &irradiance_at, "x"_a, "y"_a,
           "Certified irradiance at the plane point (x, y), each light a Lambertian emitter of unit radiance "
           "(docs/irradiance.md): {light name: E, '*': total, 'error_bound': bound on the total's error}.")
      .def("irradiance_image", &irradiance_image, "window"_a, "size"_a, "light"_a = nb::none(), "threads"_a = 0,
           "Total irradiance at the pixel centres of window [x0, y0, x1, y1], size [width] or [width, height]: a "
           "float32 numpy array of shape (height, width), row 0 at the top; light: one light's name, or all.")
      .def("shadows", &shadows, "window"_a = nb::none(), "tolerance"_a = 0.0, "light"_a = nb::none(), "threads"_a = 0,
           "full_skeleton"_a = false,
           "The exact regions and boundaries, as the dict of result.json (docs/shadows.md). window: [x0, y0, x1, y1] "
           "(default: every bounded feature with a margin); tolerance: of the polylines (0: 1/2000 of the window's "
           "diagonal); light: one light's name, or all.")
      .def("skeleton", &skeleton, "threads"_a = 0, "classical"_a = false,
           "The topological visibility skeleton (full), as the dict `penumbra skeleton -o` writes.");

  m.def("read_scene", [](const std::string& path) { return new Py_scene{penumbra::read_scene(path), nullptr}; }, "path"_a,
        nb::rv_policy::take_ownership, "Reads and validates a scene file (JSON, docs/scene-format.md).");
  m.def("parse_scene", [](const std::string& text, const std::string& source) {
          return new Py_scene{penumbra::parse_scene(text, source), nullptr};
        }, "text"_a, "source"_a = "<string>", nb::rv_policy::take_ownership, "Reads and validates a scene from JSON text.");
  m.def("generate", [](const std::string& family, int k, std::optional<int> p, std::uint64_t seed, int lights) {
          penumbra::Generator_options o;
          o.family = penumbra::parse_family(family);
          const bool boxes = o.family == penumbra::Scene_family::boxes || o.family == penumbra::Scene_family::city;
          if (boxes && p)
            throw penumbra::Error(penumbra::Error_kind::bad_input,
                                  "generate: p has no meaning for the " + family + " family (axis-aligned boxes): leave it out");
          if (!boxes && !p)
            throw penumbra::Error(penumbra::Error_kind::bad_input,
                                  "generate: the " + family + " family needs p (points per sphere)");
          o.k = k;
          if (p) o.p = *p;
          o.seed = seed;
          o.lights = lights;
          return new Py_scene{penumbra::generate_scene(o), nullptr};
        }, "family"_a, "k"_a, "p"_a = nb::none(), "seed"_a = 1, "lights"_a = 1, nb::rv_policy::take_ownership,
        "A random scene: family 'cube', 'slices' or 'cone' (the paper's experiments: k spheres of p points), or "
        "'boxes' or 'city' (degenerate scenes of k axis-aligned boxes with integer corners, touching and on the floor; "
        "no p; include/penumbra/generate.h).");
}
