#include "json.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>

#include "epobvh/builder/option_table.h"
#include "epobvh/core/error.h"

namespace epobvh {

// The JSON keys of a tree's statistics are its fields' names.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SahDepth, inner, leaves)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(TreeStats, sah, nodes, inner, leaves, refs, max_depth,
                                   mean_leaf_depth, leaf_sizes, sah_by_depth)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(WideTreeStats, sah, nodes, leaves, refs, mean_children,
                                   max_depth, mean_leaf_depth, leaf_sizes)

}  // namespace epobvh

namespace epobvh::cli {

namespace {
nlohmann::json to_json(const Vec3f& v) { return {v.x, v.y, v.z}; }
}  // namespace

nlohmann::json to_json(const Scene& scene, const SceneSummary& s) {
  return {{"spec", scene.name},
          {"triangles", s.triangles},
          {"triangles_read", scene.report.triangles_read},
          {"zero_area_read", scene.report.zero_area},
          {"non_finite_read", scene.report.non_finite},
          {"dropped", scene.report.dropped},
          {"zero_area_kept", s.zero_area},
          {"bounds", {{"lo", to_json(s.bounds.lo)}, {"hi", to_json(s.bounds.hi)}}},
          {"surface_area", s.surface_area}};
}

nlohmann::json to_json(const BuildOptions& options) {
  const BuildOptions o = resolved(options);
  nlohmann::json j = nlohmann::json::object();
  for (const BuildOption& row : build_options())
    j[std::string(row.key)] =
        std::visit([](const auto& v) { return nlohmann::json(v); }, row.get(o));
  return j;
}

nlohmann::json to_json(const TreeStats& st) { return nlohmann::json(st); }

nlohmann::json to_json(const WideTreeStats& st, std::uint32_t width) {
  nlohmann::json j(st);
  j["width"] = width;
  return j;
}

nlohmann::json to_json(const WideEpoResult& e) {
  return {
      {"epo", e.epo}, {"inner", e.inner}, {"leaves", e.leaves}, {"surface_area", e.surface_area}};
}

nlohmann::json to_json(const MetricsReport& r) {
  nlohmann::json j = to_json(r.stats);
  j["epo"] = to_json(r.epo);
  j["alpha"] = r.alpha;
  j["predictor"] = r.predictor;
  j["sah_seconds"] = r.sah_seconds;
  j["epo_seconds"] = r.epo_seconds;
  return j;
}

nlohmann::json to_json(const EpoResult& e) {
  nlohmann::json depth = nlohmann::json::array();
  for (const EpoDepth& d : e.by_depth) depth.push_back({{"inner", d.inner}, {"leaves", d.leaves}});
  nlohmann::json worst = nlohmann::json::array();
  for (const EpoNode& n : e.worst) {
    nlohmann::json tris = nlohmann::json::array();
    for (const EpoOverlap& o : n.triangles)
      tris.push_back({{"triangle", o.triangle}, {"area", o.area}});
    worst.push_back({{"node", n.node},
                     {"depth", n.depth},
                     {"leaf", n.leaf},
                     {"bounds", {{"lo", to_json(n.bounds.lo)}, {"hi", to_json(n.bounds.hi)}}},
                     {"c_n", n.c_n},
                     {"area", n.area},
                     {"contribution", n.contribution},
                     {"overlapping", n.overlapping},
                     {"triangles", tris}});
  }
  return {{"epo", e.epo},       {"inner", e.inner},
          {"leaves", e.leaves}, {"surface_area", e.surface_area},
          {"by_depth", depth},  {"worst", worst}};
}

nlohmann::json to_json(const RayTypeStats& s) {
  // NaN (not checked) is written as null.
  auto num = [](double x) { return std::isnan(x) ? nlohmann::json() : nlohmann::json(x); };
  return {{"kind", to_string(s.kind)},
          {"rays", s.rays},
          {"hits", s.hits},
          {"m_mean", s.mean_cost},
          {"m_stddev", s.stddev_cost},
          {"m_p50", s.p50_cost},
          {"m_p90", s.p90_cost},
          {"m_p99", s.p99_cost},
          {"inner_per_ray", s.mean_inner},
          {"leaves_per_ray", s.mean_leaves},
          {"tris_per_ray", s.mean_tris},
          {"lcv", s.lcv},
          {"embree_agreement", num(s.embree_agreement)},
          {"embree_agreement_strict", num(s.embree_agreement_strict)},
          {"trace_seconds", s.trace_seconds},
          {"mrays_per_second", s.mrays_per_second},
          {"embree_seconds", s.embree_seconds},
          {"embree_mrays_per_second", s.embree_mrays_per_second},
          {"timed", s.timed_repeats == 0 ? nlohmann::json()
                                         : nlohmann::json{{"repeats", s.timed_repeats},
                                                          {"threads", s.timed_threads},
                                                          {"ns_per_ray_1t", s.timed_ns_per_ray_1t},
                                                          {"ns_per_ray", s.timed_ns_per_ray}}}};
}

nlohmann::json to_json(const std::vector<RayTypeStats>& sets) {
  nlohmann::json j = nlohmann::json::array();
  for (const RayTypeStats& s : sets) j.push_back(to_json(s));
  return j;
}

void write_json(const std::string& path, const nlohmann::json& j) {
  std::ofstream out(path);
  out << j.dump(2) << '\n';
  if (!out) throw InputError(fmt::format("{}: cannot write", path));
}

}  // namespace epobvh::cli
