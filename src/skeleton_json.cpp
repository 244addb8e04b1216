// skeleton_json.cpp -- the skeleton as text: feature names, node and arc descriptors (canonical
// text, equal for equal combinatorial objects), the canonical order of nodes and arcs, and the
// JSON of docs/skeleton.md.
#include "penumbra/skeleton.h"

#include "json_tree.h"
#include "skeleton_builder.h"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <tuple>

namespace penumbra {

namespace detail {

std::string feature_text(const Scene& s, const Feature& f) {
  const Polytope& P = s.objects[f.object].shape;
  std::ostringstream os;
  os << s.objects[f.object].name << ".";
  if (f.is_vertex) {
    os << "v" << f.index;
  } else {
    const Edge& e = P.edges[f.index];
    os << "e" << std::min(e.v0, e.v1) << "-" << std::max(e.v0, e.v1);
  }
  return os.str();
}
Skeleton canonical(const Scene& scene, Skeleton sk, bool drop_isolated) {
  std::vector<int> degree(sk.nodes.size(), 0);
  for (const auto& a : sk.arcs)
    for (int e : a.ends)
      if (e >= 0) ++degree[e];
  std::vector<std::pair<std::string, int>> nd;
  std::size_t vv_lines = 0;
  for (int i = 0; i < static_cast<int>(sk.nodes.size()); ++i) {
    if (sk.nodes[i].kind == Node_kind::vv) ++vv_lines;
    if (!drop_isolated || degree[i] > 0 || sk.nodes[i].kind != Node_kind::vv)
      nd.push_back({node_descriptor(scene, sk.nodes[i]), i});
  }
  std::sort(nd.begin(), nd.end());
  std::vector<int> renum(sk.nodes.size(), -1);
  Skeleton out;
  for (int i = 0; i < static_cast<int>(nd.size()); ++i) {
    renum[nd[i].second] = i;
    out.nodes.push_back(std::move(sk.nodes[nd[i].second]));
  }
  for (auto& a : sk.arcs)
    for (int& e : a.ends)
      if (e >= 0) e = renum[e];
  // Arc descriptors name their end nodes: read them through the renumbered nodes.
  std::vector<std::pair<std::string, int>> ad;
  out.arcs.reserve(sk.arcs.size());
  for (int i = 0; i < static_cast<int>(sk.arcs.size()); ++i) ad.push_back({arc_descriptor(scene, out, sk.arcs[i]), i});
  std::sort(ad.begin(), ad.end());
  for (auto& [d, i] : ad) out.arcs.push_back(std::move(sk.arcs[i]));
  out.vv_lines = drop_isolated ? vv_lines : sk.vv_lines;
  out.degeneracies = std::move(sk.degeneracies);
  std::sort(out.degeneracies.begin(), out.degeneracies.end(),
            [](const Degeneracy& x, const Degeneracy& y) { return std::tie(x.kind, x.description) < std::tie(y.kind, y.description); });
  out.degeneracies.erase(std::unique(out.degeneracies.begin(), out.degeneracies.end(),
                                     [](const Degeneracy& x, const Degeneracy& y) { return x.kind == y.kind && x.description == y.description; }),
                         out.degeneracies.end());
  // Candidates: one per (objects, plane), the smallest features first (whatever the order in
  // which the configurations were visited).
  out.candidates = std::move(sk.candidates);
  const auto key = [](const Candidate_curve& c) { return std::tie(c.objects, c.plane, c.kind); };
  std::sort(out.candidates.begin(), out.candidates.end(), [&](const Candidate_curve& x, const Candidate_curve& y) {
    return key(x) < key(y) || (key(x) == key(y) && x.features < y.features);
  });
  out.candidates.erase(std::unique(out.candidates.begin(), out.candidates.end(),
                                   [&](const Candidate_curve& x, const Candidate_curve& y) { return key(x) == key(y); }),
                       out.candidates.end());
  return out;
}

}  // namespace detail

using detail::feature_text;

std::string node_descriptor(const Scene& s, const Skeleton_node& n) {
  std::string t = node_kind_name(n.kind);
  for (const auto& f : n.features) t += " " + feature_text(s, f);
  if (n.kind == Node_kind::eeee) t += " #" + std::to_string(n.root);
  return t;
}

std::string arc_descriptor(const Scene& s, const Skeleton& sk, const Skeleton_arc& a) {
  std::string t = arc_kind_name(a.kind);
  if (a.kind == Arc_kind::ev) {
    for (const auto& f : a.features) t += " " + feature_text(s, f);
  } else {
    // Every edge of each object's chain, sorted: independent of where the arc was sampled.
    std::vector<Feature> all;
    for (std::size_t i = 0; i < a.chains.size(); ++i)
      for (int e : a.chains[i]) all.push_back({a.features[i].object, false, e});
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    for (const auto& f : all) t += " " + feature_text(s, f);
  }
  std::vector<std::string> ends;
  for (int e : a.ends) ends.push_back(e < 0 ? std::string("-") : node_descriptor(s, sk.nodes[e]));
  std::sort(ends.begin(), ends.end());
  t += " [" + ends[0] + " | " + ends[1] + "]";
  return t;
}
namespace {
std::string q(const Rational& r) { return "\"" + to_string(r) + "\""; }
std::string qv(const Point_3& p) { return "[" + q(p.x()) + ", " + q(p.y()) + ", " + q(p.z()) + "]"; }
std::string qv(const Vector_3& p) { return "[" + q(p.x()) + ", " + q(p.y()) + ", " + q(p.z()) + "]"; }
std::string dv(const std::array<double, 3>& a) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "[%.17g, %.17g, %.17g]", a[0], a[1], a[2]);
  return buf;
}
std::string json_text(const std::string& s) { return detail::json_string(s); }
std::string features_json(const Scene& s, const std::vector<Feature>& fs) {
  std::string o = "[";
  for (std::size_t i = 0; i < fs.size(); ++i) o += (i ? ", " : "") + json_text(feature_text(s, fs[i]));
  return o + "]";
}
}  // namespace

std::string skeleton_to_json(const Scene& scene, const Skeleton& sk, bool stats_only) {
  std::ostringstream os;
  const Skeleton_stats st = sk.stats();
  os << "{\n  \"scene\": " << json_text(scene.source) << ",\n  \"stats\": {\"nodes\": " << sk.nodes.size()
     << ", \"vv\": " << st.vv << ", \"vee\": " << st.vee << ", \"eeee\": " << st.eeee << ", \"arcs\": " << sk.arcs.size()
     << ", \"ev\": " << st.ev << ", \"eee\": " << st.eee << ", \"relevant_a\": " << st.relevant_a
     << ", \"relevant_b\": " << st.relevant_b << ", \"no_trace\": " << st.no_trace << ", \"germs\": {";
  for (int g = 0; g < 8; ++g) os << (g ? ", " : "") << "\"" << germ_name(static_cast<Germ>(g)) << "\": " << st.germ[g];
  os << "}, \"types\": {";
  for (int t = 1; t <= 4; ++t) os << (t > 1 ? ", " : "") << "\"" << t << "\": " << st.type[t];
  os << "}, \"vv_lines\": " << sk.vv_lines;
  if (sk.classical.computed) {
    const Classical_counts& c = sk.classical;
    os << ", \"classical\": {\"nodes\": " << c.total() << ", \"vv\": " << c.vv << ", \"vee\": " << c.vee
       << ", \"eeee\": " << c.eeee << ", \"fve\": " << c.fve << ", \"fee\": " << c.fee << ", \"ff\": " << c.ff
       << ", \"non_generic\": " << c.degenerate << "}";
  }
  os << "}";
  if (stats_only) os << ",\n  \"stats_only\": true";
  if (!stats_only) {
  os << ",\n  \"nodes\": [";
  for (std::size_t i = 0; i < sk.nodes.size(); ++i) {
    const Skeleton_node& n = sk.nodes[i];
    os << (i ? ",\n" : "\n") << "    {\"kind\": \"" << node_kind_name(n.kind) << "\", \"features\": " << features_json(scene, n.features)
       << ", \"order\": " << features_json(scene, n.order) << ", ";
    if (n.kind == Node_kind::eeee) {
      os << "\"root\": " << n.root << ", \"line\": {\"disc\": " << q(n.disc) << ", \"point\": [";
      for (int k = 0; k < 3; ++k) os << (k ? ", " : "") << "[" << q(n.point_a[k]) << ", " << q(n.point_b[k]) << "]";
      os << "], \"direction\": [";
      for (int k = 0; k < 3; ++k) os << (k ? ", " : "") << "[" << q(n.dir_a[k]) << ", " << q(n.dir_b[k]) << "]";
      os << "]}";
    } else {
      os << "\"line\": {\"point\": " << qv(n.line.point) << ", \"direction\": " << qv(n.line.direction) << "}";
    }
    os << ", \"approx\": {\"point\": " << dv(n.approx_point) << ", \"direction\": " << dv(n.approx_direction) << "}}";
  }
  os << "\n  ],\n  \"arcs\": [";
  for (std::size_t i = 0; i < sk.arcs.size(); ++i) {
    const Skeleton_arc& a = sk.arcs[i];
    os << (i ? ",\n" : "\n") << "    {\"kind\": \"" << arc_kind_name(a.kind) << "\", \"features\": " << features_json(scene, a.features);
    if (a.kind == Arc_kind::eee) {
      os << ", \"chains\": [";
      for (std::size_t c = 0; c < a.chains.size(); ++c) {
        std::vector<Feature> ch;
        for (int e : a.chains[c]) ch.push_back({a.features[c].object, false, e});
        os << (c ? ", " : "") << features_json(scene, ch);
      }
      os << "], \"pieces\": [";
      auto qj = [&](const Quadratic_number& x) {
        return "[" + q(x.a) + ", " + q(x.b) + ", " + q(x.d) + "]";
      };
      for (std::size_t k = 0; k < a.pieces.size(); ++k) {
        std::vector<Feature> ed(a.pieces[k].edges.begin(), a.pieces[k].edges.end());
        os << (k ? ", " : "") << "{\"edges\": " << features_json(scene, ed) << ", \"t\": [" << qj(a.pieces[k].t_from)
           << ", " << qj(a.pieces[k].t_to) << "]}";
      }
      os << "]";
    } else {
      os << ", \"tau\": [" << q(a.tau[0]) << ", " << q(a.tau[1]) << "]";
    }
    os << ", \"ends\": [" << a.ends[0] << ", " << a.ends[1] << "], \"sample\": {\"point\": " << qv(a.sample.point)
       << ", \"direction\": " << qv(a.sample.direction) << ", \"order\": " << features_json(scene, a.sample_order)
       << ", \"approx_point\": " << dv(detail::to_doubles(a.sample.point)) << ", \"approx_direction\": " << dv(detail::to_doubles(a.sample.direction)) << "}";
    if (a.germ_known)
      os << ", \"germ\": [\"" << germ_name(a.germ[0]) << "\", \"" << germ_name(a.germ[1]) << "\"]";
    os << ", \"up\": " << a.up;
    if (a.germ_known && a.up >= 0) os << ", \"type_up\": " << germ_type(a.germ[a.up]);
    os << ", \"tangent_to_light\": " << (a.tangent_to_light ? "true" : "false") << ", \"light_last\": "
       << (a.light_last ? "true" : "false") << ", \"ends_on_light\": " << (a.ends_on_light ? "true" : "false")
       << ", \"relevant_a\": " << (a.relevant_a ? "true" : "false") << ", \"relevant_b\": " << (a.relevant_b ? "true" : "false")
       << "}";
  }
  os << "\n  ]";
  }
  os << ",\n  \"degeneracies\": [";
  for (std::size_t i = 0; i < sk.degeneracies.size(); ++i)
    os << (i ? ",\n" : "\n") << "    {\"kind\": " << json_text(sk.degeneracies[i].kind)
       << ", \"description\": " << json_text(sk.degeneracies[i].description) << "}";
  os << "\n  ]";
  // Only degenerate scenes have candidates: the key is left out otherwise.
  if (!stats_only && !sk.candidates.empty()) {
    os << ",\n  \"candidates\": [";
    for (std::size_t i = 0; i < sk.candidates.size(); ++i) {
      const Candidate_curve& c = sk.candidates[i];
      os << (i ? ",\n" : "\n") << "    {\"kind\": " << json_text(c.kind) << ", \"features\": " << features_json(scene, c.features)
         << ", \"plane\": [" << q(c.plane[0]) << ", " << q(c.plane[1]) << ", " << q(c.plane[2]) << ", " << q(c.plane[3])
         << "], \"point\": [" << q(c.point[0]) << ", " << q(c.point[1]) << "], \"direction\": [" << q(c.direction[0]) << ", "
         << q(c.direction[1]) << "]";
      if (c.unbounded) os << ", \"unbounded\": true";
      else os << ", \"s\": [" << q(c.s0) << ", " << q(c.s1) << "]";
      os << ", \"lights\": [";
      for (std::size_t l = 0; l < c.light_objects.size(); ++l) os << (l ? ", " : "") << json_text(scene.objects[c.light_objects[l]].name);
      os << "]}";
    }
    os << "\n  ]";
  }
  os << "\n}\n";
  return os.str();
}

}  // namespace penumbra
