// Benchmark of the certified irradiance (irradiance.h) against the exact classifier (what
// `penumbra raster` does per pixel) on the pixel centres of a window, one thread.
// Prints a header and one CSV line per run: the machine, the build, the scene, the window, the
// time of each phase, the time per pixel by label and how often the geometry fell back to MPFI
// or to rationals. Windows: `default` (the shadows' default window) or `objects` ([-2, 13]^2,
// the extent of the cube family's objects).
#include "bench_common.h"
#include "penumbra/generate.h"
#include "penumbra/irradiance.h"
#include "penumbra/raster.h"
#include "penumbra/shadows.h"
#include "penumbra/view.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

using namespace penumbra;

int main(int argc, char** argv) {
  bench::Common_args args;
  args.g.k = 30;
  args.g.p = 32;
  args.threads = 1;
  int size = 128;
  std::string window = "default";
  if (!bench::parse_args(argc, argv, "irradiance_bench", false,
                         "[--family cube|slices|cone|boxes|city] [--k K] [--p P] [--seed S] [--size N] [--window default|objects] [--no-header] [--commit ID]",
                         args, [&](const std::string& a, const std::function<std::string()>& next) {
                           if (a == "--size") size = bench::int_option<int>("irradiance_bench", a, next(), 1, 4096);
                           else if (a == "--window") window = next();
                           else return false;
                           return true;
                         }))
    return 2;
  if (size < 1 || size > 4096 || (window != "default" && window != "objects")) {
    std::cerr << "irradiance_bench: --size 1 .. 4096, --window default|objects\n";
    return 2;
  }
  const Scene scene = generate_scene(args.g);
  const View_classifier vc(scene);
  const Window w = window == "default" ? default_window(vc) : Window{-2, -2, 13, 13};
  Raster_options ro;
  ro.x0 = w.x0;
  ro.y0 = w.y0;
  ro.x1 = w.x1;
  ro.y1 = w.y1;
  ro.width = ro.height = size;
  std::vector<std::pair<Rational, Rational>> pts;
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i) pts.push_back(pixel_centre(ro, i, j));
  std::vector<Label> labels(pts.size());
  auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < pts.size(); ++i) labels[i] = vc.classify(pts[i].first, pts[i].second).combined;
  const double t_classify = bench::seconds_since(t0);
  double t_label[4] = {0, 0, 0, 0};
  long n_label[4] = {0, 0, 0, 0}, mpfi_geometry = 0, exact_geometry = 0;
  t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto t = std::chrono::steady_clock::now();
    const Irradiance e = irradiance(vc, pts[i].first, pts[i].second);
    t_label[static_cast<int>(labels[i])] += bench::seconds_since(t);
    ++n_label[static_cast<int>(labels[i])];
    for (const auto& li : e.lights) {
      mpfi_geometry += li.mpfi_geometry;
      exact_geometry += li.exact_geometry;
    }
  }
  const double t_irradiance = bench::seconds_since(t0);
  const double np = static_cast<double>(pts.size());
  const auto per = [&](int l) { return n_label[l] ? 1e6 * t_label[l] / n_label[l] : 0.0; };
  if (args.header)
    std::cout << "machine,cores,build,commit,family,k,p,seed,window,pixels,threads,classify_s,irradiance_s,"
                 "us_per_pixel_classify,us_per_pixel_irradiance,us_umbra,us_penumbra,us_full,umbra,penumbra,full,"
                 "mpfi_geometry,exact_geometry\n";
  std::printf("%s,%u,%s,%s,%s,%d,%d,%llu,%s,%zu,1,%.3f,%.3f,%.2f,%.2f,%.2f,%.2f,%.2f,%ld,%ld,%ld,%ld,%ld\n",
              bench::cpu_model().c_str(), std::thread::hardware_concurrency(), bench::build_type(), args.commit.c_str(),
              args.family.c_str(), args.g.k, args.g.p, static_cast<unsigned long long>(args.g.seed), window.c_str(),
              pts.size(), t_classify, t_irradiance, 1e6 * t_classify / np, 1e6 * t_irradiance / np, per(0), per(1),
              per(2), n_label[0], n_label[1], n_label[2] + n_label[3], mpfi_geometry, exact_geometry);
  return 0;
}
