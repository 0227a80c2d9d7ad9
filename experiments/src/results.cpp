#include "epobvh/experiments/results.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "epobvh/core/error.h"

namespace epobvh {

const std::vector<std::string>& result_columns() {
  static const std::vector<std::string> c = [] {
    std::vector<std::string> v = {"scene", "scene_spec", "triangles", "builder", "tree"};
    for (const BuildOption* row : recorded_options()) v.emplace_back(row->key);
    v.insert(v.end(), {"nodes",
                       "leaves",
                       "refs",
                       "max_depth",
                       "mean_leaf_depth",
                       "sah",
                       "epo",
                       "rays",
                       "ray_count",
                       "ray_seed",
                       "nodes_per_ray",
                       "tris_per_ray",
                       "leaves_per_ray",
                       "m_mean",
                       "m_stddev",
                       "lcv",
                       "hit_rate",
                       "leaves_per_hit_ray",
                       "leaves_per_miss_ray",
                       "tris_per_hit_ray",
                       "tris_per_miss_ray",
                       "m_oracle",
                       "epo_sampled",
                       "embree_agreement",
                       "build_s",
                       "epo_s",
                       "trace_s",
                       "time_per_ray_1t_s",
                       "time_per_ray_s"});
    return v;
  }();
  return c;
}

nlohmann::ordered_json finite_or_null(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json();
}

bool is_timing_column(const std::string& column) {
  return column.size() > 2 && column.compare(column.size() - 2, 2, "_s") == 0;
}

nlohmann::ordered_json result_rows(const SceneEntry& scene, const Scene& loaded,
                                   const TreeSpec& tree, double build_seconds,
                                   const TreeMeasurement& m) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  const BuildOptions o = resolved(tree.options);
  for (const RaySetMeasurement& r : m.rays) {
    nlohmann::ordered_json row;
    row["scene"] = scene.name;
    row["scene_spec"] = scene.spec;
    row["triangles"] = loaded.triangles.size();
    row["builder"] = tree.builder;
    row["tree"] = tree.label;
    for (const BuildOption* option : recorded_options())
      row[std::string(option->key)] =
          std::visit([](const auto& v) { return nlohmann::ordered_json(v); }, option->get(o));
    row["nodes"] = m.stats.nodes;
    row["leaves"] = m.stats.leaves;
    row["refs"] = m.stats.refs;
    row["max_depth"] = m.stats.max_depth;
    row["mean_leaf_depth"] = m.stats.mean_leaf_depth;
    row["sah"] = m.stats.sah;
    row["epo"] = m.epo;
    row["rays"] = r.set.type;
    row["ray_count"] = r.set.count;
    row["ray_seed"] = r.set.seed;
    row["nodes_per_ray"] = r.nodes_per_ray;
    row["tris_per_ray"] = r.tris_per_ray;
    row["leaves_per_ray"] = r.leaves_per_ray;
    row["m_mean"] = r.m_mean;
    row["m_stddev"] = r.m_stddev;
    row["lcv"] = r.lcv;
    row["hit_rate"] = r.hit_rate;
    row["leaves_per_hit_ray"] = finite_or_null(r.leaves_per_hit_ray);
    row["leaves_per_miss_ray"] = finite_or_null(r.leaves_per_miss_ray);
    row["tris_per_hit_ray"] = finite_or_null(r.tris_per_hit_ray);
    row["tris_per_miss_ray"] = finite_or_null(r.tris_per_miss_ray);
    row["m_oracle"] = r.m_oracle;
    row["epo_sampled"] = finite_or_null(r.epo_sampled);
    row["embree_agreement"] = r.embree_agreement;
    row["build_s"] = build_seconds;
    row["epo_s"] = m.epo_seconds;
    row["trace_s"] = r.trace_seconds;
    row["time_per_ray_1t_s"] = finite_or_null(r.time_per_ray_1t);
    row["time_per_ray_s"] = finite_or_null(r.time_per_ray);
    rows.push_back(std::move(row));
  }
  return rows;
}

namespace {

// A CSV field: numbers in the shortest form that reads back to the same double, strings quoted
// when they hold a separator, a quote or a line break.
std::string csv_field(const nlohmann::ordered_json& v) {
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
    std::string q = "\"";
    for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return q + "\"";
  }
  if (v.is_number_float()) return fmt::format("{}", v.get<double>());
  if (v.is_null()) return "";
  return v.dump();
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = fmt::format("{}.tmp.{}", path, ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw InputError(fmt::format("{}: cannot write", tmp));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError(fmt::format("{}: cannot rename into place: {}", path, ec.message()));
}

void write_csv(const std::string& path, const std::vector<std::string>& columns,
               const nlohmann::ordered_json& rows) {
  std::string text;
  auto line = [&](auto field) {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (i) text += ',';
      text += field(columns[i]);
    }
    text += '\n';
  };
  line([](const std::string& c) { return c; });
  for (const auto& row : rows)
    line([&](const std::string& c) { return row.contains(c) ? csv_field(row[c]) : ""; });
  write_file_atomically(path, text);
}

void write_results_csv(const std::string& path, const nlohmann::ordered_json& rows) {
  write_csv(path, result_columns(), rows);
}

void write_results_json(const std::string& path, const nlohmann::ordered_json& rows) {
  write_file_atomically(path, rows.dump(1) + "\n");
}

}  // namespace epobvh
