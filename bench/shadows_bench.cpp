// Benchmark of the whole pipeline on a generated scene: skeleton, then exact shadows (traces,
// arrangements (a) and (b), labelling and filter, per-light and combined maps, output), and
// optionally the reference raster of the same scene at N x N pixels for comparison.
// One CSV line per run: machine, build, commit, scene, seconds per phase, peak memory, sizes.
#include "bench_common.h"
#include "penumbra/generate.h"
#include "penumbra/pipeline.h"
#include "penumbra/raster.h"
#include "penumbra/shadows.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <thread>
#include <string>

using namespace penumbra;

int main(int argc, char** argv) {
  bench::Common_args args;
  args.g.k = 10;
  args.g.p = 16;
  int raster = 0;
  bool full_skeleton = false;
  if (!bench::parse_args(argc, argv, "shadows_bench", true, "[--family cube|slices|cone|boxes|city] [--k K] [--p P] [--seed S] [--lights L] [--threads T] [--raster N] [--full-skeleton] [--no-header] [--commit ID]", args,
                         [&](const std::string& a, const std::function<std::string()>& next) {
                           if (a == "--raster") raster = bench::int_option<int>("shadows_bench", a, next(), 0, 16384);
                           else if (a == "--full-skeleton") full_skeleton = true;
                           else return false;
                           return true;
                         }))
    return 2;
  Generator_options& g = args.g;
  const int threads = args.threads;
  const bool header = args.header;
  const std::string &family = args.family, &commit = args.commit;
  Scene scene;
  try {
    scene = generate_scene(g);
  } catch (const Error& e) {
    std::cerr << "shadows_bench: " << e.what() << "\n";
    return exit_status(e.kind());
  }
  Pipeline_options po;
  po.threads = threads;
  po.full_skeleton = full_skeleton;
  const auto t0 = std::chrono::steady_clock::now();
  Shadow_result res;
  try {
    res = shadows_of_scene(scene, po);
  } catch (const Error& e) {
    // A refusal (not supported: exit 2) or an error is a recorded outcome: one comment line on
    // stdout with the seconds until it and the peak memory, then the message on stderr.
    std::string msg = e.what();
    for (char& ch : msg)
      if (ch == '\n' || ch == ',') ch = ';';
    std::printf("# %s,%s,%s,%s,%d,%d,%llu,%d,%d,%.3f,%.0f,%s\n",
                e.kind() == Error_kind::not_supported ? "refused" : "error", bench::cpu_model().c_str(), bench::build_type(),
                family.c_str(), g.k, g.p, static_cast<unsigned long long>(g.seed), g.lights, threads,
                bench::seconds_since(t0), bench::peak_memory_mb(), msg.substr(0, 200).c_str());
    std::cerr << "shadows_bench: " << e.what() << "\n";
    return exit_status(e.kind());
  }
  const std::string json = shadows_to_json(res);
  std::map<std::string, double> ph;
  for (const auto& [name, s] : res.timings) ph[name] += s;
  // The skeleton's seconds come first in the timings (shadows_of_scene); the rest is step 2 and 3.
  const double t_skeleton = ph["skeleton"];
  const double t_shadows = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - t_skeleton;
  double t_raster = 0;
  if (raster > 0) {
    Raster_options ro;
    ro.x0 = res.window.x0;
    ro.y0 = res.window.y0;
    ro.x1 = res.window.x1;
    ro.y1 = res.window.y1;
    ro.width = ro.height = raster;
    ro.threads = threads;
    const View_classifier vc(scene);
    const auto t2 = std::chrono::steady_clock::now();
    const Raster r = rasterize(vc, ro);
    t_raster = std::chrono::duration<double>(std::chrono::steady_clock::now() - t2).count();
    (void)r;
  }
  std::size_t ta = 0, ea = 0, ka = 0, tb = 0, eb = 0, kb = 0, curves = 0;
  for (const Shadow_layer& L : res.layers) {
    if (L.light == "*") {
      curves = L.umbra_penumbra.size() + L.penumbra_full.size() + L.umbra_full.size();
      continue;
    }
    ta += L.a.traces;
    ea += L.a.edges;
    ka += L.a.kept_edges;
    tb += L.b.traces;
    eb += L.b.edges;
    kb += L.b.kept_edges;
  }
  if (header)
    std::printf(
        "machine,cores,build,commit,family,k,p,seed,lights,threads,skeleton_scope,skeleton_s,traces_s,trim_s,arrangement_a_s,filter_a_s,"
        "arrangement_b_s,filter_b_s,map_s,verify_s,combined_s,output_s,shadows_s,total_s,raster_px,raster_s,peak_mb,"
        "skeleton_arcs,traces_a,edges_a,kept_a,traces_b,edges_b,kept_b,boundary_curves,gain3_a,gain3_b\n");
  std::printf("%s,%u,%s,%s,%s,%d,%d,%llu,%d,%d,%s,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%d,%.3f,%.0f,"
              "%zu,%zu,%zu,%zu,%zu,%zu,%zu,%zu,%.4f,%.4f\n",
              bench::cpu_model().c_str(), std::thread::hardware_concurrency(), bench::build_type(), commit.c_str(),
              family.c_str(), g.k, g.p, static_cast<unsigned long long>(g.seed), g.lights, threads, full_skeleton ? "full" : "shadows", t_skeleton, ph["traces"], ph["trim"],
              ph["arrangement_a"], ph["filter_a"], ph["arrangement_b"], ph["filter_b"], ph["map"], ph["verify"],
              ph["combined"], ph["output"], t_shadows, t_skeleton + t_shadows, raster, t_raster, bench::peak_memory_mb(),
              res.skeleton_arcs, ta, ea, ka, tb, eb, kb, curves, res.gain3_a(), res.gain3_b());
  return 0;
}
