// Benchmark of the exact point classifier on a generated scene.
// Prints a header and one CSV line per run: the machine, the build, the scene and the time of
// each phase (generate, precompute, classify). Plots and tables are made from this CSV elsewhere.
// --method classifier (default) runs View_classifier::classify on the threads as before;
// --method map|auto runs classify_many (locate.h): classify_s is then its whole time and the
// last columns give its phases (map build, grid index, location in cells, exact location of the
// points outside free cells, classifier calls) and the counts: points in free cells (located),
// points outside them (fallbacks), (point, light) pairs the classifier answered (on_boundaries).
#include "bench_common.h"
#include "penumbra/generate.h"
#include "penumbra/locate.h"
#include "penumbra/view.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <thread>
#include <vector>

using namespace penumbra;

int main(int argc, char** argv) {
  bench::Common_args args;
  args.g.k = 30;
  args.g.p = 32;
  long points = 1000000;
  std::string method = "classifier";
  if (!bench::parse_args(argc, argv, "classify_bench", false, "[--family cube|slices|cone|boxes|city] [--k K] [--p P] [--seed S] [--points N] [--threads T] [--method classifier|map|auto] [--no-header] [--commit ID]", args,
                         [&](const std::string& a, const std::function<std::string()>& next) {
                           if (a == "--points") points = bench::int_option<long>("classify_bench", a, next(), 1, 100000000);
                           else if (a == "--method") {
                             method = next();
                             if (method != "classifier" && method != "map" && method != "auto") {
                               std::cerr << "classify_bench: --method: '" << method << "' is not classifier, map or auto\n";
                               std::exit(2);
                             }
                           }
                           else return false;
                           return true;
                         }))
    return 2;
  Generator_options& g = args.g;
  const int threads = args.threads;
  const bool header = args.header;
  const std::string &family = args.family, &commit = args.commit;
  auto t0 = std::chrono::steady_clock::now();
  const Generated_scene gs = generate_scene_with_centres(g);
  const double t_generate = bench::seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  const View_classifier vc(gs.scene);
  const double t_precompute = bench::seconds_since(t0);
  // Query points: uniform on a grid of step 1/1024 in the window spanned by the centres,
  // widened by half its size on each side (where the shadows fall).
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (const Point_3& c : gs.centres)
    for (int i = 0; i < 2; ++i) {
      lo[i] = std::min(lo[i], CGAL::to_double(c[i]));
      hi[i] = std::max(hi[i], CGAL::to_double(c[i]));
    }
  std::mt19937_64 rng(g.seed);
  std::vector<std::pair<Rational, Rational>> q;
  q.reserve(static_cast<std::size_t>(points));
  for (long n = 0; n < points; ++n) {
    long c[2];
    for (int i = 0; i < 2; ++i) {
      const double w = hi[i] - lo[i] + 2;
      const long a = static_cast<long>((lo[i] - w / 2) * 1024), b = static_cast<long>((hi[i] + w / 2) * 1024);
      c[i] = a + static_cast<long>(rng() % static_cast<unsigned long>(b - a + 1));
    }
    q.emplace_back(Rational(static_cast<int>(c[0]), 1024), Rational(static_cast<int>(c[1]), 1024));
  }
  std::atomic<long> next{0};
  std::atomic<long> counts[4] = {0, 0, 0, 0};
  Locate_stats st;
  t0 = std::chrono::steady_clock::now();
  if (method == "classifier") {
    auto work = [&]() {
      long local[4] = {0, 0, 0, 0};
      for (long i = next.fetch_add(1024); i < points; i = next.fetch_add(1024))
        for (long j = i; j < std::min(points, i + 1024); ++j)
          ++local[static_cast<int>(vc.classify(q[j].first, q[j].second).combined)];
      for (int i = 0; i < 4; ++i) counts[i] += local[i];
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
  } else {
    Locate_options lo;
    lo.method = parse_locate_method(method);
    lo.threads = threads;
    for (const Classification& c : classify_many(vc, q, lo, &st)) ++counts[static_cast<int>(c.combined)];
  }
  const double t_classify = bench::seconds_since(t0);
  if (header)
    std::cout << "machine,cores,build,commit,family,k,p,seed,points,threads,generate_s,precompute_s,classify_s,"
                 "us_per_point_per_thread,umbra,penumbra,full,penumbra_full,method,used,map_s,index_s,locate_s,"
                 "exact_location_s,fallback_classify_s,located,fallbacks,on_boundaries,cells,free_cells\n";
  std::printf("%s,%u,%s,%s,%s,%d,%d,%llu,%ld,%d,%.3f,%.3f,%.3f,%.2f,%ld,%ld,%ld,%ld,%s,%s,%.3f,%.3f,%.3f,%.3f,%.3f,%zu,%zu,%zu,%zu,%zu\n", bench::cpu_model().c_str(),
              std::thread::hardware_concurrency(),
              bench::build_type(),
              commit.c_str(), family.c_str(), g.k, g.p, static_cast<unsigned long long>(g.seed), points, threads,
              t_generate, t_precompute, t_classify, 1e6 * t_classify * threads / static_cast<double>(points),
              counts[0].load(), counts[1].load(), counts[2].load(), counts[3].load(), method.c_str(),
              method == "classifier" ? "classifier" : locate_method_name(st.used), st.map_s, st.index_s, st.locate_s,
              st.exact_location_s, method == "classifier" ? 0.0 : st.classify_s, st.located, st.fallbacks, st.on_boundaries,
              st.cells, st.free_cells);
  return 0;
}
