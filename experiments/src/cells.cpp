#include "epobvh/experiments/cells.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "epobvh/core/hash.h"
#include "epobvh/experiments/results.h"

namespace epobvh {

namespace {

std::string scene_identity(const SceneEntry& s) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(s.path, ec);
  return fmt::format("name={};spec={};keep_degenerate={};bytes={};camera={}", s.name, s.spec,
                     s.load.keep_degenerate, ec ? 0 : size, s.camera);
}

bool rendered(const ExperimentConfig& c, const TreeSpec& t) {
  return std::find(c.heatmap.trees.begin(), c.heatmap.trees.end(), t.label) !=
         c.heatmap.trees.end();
}

}  // namespace

std::string cell_key(const ExperimentConfig& config, const SceneEntry& scene,
                     const TreeSpec& tree) {
  std::string rays;
  for (const RaySetEntry& r : config.rays)
    rays += fmt::format("{}:{}x{}:{}:{};", r.type, r.width, r.height, r.count, r.seed);
  const std::string heatmap =
      rendered(config, tree) ? fmt::format("{}x{}", config.heatmap.width, config.heatmap.height)
                             : "none";
  return fmt::format("format={}|scene:{}|tree:{};label={}|rays:{}|cost:ct={};ci={}|heatmap:{}",
                     cell_format_version, scene_identity(scene), tree.canonical(), tree.label, rays,
                     config.cost.c_t, config.cost.c_i, heatmap);
}

std::string cell_id(const std::string& key) {
  // The file name needs a stable spread, not cryptography; load() compares the full key.
  Fnv1a h;
  h.bytes(key.data(), key.size());
  return fmt::format("{:016x}", h.h);
}

CellStore::CellStore(std::string out_dir) : dir_(std::move(out_dir) + "/cells") {
  std::filesystem::create_directories(dir_);
}

std::string CellStore::path(const std::string& key) const {
  return dir_ + "/" + cell_id(key) + ".json";
}

std::optional<nlohmann::ordered_json> CellStore::load(const std::string& key) const {
  std::ifstream in(path(key), std::ios::binary);
  if (!in) return std::nullopt;
  nlohmann::ordered_json cell = nlohmann::ordered_json::parse(in, nullptr, false);
  if (cell.is_discarded() || !cell.is_object() || cell.value("key", "") != key ||
      !cell.contains("rows"))
    return std::nullopt;
  return cell;
}

void CellStore::store(const std::string& key, nlohmann::ordered_json cell) const {
  nlohmann::ordered_json out;
  out["key"] = key;
  for (auto& [k, v] : cell.items()) out[k] = std::move(v);
  write_file_atomically(path(key), out.dump(1) + "\n");
}

}  // namespace epobvh
