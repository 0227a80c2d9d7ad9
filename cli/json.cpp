#include "json.h"

#include <fmt/format.h>

#include <fstream>

#include "epobvh/core/error.h"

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

nlohmann::json to_json(const BuildOptions& o) {
  return {{"max_leaf", o.max_leaf}, {"min_leaf", o.min_leaf}, {"bins", o.bins},
          {"c_t", o.cost.c_t},      {"c_i", o.cost.c_i},      {"alpha", o.alpha},
          {"threads", o.threads},   {"seed", o.seed}};
}

nlohmann::json to_json(const TreeStats& st) {
  return {{"sah", st.sah},
          {"nodes", st.nodes},
          {"inner", st.inner},
          {"leaves", st.leaves},
          {"refs", st.refs},
          {"max_depth", st.max_depth},
          {"mean_leaf_depth", st.mean_leaf_depth},
          {"leaf_sizes", st.leaf_sizes}};
}

void write_json(const std::string& path, const nlohmann::json& j) {
  std::ofstream out(path);
  out << j.dump(2) << '\n';
  if (!out) throw InputError(fmt::format("{}: cannot write", path));
}

}  // namespace epobvh::cli
