// Benchmark of the topological visibility skeleton (product algorithm) on generated scenes.
// One CSV line per run: machine, build, commit, scene, seconds per phase, peak memory, counts.
#include "bench_common.h"
#include "penumbra/generate.h"
#include "penumbra/skeleton.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <thread>

using namespace penumbra;

int main(int argc, char** argv) {
  bench::Common_args args;
  args.g.k = 10;
  args.g.p = 16;
  bool brute = false, classical = false;
  if (!bench::parse_args(argc, argv, "skeleton_bench", false, "[--family cube|slices|cone|boxes|city] [--k K] [--p P] [--seed S] [--threads T] [--brute-force] [--classical] [--no-header] [--commit ID]", args,
                         [&](const std::string& a, const std::function<std::string()>& next) {
                           (void)next;
                           if (a == "--brute-force") brute = true;
                           else if (a == "--classical") classical = true;
                           else return false;
                           return true;
                         }))
    return 2;
  Generator_options& g = args.g;
  const int threads = args.threads;
  const bool header = args.header;
  const std::string &family = args.family, &commit = args.commit;
  const auto t0 = std::chrono::steady_clock::now();
  const Scene scene = generate_scene(g);
  const double t_generate = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Skeleton_options opt;
  opt.threads = threads;
  opt.classical = classical;
  const auto t1 = std::chrono::steady_clock::now();
  const Skeleton sk = brute ? brute_force_skeleton(scene) : compute_skeleton(scene, opt);
  const double t_total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  const Skeleton_stats st = sk.stats();
  // Phases of the product algorithm, in order (the brute force reports its own names).
  double ph[5] = {0, 0, 0, 0, 0};
  for (const auto& [name, secs] : sk.timings) {
    if (name == "vv+vee nodes" || name == "vv" || name == "vee" || name == "eeee") ph[0] += secs;
    else if (name == "ev arcs" || name == "ev") ph[1] += secs;
    else if (name == "eee arcs + eeee nodes" || name == "eee") ph[2] += secs;
    else if (name == "germs") ph[3] += secs;
    else if (name == "classical") ph[4] += secs;
  }
  if (header)
    std::cout << "machine,cores,build,commit,algorithm,family,k,p,seed,threads,generate_s,nodes_s,ev_arcs_s,eee_arcs_s,"
                 "germs_s,classical_s,skeleton_s,peak_mb,nodes,vv,vee,eeee,arcs,ev,eee,relevant_a,relevant_b,degeneracies,"
                 "classical_nodes,classical_vv,fve,fee,ff,gain1,gain2\n";
  const Classical_counts& c = sk.classical;
  const double gain1 = c.computed && c.total() ? 1.0 - static_cast<double>(sk.nodes.size()) / c.total() : -1.0;
  const double gain2 = st.gain2();
  std::printf("%s,%u,%s,%s,%s,%s,%d,%d,%llu,%d,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.0f,%zu,%zu,%zu,%zu,%zu,%zu,%zu,%zu,%zu,%zu,"
              "%zu,%zu,%zu,%zu,%zu,%.4f,%.4f\n",
              bench::cpu_model().c_str(), std::thread::hardware_concurrency(), bench::build_type(), commit.c_str(),
              brute ? "brute-force" : "product", family.c_str(), g.k, g.p, static_cast<unsigned long long>(g.seed),
              threads, t_generate, ph[0], ph[1], ph[2], ph[3], ph[4], t_total, bench::peak_memory_mb(), sk.nodes.size(),
              st.vv, st.vee, st.eeee, sk.arcs.size(), st.ev, st.eee, st.relevant_a, st.relevant_b, sk.degeneracies.size(),
              c.total(), c.vv, c.fve, c.fee, c.ff, gain1, gain2);
  return 0;
}
