#include "epobvh/experiments/cells.h"

#include <fmt/format.h>
#include <sys/stat.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>

#include "epobvh/core/hash.h"
#include "epobvh/experiments/results.h"

namespace epobvh {

namespace {

bool rendered(const ExperimentConfig& c, const TreeSpec& t) {
  return std::find(c.heatmap.trees.begin(), c.heatmap.trees.end(), t.label) !=
         c.heatmap.trees.end();
}

// The file's identity on disk: any write changes the change time (st_ctim), which no user call
// can set back, so an edit that keeps the size and the modification time is seen too.
std::optional<std::string> file_stamp(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return std::nullopt;
  return fmt::format("bytes={};inode={};mtime={}.{:09};ctime={}.{:09}", st.st_size, st.st_ino,
                     st.st_mtim.tv_sec, st.st_mtim.tv_nsec, st.st_ctim.tv_sec, st.st_ctim.tv_nsec);
}

}  // namespace

std::string builtin_content() { return "builtin"; }

std::string fingerprint_content(std::uint64_t fingerprint) {
  return fmt::format("fingerprint={:016x}", fingerprint);
}

std::string cell_key(const ExperimentConfig& config, const SceneEntry& scene,
                     const std::string& content, const TreeSpec& tree) {
  std::string rays;
  for (const RaySetEntry& r : config.rays)
    rays += fmt::format("{}:{}x{}:{}:{};", r.type, r.width, r.height, r.count, r.seed);
  const std::string heatmap =
      rendered(config, tree) ? fmt::format("{}x{}", config.heatmap.width, config.heatmap.height)
                             : "none";
  return fmt::format(
      "format={}|scene:name={};spec={};keep_degenerate={};{};camera={}|tree:{};label={}|rays:{}|"
      "cost:ct={};ci={}|heatmap:{}|timing:repeats={}",
      cell_format_version, scene.name, scene.spec, scene.load.keep_degenerate, content,
      scene.camera, tree.canonical(), tree.label, rays, config.cost.c_t, config.cost.c_i, heatmap,
      config.timing_repeats);
}

SceneFingerprints::SceneFingerprints(std::string out_dir) : dir_(std::move(out_dir) + "/scenes") {
  std::filesystem::create_directories(dir_);
}

namespace {

std::string record_path(const std::string& dir, const SceneEntry& s) {
  return fmt::format("{}/{}.json", dir,
                     cell_id(fmt::format("{}|{}", s.path, s.load.keep_degenerate)));
}

}  // namespace

std::optional<std::uint64_t> SceneFingerprints::recorded(const SceneEntry& scene) const {
  const auto stamp = file_stamp(scene.path);
  std::ifstream in(record_path(dir_, scene), std::ios::binary);
  if (!stamp || !in) return std::nullopt;
  const nlohmann::json r = nlohmann::json::parse(in, nullptr, false);
  if (!r.is_object() || r.value("path", "") != scene.path || r.value("stamp", "") != *stamp ||
      r.value("keep_degenerate", !scene.load.keep_degenerate) != scene.load.keep_degenerate ||
      !r.contains("fingerprint") || !r["fingerprint"].is_string())
    return std::nullopt;
  const std::string hex = r["fingerprint"].get<std::string>();
  std::uint64_t fingerprint = 0;
  const auto [end, ec] = std::from_chars(hex.data(), hex.data() + hex.size(), fingerprint, 16);
  if (ec != std::errc() || end != hex.data() + hex.size()) return std::nullopt;
  return fingerprint;
}

std::string SceneFingerprints::stamp(const SceneEntry& scene) const {
  return file_stamp(scene.path).value_or("");
}

void SceneFingerprints::record(const SceneEntry& scene, const std::string& stamp,
                               std::uint64_t fingerprint) const {
  if (stamp.empty()) return;
  const nlohmann::ordered_json r = {{"path", scene.path},
                                    {"keep_degenerate", scene.load.keep_degenerate},
                                    {"stamp", stamp},
                                    {"fingerprint", fmt::format("{:016x}", fingerprint)}};
  write_file_atomically(record_path(dir_, scene), r.dump(1) + "\n");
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
