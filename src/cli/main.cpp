// penumbra: the command-line tool. Parses arguments and calls the library; nothing else.
// Errors: every failure is a penumbra::Error (error.h) mapped once, in main, to the exit status
// (exit_status: 2 for bad input, usage and not supported, 1 for an internal error).
#include "penumbra/error.h"
#include "penumbra/exr.h"
#include "penumbra/files.h"
#include "penumbra/generate.h"
#include "penumbra/io.h"
#include "penumbra/irradiance.h"
#include "penumbra/irradiance_image.h"
#include "penumbra/limits.h"
#include "penumbra/locate.h"
#include "penumbra/pipeline.h"
#include "penumbra/progress.h"
#include "penumbra/raster.h"
#include "penumbra/scene.h"
#include "penumbra/shadows.h"
#include "penumbra/shadows_drawing.h"
#include "penumbra/skeleton.h"
#include "penumbra/view.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <cmath>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>


using namespace penumbra;

namespace {

const char* kUsage = R"(penumbra -- exact umbra, penumbra and full-light regions cast on a plane

usage:
  penumbra classify SCENE [--points FILE|-] [--threads N] [--method auto|classifier|map] [--stats] [-o FILE]
      classify plane points (lines "x y", exact decimals or fractions; from FILE or stdin);
      prints "x y COMBINED NAME=LABEL ..." per point, in input order; --method map locates the
      points in the exact shadow map (the classifier answers points on its boundaries), auto
      (default) does so for many points (10000 per object) when the scene allows it; the labels
      never depend on the method; --stats prints the phases on stderr
  penumbra raster SCENE --window X0 Y0 X1 Y1 --size W [H] [--light NAME] [--threads N] -o OUT.png
      reference image: one exact classification per pixel centre
  penumbra irradiance SCENE [--points FILE|-] [--bounds] [-o FILE]
      certified irradiance at plane points (each light a unit-radiance Lambertian emitter;
      docs/irradiance.md): "x y TOTAL NAME=VALUE ..." per point; --bounds adds "[lo,hi]"
  penumbra irradiance SCENE --window X0 Y0 X1 Y1 --size W [H] [--light NAME] [--threads N]
                      [-o OUT.exr [--error]] [--png OUT.png]
      irradiance image, one certified value per pixel centre: linear float OpenEXR (channels
      total and one per light; --error adds the certified bound), --png a tone-mapped picture
  penumbra generate cube|slices|cone --k K --p P --seed S [--lights N] -o SCENE.json
      random scene of the paper's experiments (k spheres, p points on each)
  penumbra generate boxes|city --k K --seed S [--lights N] -o SCENE.json
      random degenerate scene: k axis-aligned boxes with integer corners, touching and on the
      floor, under flat or box lights (boxes), or k buildings on a grid of streets under one
      sky light (city); include/penumbra/generate.h
  penumbra check SCENE
      validate a scene; report touching objects and what breaks general position
  penumbra skeleton SCENE [--classical] [--brute-force] [--threads N] [-o skeleton.json [--stats-only]]
      the topological visibility skeleton: node and arc counts by kind, degeneracies;
      --stats-only writes the counts and degeneracies without the nodes and arcs
  penumbra shadows SCENE [--window X0 Y0 X1 Y1] [--tolerance T] [--light NAME] [--threads N]
                   -o RESULT.json [--svg OUT.svg] [--png OUT.png] [--curves] [--full-skeleton]
                   [--discontinuity-mesh]
      the exact umbra, penumbra and full-light regions and their boundaries (docs/shadows.md);
      --curves also draws the arrangements (a) and (b) in the pictures; --full-skeleton
      computes the whole skeleton, not only the arcs step 2 can use (slower; stats get gain2);
      --discontinuity-mesh adds each light's exact discontinuity mesh (docs/discontinuity-mesh.md)
  penumbra demo [--out DIR]
      exact shadows of the built-in scene (four triangles, one of them the light)

Labels: umbra, penumbra, full, penumbra/full (exactly on the penumbra/full-light boundary).
Exit status: 0 success, 2 bad input, usage or an unsupported scene (message on stderr, no
output file written), 1 internal error.
)";

// A bad command line: a bad-input Error, printed with a pointer to --help.
struct Usage_error : Error {
  explicit Usage_error(const std::string& what) : Error(Error_kind::bad_input, what) {}
};

// Minimal argument scanner: positional arguments and --options with a fixed number of values.
struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::vector<std::string>> options;
};

Args scan(int argc, char** argv, int first, const std::map<std::string, std::pair<int, int>>& spec) {
  Args a;
  for (int i = first; i < argc; ++i) {
    std::string s = argv[i];
    if (s.size() > 1 && s[0] == '-' && !(s.size() > 1 && (std::isdigit(static_cast<unsigned char>(s[1])) || s[1] == '.'))) {
      auto it = spec.find(s);
      if (it == spec.end()) throw Usage_error("unknown option '" + s + "'");
      auto& vals = a.options[s];
      const int lo = it->second.first, hi = it->second.second;
      int n = 0;
      while (n < hi && i + 1 < argc) {
        std::string v = argv[i + 1];
        if (n >= lo && v.size() > 1 && v[0] == '-' && !std::isdigit(static_cast<unsigned char>(v[1]))) break;
        vals.push_back(v);
        ++i;
        ++n;
      }
      if (n < lo) throw Usage_error("option '" + s + "' needs " + std::to_string(lo) + " value(s)");
    } else {
      a.positional.push_back(s);
    }
  }
  return a;
}

const std::string* opt1(const Args& a, const std::string& k) {
  auto it = a.options.find(k);
  return it == a.options.end() || it->second.empty() ? nullptr : &it->second[0];
}

int to_int(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  int v = 0;
  try {
    v = std::stoi(s, &n);
  } catch (const std::exception&) {  // not a number, or out of int's range
    n = std::string::npos;
  }
  if (n != s.size()) throw Usage_error(what + ": '" + s + "' is not an integer");
  return v;
}

Rational to_rational(const std::string& s, const std::string& what) {
  try {
    return parse_rational(s);
  } catch (const Error& e) {  // bad input: the only error parse_rational throws
    throw Usage_error(what + ": " + e.what());
  }
}

// --threads N: 0 (every core) or 1 .. limits::max_threads.
int to_threads(const std::string& s) {
  const int t = to_int(s, "--threads");
  if (t < 0 || t > limits::max_threads)
    throw Usage_error("--threads: " + s + " is not 0 (every core) or 1 .. " + std::to_string(limits::max_threads));
  return t;
}

// --tolerance T: a positive number (the pipeline checks it against the window).
double to_tolerance(const std::string& s) {
  const Rational tr = to_rational(s, "--tolerance");
  if (!(tr > 0)) throw Usage_error("--tolerance: must be positive");
  // The nearest double of a decimal (CGAL::to_double may be one ulp off); fractions as converted.
  double t = 0;
  try {
    t = s.find('/') == std::string::npos ? std::stod(s) : CGAL::to_double(tr);
  } catch (const std::out_of_range&) {
    throw Usage_error("--tolerance: '" + s + "' is out of the range of double-precision numbers");
  }
  if (!std::isfinite(t) || !(t > 0)) throw Usage_error("--tolerance: '" + s + "' is out of the range of double-precision numbers");
  return t;
}

void print_warnings(const Scene& s) {
  for (const auto& w : s.warnings) std::cerr << w << "\n";
}

int light_position(const Scene& scene, const std::string& name) {
  const int i = scene.light_position(name);
  if (i < 0) throw Usage_error("--light: '" + name + "' is not a light of " + scene.source + " (lights: " + scene.light_names() + ")");
  return i;
}

std::string format_classifications(const Scene& scene, const std::vector<Plane_point>& pts,
                                   const std::vector<Classification>& cs) {
  std::ostringstream out;
  const auto lights = scene.light_indices();
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const Plane_point& p = pts[k];
    const Classification& c = cs[k];
    out << p.x_text << " " << p.y_text << " " << label_name(c.combined);
    for (std::size_t i = 0; i < lights.size(); ++i)
      out << " " << scene.objects[lights[i]].name << "=" << label_name(c.per_light[i]);
    out << "\n";
  }
  return out.str();
}

std::vector<std::pair<Rational, Rational>> coordinates(const std::vector<Plane_point>& pts) {
  std::vector<std::pair<Rational, Rational>> q;
  q.reserve(pts.size());
  for (const Plane_point& p : pts) q.emplace_back(p.x, p.y);
  return q;
}

std::string classify_points(const View_classifier& vc, const std::vector<Plane_point>& pts) {
  Locate_options lo;
  lo.method = Locate_method::classifier;
  return format_classifications(vc.scene(), pts, classify_many(vc, coordinates(pts), lo));
}

int cmd_classify(int argc, char** argv) {
  Args a = scan(argc, argv, 2, {{"--points", {1, 1}}, {"-o", {1, 1}}, {"--threads", {1, 1}}, {"--method", {1, 1}}, {"--stats", {0, 0}}});
  if (a.positional.size() != 1) throw Usage_error("classify needs one SCENE");
  Locate_options lo;
  if (const std::string* t = opt1(a, "--threads")) lo.threads = to_threads(*t);
  if (const std::string* m = opt1(a, "--method")) {
    try {
      lo.method = parse_locate_method(*m);
    } catch (const Error& e) {
      throw Usage_error(e.what());
    }
  }
  const auto seconds_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  auto t0 = std::chrono::steady_clock::now();
  Scene scene = read_scene(a.positional[0]);
  print_warnings(scene);
  View_classifier vc(scene);
  const double t_scene = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  const std::string* f = opt1(a, "--points");
  const std::vector<Plane_point> pts = read_points_threads(f ? *f : std::string("-"), lo.threads);
  const double t_read = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  Locate_stats st;
  const std::vector<Classification> cs = classify_many(vc, coordinates(pts), lo, &st);
  const double t_classify = seconds_since(t0);
  for (const std::string& w : st.warnings) std::cerr << w << "\n";
  if (a.options.count("--stats"))
    std::cerr << "classify: scene and classifier " << t_scene << " s, reading points " << t_read << " s, classify_many "
              << t_classify << " s\n";
  if (a.options.count("--stats"))
    std::cerr << "classify: " << st.points << " points, method " << locate_method_name(st.used)
              << (st.map_refused.empty() ? "" : " (map refused: " + st.map_refused + ")") << "; map " << st.map_s
              << " s, index " << st.index_s << " s (" << st.free_cells << " of " << st.cells << " cells free, " << st.groups
              << " groups), location " << st.locate_s << " s, exact location " << st.exact_location_s << " s, classifier "
              << st.classify_s << " s; " << st.located << " points in free cells, " << st.fallbacks
              << " located exactly, " << st.on_boundaries << " (point, light) pairs on boundaries or outside the window" << (st.mismatch ? "; self-check MISMATCH" : "") << "\n";
  t0 = std::chrono::steady_clock::now();
  const std::string out = classification_lines(scene, pts, cs, lo.threads);
  if (const std::string* o = opt1(a, "-o"))
    write_file_atomically(*o, out);
  else
    std::cout << out;
  if (a.options.count("--stats") && !st.map_timings.empty()) {
    std::cerr << "classify: map phases:";
    for (const auto& [name, sec] : st.map_timings) std::cerr << " " << name << " " << sec << " s";
    std::cerr << "\n";
  }
  if (a.options.count("--stats")) std::cerr << "classify: output " << seconds_since(t0) << " s\n";
  return 0;
}

// "x y TOTAL NAME=VALUE ..." per point: certified irradiances (irradiance.h), ten significant
// digits (the enclosures are within 1e-9 relative), 0 exactly in the umbra; with `bounds`, each
// value is followed by its certified enclosure "[lo,hi]".
std::string irradiance_points(const View_classifier& vc, const std::vector<Plane_point>& pts, bool bounds) {
  const Scene& scene = vc.scene();
  std::ostringstream out;
  const auto lights = scene.light_indices();
  char buf[96];
  const auto put = [&](double value, const Irradiance_interval& b) {
    std::snprintf(buf, sizeof buf, "%.10g", value);
    out << buf;
    if (bounds) {
      std::snprintf(buf, sizeof buf, "[%.17g,%.17g]", b.lo, b.hi);
      out << buf;
    }
  };
  for (const Plane_point& p : pts) {
    const Irradiance e = irradiance(vc, p.x, p.y);
    out << p.x_text << " " << p.y_text << " ";
    put(e.value, e.bound);
    for (std::size_t i = 0; i < lights.size(); ++i) {
      out << " " << scene.objects[lights[i]].name << "=";
      put(e.per_light[i], e.lights[i].bound);
    }
    out << "\n";
  }
  return out.str();
}

Raster_options window_options(const Args& a, const std::string& cmd) {
  Raster_options o;
  auto w = a.options.find("--window");
  if (w == a.options.end()) throw Usage_error(cmd + " needs --window X0 Y0 X1 Y1");
  o.x0 = to_rational(w->second[0], "--window");
  o.y0 = to_rational(w->second[1], "--window");
  o.x1 = to_rational(w->second[2], "--window");
  o.y1 = to_rational(w->second[3], "--window");
  if (!(o.x0 < o.x1) || !(o.y0 < o.y1)) throw Usage_error("--window: need X0 < X1 and Y0 < Y1");
  auto s = a.options.find("--size");
  if (s == a.options.end()) throw Usage_error(cmd + " needs --size W [H]");
  o.width = to_int(s->second[0], "--size");
  o.height = s->second.size() > 1 ? to_int(s->second[1], "--size") : o.width;
  if (o.width <= 0 || o.height <= 0 || o.width > 20000 || o.height > 20000)
    throw Usage_error("--size: width and height must be between 1 and 20000");
  if (const std::string* t = opt1(a, "--threads")) o.threads = to_threads(*t);
  return o;
}

int cmd_raster(int argc, char** argv) {
  Args a = scan(argc, argv, 2, {{"--window", {4, 4}}, {"--size", {1, 2}}, {"--light", {1, 1}}, {"--threads", {1, 1}}, {"-o", {1, 1}}});
  if (a.positional.size() != 1) throw Usage_error("raster needs one SCENE");
  const std::string* out = opt1(a, "-o");
  if (!out) throw Usage_error("raster needs -o OUT.png");
  Raster_options o = window_options(a, "raster");
  Scene scene = read_scene(a.positional[0]);
  print_warnings(scene);
  if (const std::string* l = opt1(a, "--light")) o.light_rank = light_position(scene, *l);
  o.progress = true;
  View_classifier vc(scene);
  Raster r = rasterize(vc, o);
  write_png(r, *out);
  std::size_t count[4] = {0, 0, 0, 0};
  for (Label l : r.labels) ++count[static_cast<int>(l)];
  std::cerr << "penumbra: wrote " << *out << " (" << r.width << "x" << r.height << "): umbra " << count[0]
            << ", penumbra " << count[1] << ", full " << count[2] << ", penumbra/full " << count[3] << " pixels\n";
  return 0;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// penumbra irradiance SCENE [--points FILE|-] [--bounds] [-o FILE]
// penumbra irradiance SCENE --window X0 Y0 X1 Y1 --size W [H] [--light NAME] [--threads N]
//                     -o OUT.exr [--png OUT.png] [--error]
int cmd_irradiance(int argc, char** argv) {
  Args a = scan(argc, argv, 2, {{"--points", {1, 1}}, {"--bounds", {0, 0}}, {"--window", {4, 4}}, {"--size", {1, 2}},
                                {"--light", {1, 1}}, {"--threads", {1, 1}}, {"-o", {1, 1}}, {"--png", {1, 1}},
                                {"--error", {0, 0}}});
  if (a.positional.size() != 1) throw Usage_error("irradiance needs one SCENE");
  const bool image = a.options.count("--window") || a.options.count("--size");
  const std::string* out = opt1(a, "-o");
  if (!image) {
    for (const char* o : {"--light", "--threads", "--png", "--error"})
      if (a.options.count(o)) throw Usage_error(std::string(o) + " is an option of irradiance images (--window, --size)");
    Scene scene = read_scene(a.positional[0]);
    print_warnings(scene);
    View_classifier vc(scene);
    const std::string* f = opt1(a, "--points");
    const std::string text = irradiance_points(vc, read_points(f ? *f : std::string("-")), a.options.count("--bounds") > 0);
    if (out) write_file_atomically(*out, text);
    else std::cout << text;
    return 0;
  }
  if (a.options.count("--points") || a.options.count("--bounds"))
    throw Usage_error("--points and --bounds are options of irradiance at points, not of images");
  const std::string* png = opt1(a, "--png");
  if (!out && !png) throw Usage_error("irradiance images need -o OUT.exr and/or --png OUT.png");
  if (out && !ends_with(*out, ".exr")) throw Usage_error("-o: an irradiance image is written as OpenEXR: name it *.exr");
  if (out && !exr_supported())
    throw Error(Error_kind::not_supported, "-o " + *out + ": this penumbra was built without OpenEXR (install libopenexr-dev and rebuild), use --png");
  if (!out && a.options.count("--error")) throw Usage_error("--error adds a channel to the -o OUT.exr image");
  Raster_options o = window_options(a, "irradiance");
  Scene scene = read_scene(a.positional[0]);
  print_warnings(scene);
  if (const std::string* l = opt1(a, "--light")) o.light_rank = light_position(scene, *l);
  o.progress = true;
  View_classifier vc(scene);
  const Irradiance_image img = irradiance_image(vc, o);
  std::vector<std::pair<std::string, std::string>> files;
  if (out) files.emplace_back(*out, irradiance_exr(img, a.options.count("--error") > 0));
  if (png) files.emplace_back(*png, irradiance_png(img));
  write_files_atomically(files);
  float max_error = 0;
  for (float e : img.error) max_error = std::max(max_error, e);
  std::cerr << "penumbra: wrote";
  for (const auto& f : files) std::cerr << " " << f.first;
  std::cerr << " (" << img.width << "x" << img.height << "): irradiance up to " << img.max_total()
            << " (pi for an unobstructed sky), certified error at most " << max_error << " per pixel\n";
  return 0;
}

int cmd_generate(int argc, char** argv) {
  Args a = scan(argc, argv, 2, {{"--k", {1, 1}}, {"--p", {1, 1}}, {"--seed", {1, 1}}, {"--lights", {1, 1}}, {"-o", {1, 1}}});
  if (a.positional.size() != 1) throw Usage_error("generate needs a family: cube, slices, cone, boxes or city");
  Generator_options g;
  try {
    g.family = parse_family(a.positional[0]);
  } catch (const Error& e) {  // bad input: the only error parse_family throws
    throw Usage_error(e.what());
  }
  if (const std::string* s = opt1(a, "--k")) g.k = to_int(*s, "--k");
  if (const std::string* s = opt1(a, "--p")) {
    if (g.family == Scene_family::boxes || g.family == Scene_family::city)
      throw Usage_error("--p has no meaning for the " + family_name(g.family) +
                        " family (axis-aligned boxes, not points on spheres): leave it out");
    g.p = to_int(*s, "--p");
  }
  if (const std::string* s = opt1(a, "--seed")) {
    const int seed = to_int(*s, "--seed");
    if (seed < 0) throw Usage_error("--seed: '" + *s + "' is negative (a seed is an integer from 0 to 2147483647)");
    g.seed = static_cast<std::uint64_t>(seed);
  }
  if (const std::string* s = opt1(a, "--lights")) g.lights = to_int(*s, "--lights");
  const std::string* out = opt1(a, "-o");
  if (!out) throw Usage_error("generate needs -o SCENE.json");
  Scene s;
  try {
    s = generate_scene(g);
  } catch (const Error& e) {
    if (e.kind() != Error_kind::bad_input) throw;  // bad options are a usage error; the rest as they are
    throw Usage_error(e.what());
  }
  write_file_atomically(*out, scene_to_json(s));
  std::cerr << "penumbra: wrote " << *out << " (" << s.source << ")\n";
  return 0;
}

int cmd_check(int argc, char** argv) {
  Args a = scan(argc, argv, 2, {});
  if (a.positional.size() != 1) throw Usage_error("check needs one SCENE");
  Scene scene = read_scene(a.positional[0]);
  print_warnings(scene);
  std::size_t nv = 0, nf = 0, ne = 0;
  for (const auto& o : scene.objects) {
    nv += o.shape.vertices.size();
    nf += o.shape.faces.size();
    ne += o.shape.edges.size();
  }
  std::cout << scene.source << ": valid: " << scene.objects.size() << " objects (" << scene.light_indices().size()
            << " lights), " << nv << " vertices, " << ne << " edges, " << nf << " faces\n";
  for (const Contact& c : scene.contacts)
    std::cout << "contact: '" << scene.objects[c.a].name << "' and '" << scene.objects[c.b].name
              << "' touch (the blocking rule: docs/classifier.md)\n";
  for (int r : scene.resting)
    std::cout << "resting: '" << scene.objects[r].name << "' rests on the receiving plane by "
              << footprint_kind(scene.objects[r])
              << " (its footprint is umbra for every light)\n";
  const General_position_report rep = general_position_report(scene);
  for (const auto& d : rep.defects) std::cout << "general position: " << d.kind << ": " << d.description << "\n";
  for (const auto& s : rep.skipped) std::cout << "general position: " << s << "\n";
  if (rep.defects.empty() && rep.skipped.empty()) std::cout << "general position: no defect found\n";
  return 0;
}

int cmd_skeleton(int argc, char** argv) {
  Args a = scan(argc, argv, 2, {{"--brute-force", {0, 0}}, {"--threads", {1, 1}}, {"-o", {1, 1}}, {"--classical", {0, 0}},
                                {"--stats-only", {0, 0}}});
  if (a.positional.size() != 1) throw Usage_error("skeleton needs one SCENE");
  const bool stats_only = a.options.count("--stats-only") > 0;
  if (stats_only && !a.options.count("-o")) throw Usage_error("--stats-only is an option of the JSON written by -o FILE");
  Scene scene = read_scene(a.positional[0]);
  print_warnings(scene);
  Skeleton_options so;
  if (const std::string* t = opt1(a, "--threads")) so.threads = to_threads(*t);
  so.classical = a.options.count("--classical") > 0;
  const bool brute = a.options.count("--brute-force") > 0;
  const auto t0 = std::chrono::steady_clock::now();
  const Skeleton sk = brute ? brute_force_skeleton(scene) : compute_skeleton(scene, so);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Skeleton_stats st = sk.stats();
  std::size_t joints = 0, jointed = 0;
  for (const auto& arc : sk.arcs) {
    std::size_t j = 0;
    for (const auto& c : arc.chains) j += c.size() - 1;
    joints += j;
    if (j) ++jointed;
  }
  std::cout << "nodes: " << sk.nodes.size() << " (vv " << st.vv << ", vee " << st.vee << ", eeee " << st.eeee << ")\n"
            << "arcs: " << sk.arcs.size() << " (ev " << st.ev << ", eee " << st.eee << "; " << jointed
            << " eee arcs pass " << joints << " edge-to-edge joints within faces)\n"
            << "time: " << secs << " s (" << (brute ? "brute force" : "product algorithm") << ";";
  for (const auto& [phase, t] : sk.timings) std::cout << " " << phase << " " << t << " s,";
  std::cout << " threads: " << (so.threads > 0 ? std::to_string(so.threads) : std::string("all")) << ")\n";
  std::cout << "germs (orientation leaving the plane):";
  for (int g = 0; g < 8; ++g) std::cout << " " << germ_name(static_cast<Germ>(g)) << " " << st.germ[g];
  std::cout << "\ntypes:";
  for (int t = 1; t <= 4; ++t) std::cout << " " << t << ": " << st.type[t];
  std::cout << "; parallel to the plane: " << st.no_trace << "\n";
  const double gain2 = st.gain2();
  std::cout << "step 2 uses " << st.relevant_a << " arcs in arrangement (a), " << st.relevant_b
            << " in (b): gain2 = " << gain2 << "\n";
  if (sk.classical.computed) {
    const Classical_counts& c = sk.classical;
    std::cout << "classical skeleton: " << c.total() << " nodes (VV " << c.vv << ", VEE " << c.vee << ", EEEE " << c.eeee
              << ", FvE " << c.fve << ", FEE " << c.fee << ", FF " << c.ff << "; " << c.degenerate
              << " non-generic candidates skipped): gain1 = "
              << (c.total() ? 1.0 - static_cast<double>(sk.nodes.size()) / static_cast<double>(c.total()) : 0.0) << "\n";
  }
  std::size_t shown = 0;
  for (const auto& d : sk.degeneracies)
    if (shown++ < 20) std::cout << "degenerate: " << d.kind << ": " << d.description << "\n";
  if (sk.degeneracies.size() > 20) std::cout << "degenerate: ... " << sk.degeneracies.size() - 20 << " more\n";
  if (const std::string* o = opt1(a, "-o")) {
    write_file_atomically(*o, skeleton_to_json(scene, sk, stats_only));
    std::cout << "wrote " << *o << "\n";
  }
  return 0;
}

struct Shadow_files {
  std::string json, svg, png;
  bool curves = false;
  bool full_skeleton = false;
  bool discontinuity_mesh = false;
};

// The pipeline (shadows_of_scene), then every output at once, all or nothing.
Shadow_result run_shadows(const Scene& scene, Pipeline_options po, const Shadow_files& files) {
  po.full_skeleton = files.full_skeleton;
  po.keep_arrangement_curves = files.curves;
  po.discontinuity_mesh = files.discontinuity_mesh;
  // On a terminal, say what is being computed (long runs take minutes).
  const bool tty = stderr_is_terminal();
  const auto t_start = std::chrono::steady_clock::now();
  if (tty)
    po.progress = [&](const std::string& what) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
      std::fprintf(stderr, "\r\033[K[%7.1f s] %s", s, what.c_str());
      std::fflush(stderr);
    };
  Shadow_result res;
  try {
    res = shadows_of_scene(scene, po);
  } catch (...) {
    if (tty) std::fprintf(stderr, "\r\033[K");
    throw;
  }
  for (const std::string& w : res.warnings) std::cerr << w << "\n";
  if (tty) std::fprintf(stderr, "\r\033[K");
  std::vector<std::pair<std::string, std::string>> out;
  if (!files.json.empty()) out.emplace_back(files.json, shadows_to_json(res));
  if (!files.svg.empty() || !files.png.empty()) {
    const Drawing d = shadows_drawing(res, po.light_rank >= 0 ? res.layers.front().light : res.layers.back().light, files.curves);
    if (!files.svg.empty()) out.emplace_back(files.svg, drawing_to_svg(d));
    if (!files.png.empty()) out.emplace_back(files.png, drawing_to_png(d));
  }
  write_files_atomically(out);
  return res;
}

void print_shadow_summary(const Shadow_result& res, const Shadow_files& files) {
  std::cout << "window [" << CGAL::to_double(res.window.x0) << ", " << CGAL::to_double(res.window.y0) << "] x ["
            << CGAL::to_double(res.window.x1) << ", " << CGAL::to_double(res.window.y1) << "], tolerance " << res.tolerance
            << "\n";
  for (const Shadow_layer& L : res.layers) {
    std::cout << "light " << L.light << ":";
    if (L.light != "*")
      std::cout << " (a) " << L.a.traces << " traces, " << L.a.edges << " edges, " << L.a.kept_edges << " kept; (b) "
                << L.b.traces << " traces, " << L.b.edges << " edges, " << L.b.kept_edges << " kept;";
    std::size_t polys[3] = {0, 0, 0};
    for (const Shadow_region& r : L.regions) polys[static_cast<int>(r.kind)] += r.polygons.size();
    std::cout << " umbra " << polys[0] << ", penumbra " << polys[1] << ", full " << polys[2] << " polygons; "
              << L.umbra_penumbra.size() << " umbra-penumbra and " << L.penumbra_full.size() << " penumbra-full curves\n";
  }
  std::cout << "time:";
  double total = 0;
  for (const auto& [phase, t] : res.timings) {
    std::cout << " " << phase << " " << t << " s,";
    total += t;
  }
  std::cout << " total " << total << " s\n";
  for (const std::string* f : {&files.json, &files.svg, &files.png})
    if (!f->empty()) std::cout << "wrote " << *f << "\n";
}

int cmd_shadows(int argc, char** argv) {
  Args a = scan(argc, argv, 2,
                {{"--window", {4, 4}}, {"--tolerance", {1, 1}}, {"--light", {1, 1}}, {"--threads", {1, 1}}, {"-o", {1, 1}},
                 {"--svg", {1, 1}}, {"--png", {1, 1}}, {"--curves", {0, 0}}, {"--full-skeleton", {0, 0}},
                 {"--discontinuity-mesh", {0, 0}}});
  if (a.positional.size() != 1) throw Usage_error("shadows needs one SCENE");
  Shadow_files files;
  if (const std::string* o = opt1(a, "-o")) files.json = *o;
  if (const std::string* o = opt1(a, "--svg")) files.svg = *o;
  if (const std::string* o = opt1(a, "--png")) files.png = *o;
  files.curves = a.options.count("--curves") > 0;
  files.full_skeleton = a.options.count("--full-skeleton") > 0;
  files.discontinuity_mesh = a.options.count("--discontinuity-mesh") > 0;
  if (files.json.empty() && files.svg.empty() && files.png.empty())
    throw Usage_error("shadows needs an output: -o RESULT.json, --svg or --png");
  Pipeline_options po;
  if (a.options.count("--window")) {
    const auto& v = a.options.at("--window");
    Window w{to_rational(v[0], "--window"), to_rational(v[1], "--window"), to_rational(v[2], "--window"),
             to_rational(v[3], "--window")};
    if (!(w.x0 < w.x1) || !(w.y0 < w.y1)) throw Usage_error("--window: need X0 < X1 and Y0 < Y1");
    po.window = w;
  }
  if (const std::string* t = opt1(a, "--tolerance")) po.tolerance = to_tolerance(*t);
  if (const std::string* t = opt1(a, "--threads")) po.threads = to_threads(*t);
  validate_pipeline_options(po);  // before reading the scene: a bad option costs nothing
  Scene scene = read_scene(a.positional[0]);
  print_warnings(scene);
  if (const std::string* l = opt1(a, "--light")) po.light_rank = light_position(scene, *l);
  const Shadow_result res = run_shadows(scene, po, files);
  print_shadow_summary(res, files);
  return 0;
}

const char* kDemoScene = R"({
  "comment": "Built-in demo: four triangles, one of them the light (the paper's Figure 4 setting).",
  "objects": [
    {"name": "light", "light": true, "vertices": [[-1, -1, 10], [1.5, -0.5, 10.5], [-0.5, 1.5, 10]]},
    {"name": "A", "vertices": [[-2.5, -1.5, 5.2], [0.5, -2, 5.5], [-0.5, 0.6, 6]]},
    {"name": "B", "vertices": [[0.2, -0.7, 4], [2.6, -0.9, 4.5], [1.2, 2.0, 4.9]]},
    {"name": "C", "vertices": [[-1.9, 0.7, 3], [0.7, 1.3, 3.5], [-0.8, 2.7, 4]]}
  ]
}
)";

int cmd_demo(int argc, char** argv) {
  Args a = scan(argc, argv, 2, {{"--out", {1, 1}}});
  const std::string dir = opt1(a, "--out") ? *opt1(a, "--out") : std::string("demo-output");
  std::filesystem::create_directories(dir);
  const std::string scene_path = dir + "/scene.json";
  write_file_atomically(scene_path, kDemoScene);
  Scene scene = read_scene(scene_path);
  Shadow_files files{dir + "/result.json", dir + "/shadows.svg", dir + "/shadows.png", true};
  std::cout << "penumbra demo: scene " << scene_path << " (" << scene.objects.size() << " objects, light '"
            << scene.objects[scene.light_indices()[0]].name << "')\n";
  const Shadow_result res = run_shadows(scene, Pipeline_options(), files);
  print_shadow_summary(res, files);
  View_classifier vc(scene);
  std::istringstream pts("0 0\n-2 -4\n3 2\n8 8\n");
  std::cout << "exact classification of four points:\n" << classify_points(vc, read_points(pts, "demo points"));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string cmd = argv[1];
  try {
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::cout << kUsage;
      return 0;
    }
    if (cmd == "--version") {
      std::cout << "penumbra 0.1.0\n";
      return 0;
    }
    if (cmd == "classify") return cmd_classify(argc, argv);
    if (cmd == "raster") return cmd_raster(argc, argv);
    if (cmd == "generate") return cmd_generate(argc, argv);
    if (cmd == "check") return cmd_check(argc, argv);
    if (cmd == "irradiance") return cmd_irradiance(argc, argv);
    if (cmd == "demo") return cmd_demo(argc, argv);
    if (cmd == "skeleton") return cmd_skeleton(argc, argv);
    if (cmd == "shadows") return cmd_shadows(argc, argv);
    throw Usage_error("unknown command '" + cmd + "'");
  } catch (const Usage_error& e) {
    std::cerr << "penumbra: error: " << e.what() << "\n(see 'penumbra --help')\n";
    return exit_status(e.kind());
  } catch (const Error& e) {
    std::cerr << (e.kind() == Error_kind::internal ? "penumbra: internal error: " : "penumbra: error: ") << e.what() << "\n";
    return exit_status(e.kind());
  } catch (const std::exception& e) {
    std::cerr << "penumbra: internal error: " << e.what() << "\n";
    return exit_status(Error_kind::internal);
  }
}
