// Benchmark of the classical skeleton's face-node count (src/skeleton_classical.cpp, the part of
// `penumbra skeleton --classical` that is not the topological skeleton) on a generated scene.
// One CSV line per run: machine, build, commit, scene, seconds per phase of the count, peak
// memory, the counts. The face nodes do not depend on the topological skeleton (its VV, VEE,
// EEEE counts are only copied), so it is not computed here.
// Built against a commit whose classical_counts has no phase timings (the before/after pairs of
// docs/benchmarks.md), -DPENUMBRA_CLASSICAL_NO_PHASES leaves the phase columns empty.
#include "bench_common.h"
#include "penumbra/generate.h"
#include "penumbra/io.h"
#include "penumbra/skeleton.h"
#include "skeleton_builder.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <thread>

using namespace penumbra;

int main(int argc, char** argv) {
  bench::Common_args args;
  args.g.k = 30;
  args.g.p = 128;
  args.g.seed = 1;
  std::string scene_file;
  if (!bench::parse_args(argc, argv, "classical_bench", false,
                         "[--family cube|slices|cone|boxes|city] [--k K] [--p P] [--seed S] [--threads T] [--scene FILE] [--no-header] [--commit ID]", args,
                         [&](const std::string& a, const std::function<std::string()>& next) {
                           if (a == "--scene") scene_file = next();
                           else return false;
                           return true;
                         }))
    return 2;
  const Generator_options& g = args.g;
  const auto t0 = std::chrono::steady_clock::now();
  const Scene scene = scene_file.empty() ? generate_scene(g) : read_scene(scene_file);
  const double t_generate = bench::seconds_since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  const auto geo = detail::object_geometry(scene);
  const auto spheres = detail::bounding_spheres(geo);
  const double t_geometry = bench::seconds_since(t1);
  const int threads = args.threads > 0 ? args.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const Skeleton none;
  const char* phase_names[] = {"sides", "fve+fee", "ff"};
  double ph[3] = {-1, -1, -1};
  const auto t2 = std::chrono::steady_clock::now();
#ifdef PENUMBRA_CLASSICAL_NO_PHASES
  const Classical_counts c = detail::classical_counts(scene, geo, spheres, none, threads);
#else
  std::vector<std::pair<std::string, double>> phases;
  const Classical_counts c = detail::classical_counts(scene, geo, spheres, none, threads, &phases);
  for (const auto& [name, secs] : phases)
    for (int i = 0; i < 3; ++i)
      if (name == phase_names[i]) ph[i] = (ph[i] < 0 ? 0 : ph[i]) + secs;
#endif
  const double t_classical = bench::seconds_since(t2);
  if (args.header)
    std::cout << "machine,cores,build,commit,family,k,p,seed,scene,threads,generate_s,geometry_s,sides_s,fve_fee_s,"
                 "ff_s,classical_s,peak_mb,fve,fee,ff,non_generic\n";
  std::string cols;
  for (double x : ph) {
    char buf[32];
    if (x < 0) buf[0] = 0;
    else std::snprintf(buf, sizeof buf, "%.3f", x);
    cols += std::string(buf) + ",";
  }
  std::printf("%s,%u,%s,%s,%s,%d,%d,%llu,%s,%d,%.3f,%.3f,%s%.3f,%.0f,%zu,%zu,%zu,%zu\n", bench::cpu_model().c_str(),
              std::thread::hardware_concurrency(), bench::build_type(), args.commit.c_str(),
              scene_file.empty() ? args.family.c_str() : "file", g.k, g.p, static_cast<unsigned long long>(g.seed),
              scene_file.empty() ? "" : scene_file.c_str(), threads, t_generate, t_geometry, cols.c_str(), t_classical,
              bench::peak_memory_mb(), c.fve, c.fee, c.ff, c.degenerate);
  return 0;
}
