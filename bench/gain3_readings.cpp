// gain3 (b) under several readings of the paper (issue 17, item 3): measurements only, nothing
// here changes an output. For one generated scene and each light, arrangement (b) (type 2 traces
// with the light last, docs/shadows.md) is built as `penumbra shadows` builds it, and
//   ours       e = its edges after the trim by the light's vertices, f = the edges the exact
//              filter keeps (full / not full differ on the two sides): shadows_bench's gain3_b;
//   untrimmed  the same, of the arrangement of every (b) trace before the trim;
//   local      the paper's step 3 removes arcs "at each curve crossing"; the loop test (one view
//              per closed loop) is not part of it. An edge the exact filter removes can only go
//              in step 3 if one of its ends is a crossing (a vertex where 3 or more edges of (b)
//              meet); the other removed edges need the loop test. f_local = kept + removed edges
//              with no crossing end: an upper bound of the local filter's gain3 (a removed
//              edge at a crossing may still lie on the lit side of the curves crossing there);
//   vef        the complexity read as vertices + edges + faces of the arrangement (the window's
//              sides included) before and after the filter.
// Also the removed edges split by why they go: both sides not full (inside the penumbra or umbra
// cast by other objects) or both sides full.
// One CSV line per run. Vertices are grouped by their double coordinates (the polylines' ends,
// rounded to 1e-9 of the window's diagonal): a count for measurements, not an exact one.
#include "bench_common.h"
#include "penumbra/arrangements.h"
#include "penumbra/generate.h"
#include "penumbra/shadows.h"
#include "penumbra/skeleton.h"
#include "penumbra/traces.h"
#include "penumbra/view.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <string>
#include <utility>

using namespace penumbra;

namespace {

struct Reading {
  std::size_t traces = 0, edges = 0, kept = 0, removed_penumbra = 0, removed_full = 0, removed_at_crossing = 0;
  std::size_t vef_before = 0, vef_after = 0;
  std::size_t removed_full_infinite = 0;  // removed "full | full" edges of traces through infinity (W may vanish in (t0, t1))
  double len_all = 0, len_full = 0;  // polyline lengths (all edges; the removed "full | full" ones), in window diagonals
};

Reading measure(const View_classifier& vc, int li, const Window& w, const std::vector<Trace>& traces) {
  Reading r;
  r.traces = traces.size();
  Plane_arrangement arr(w);
  arr.insert_traces(traces);
  const Arrangement_stats before = arr.stats();
  r.vef_before = before.vertices + before.edges + before.faces;
  const int kFull = static_cast<int>(Label::full), kNot = static_cast<int>(Label::penumbra);
  arr.label_faces([&](const Rational& x, const Rational& y) { return vc.classify_light(li, x, y) == Label::full ? kFull : kNot; });
  const double diag = std::hypot(CGAL::to_double(w.x1 - w.x0), CGAL::to_double(w.y1 - w.y0));
  const double q = diag * 1e-9;
  const std::vector<Boundary_edge> es = arr.edges(diag / 2000, false);
  r.edges = es.size();
  std::map<std::pair<long long, long long>, int> degree;
  const auto key = [&](const std::array<double, 2>& p) {
    return std::make_pair(std::llround(p[0] / q), std::llround(p[1] / q));
  };
  for (const Boundary_edge& e : es)
    if (!e.polyline.empty()) {
      ++degree[key(e.polyline.front())];
      ++degree[key(e.polyline.back())];
    }
  const auto length = [&](const Polyline_2& pl) {
    double l = 0;
    for (std::size_t i = 1; i < pl.size(); ++i) l += std::hypot(pl[i][0] - pl[i - 1][0], pl[i][1] - pl[i - 1][1]);
    return l / diag;
  };
  for (const Boundary_edge& e : es) {
    r.len_all += length(e.polyline);
    if (e.label_left == e.label_right && e.label_left == kFull) {
      r.len_full += length(e.polyline);
      const int ti = arr.curves().at(e.curve).trace;
      if (ti >= 0 && may_have_root_in(traces[ti].W, traces[ti].t0, traces[ti].t1)) ++r.removed_full_infinite;
    }
    if (e.label_left != e.label_right) {
      ++r.kept;
      continue;
    }
    (e.label_left == kFull ? r.removed_full : r.removed_penumbra) += 1;
    if (!e.polyline.empty() && (degree[key(e.polyline.front())] >= 3 || degree[key(e.polyline.back())] >= 3))
      ++r.removed_at_crossing;
  }
  arr.remove_unlabelled_edges();
  const Arrangement_stats after = arr.stats();
  r.vef_after = after.vertices + after.edges + after.faces;
  return r;
}

double gain(std::size_t e, std::size_t f) { return e ? double(e - f) / double(e) : 0.0; }

}  // namespace

int main(int argc, char** argv) {
  bench::Common_args args;
  args.g.k = 10;
  args.g.p = 8;
  if (!bench::parse_args(argc, argv, "gain3_readings", true,
                         "[--family cube|slices|cone|boxes|city] [--k K] [--p P] [--seed S] [--lights L] [--threads T] [--no-header] [--commit ID]",
                         args, [](const std::string&, const std::function<std::string()>&) { return false; }))
    return 2;
  const Scene scene = generate_scene(args.g);
  Skeleton_options so;
  so.threads = args.threads;
  so.scope = Skeleton_scope::shadows;
  const Skeleton sk = compute_skeleton(scene, so);
  const View_classifier vc(scene);
  const Window w = default_window(vc);
  const std::vector<Trace> all = traces_on_plane(scene, sk, -1);
  if (args.header)
    std::cout << "machine,build,commit,family,k,p,seed,lights,light,traces_b,traces_b_trimmed,edges,kept,removed_not_full,"
                 "removed_full,removed_at_crossing,gain3_b,edges_untrimmed,kept_untrimmed,gain3_b_untrimmed,gain3_b_local_max,"
                 "vef_before,vef_after,gain3_b_vef,untrimmed_removed_not_full,untrimmed_removed_at_crossing,"
                 "mean_edge_length,mean_removed_full_length,removed_full_through_infinity\n";
  const int nl = static_cast<int>(scene.light_indices().size());
  for (int li = 0; li < nl; ++li) {
    std::vector<Trace> b;
    for (const Trace& t : all)
      if (t.light_rank == li && t.arrangement == Trace_arrangement::b) b.push_back(t);
    const std::vector<Trace> trimmed = trim_by_light_vertices(scene, b);
    const Reading ours = measure(vc, li, w, trimmed);
    const Reading untrimmed = measure(vc, li, w, b);
    const std::size_t f_local = ours.kept + (ours.edges - ours.kept - ours.removed_at_crossing);
    std::printf("%s,%s,%s,%s,%d,%d,%llu,%d,%s,%zu,%zu,%zu,%zu,%zu,%zu,%zu,%.4f,%zu,%zu,%.4f,%.4f,%zu,%zu,%.4f,%zu,%zu,%.6f,%.6f,%zu\n",
                bench::cpu_model().c_str(), bench::build_type(), args.commit.c_str(), args.family.c_str(), args.g.k, args.g.p,
                static_cast<unsigned long long>(args.g.seed), args.g.lights, scene.objects[scene.light_indices()[li]].name.c_str(),
                b.size(), trimmed.size(), ours.edges, ours.kept, ours.removed_penumbra, ours.removed_full, ours.removed_at_crossing,
                gain(ours.edges, ours.kept), untrimmed.edges, untrimmed.kept, gain(untrimmed.edges, untrimmed.kept),
                gain(ours.edges, f_local), ours.vef_before, ours.vef_after, gain(ours.vef_before, ours.vef_after),
                untrimmed.removed_penumbra, untrimmed.removed_at_crossing, ours.edges ? ours.len_all / ours.edges : 0.0,
                ours.removed_full ? ours.len_full / ours.removed_full : 0.0, ours.removed_full_infinite);
  }
  return 0;
}
