#include "epobvh/experiments/run.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "epobvh/builder/build.h"
#include "epobvh/core/parallel.h"
#include "epobvh/core/scene_io.h"
#include "epobvh/experiments/cells.h"
#include "epobvh/experiments/heatmap_file.h"
#include "epobvh/experiments/measure.h"
#include "epobvh/experiments/progress.h"
#include "epobvh/experiments/results.h"

namespace epobvh {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

bool rendered(const ExperimentConfig& c, const TreeSpec& t) {
  return std::find(c.heatmap.trees.begin(), c.heatmap.trees.end(), t.label) !=
         c.heatmap.trees.end();
}

// Where a scene's rays are kept: named by everything that determines them.
std::string ray_dir(const std::string& out_dir, const ExperimentConfig& c, const SceneEntry& s) {
  std::string what = fmt::format("{}|{}|{}", s.path, s.load.keep_degenerate, s.camera);
  for (const RaySetEntry& r : c.rays)
    what += fmt::format("|{}:{}x{}:{}:{}", r.type, r.width, r.height, r.count, r.seed);
  return fmt::format("{}/rays/{}-{}", out_dir, s.name, cell_id(what));
}

// Builds and measures one tree: the cell's content (rows, and the heat map's file).
nlohmann::ordered_json compute_cell(const ExperimentConfig& config, const SceneEntry& entry,
                                    const TreeSpec& tree, const SceneBench& bench,
                                    const std::string& out_dir, int threads) {
  BuildOptions options = tree.options;
  options.threads = threads;
  const auto start = Clock::now();
  const Bvh bvh = build(bench.scene().triangles, tree.builder, options);
  const double build_seconds = since(start);
  const TreeMeasurement m = bench.measure(bvh);

  nlohmann::ordered_json cell;
  cell["scene"] = entry.name;
  cell["tree"] = tree.label;
  cell["topology_hash"] = fmt::format("{:016x}", topology_hash(bvh));
  cell["rows"] = result_rows(entry, bench.scene(), tree, build_seconds, m);
  if (rendered(config, tree)) {
    const Heatmap h = bench.heatmap(bvh, config.heatmap.width, config.heatmap.height);
    const std::string file = fmt::format("heatmaps/{}.npy", cell_id(tree.label + entry.name));
    write_heatmap_npy(out_dir + "/" + file, h);
    cell["heatmap"] = file;
  }
  return cell;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// OUT/run.json: what ran, for the report (the config's name and text, the matrix, the heat maps).
void write_run_info(const ExperimentConfig& config, const std::string& out_dir,
                    const RunSummary& summary, const nlohmann::ordered_json& heatmaps,
                    int threads) {
  nlohmann::ordered_json info;
  info["name"] = config.name;
  info["description"] = config.description;
  info["config"] = config.file;
  info["ct"] = config.cost.c_t;
  info["ci"] = config.cost.c_i;
  info["scenes"] = nlohmann::ordered_json::array();
  for (const SceneEntry& s : config.scenes)
    info["scenes"].push_back({{"name", s.name}, {"spec", s.spec}});
  info["rays"] = nlohmann::ordered_json::array();
  for (const RaySetEntry& r : config.rays)
    info["rays"].push_back({{"type", r.type}, {"count", r.count}, {"seed", r.seed}});
  info["trees"] = config.trees.size();
  info["cells"] = summary.cells;
  info["computed"] = summary.computed;
  info["skipped"] = summary.skipped;
  info["threads"] = threads;
  info["hardware_threads"] = std::thread::hardware_concurrency();
  info["seconds"] = summary.seconds;
  info["heatmaps"] = heatmaps;
  write_file_atomically(out_dir + "/run.json", info.dump(1) + "\n");
}

}  // namespace

RunSummary run_experiment(const ExperimentConfig& config, const std::string& out_dir,
                          const RunOptions& options) {
  const auto start = Clock::now();
  ThreadLimit limit(options.threads);
  const CellStore store(out_dir);
  std::filesystem::create_directories(out_dir + "/heatmaps");
  if (std::filesystem::is_regular_file(config.file))
    write_file_atomically(out_dir + "/config.toml", read_text(config.file));

  RunSummary summary;
  summary.cells = config.scenes.size() * config.trees.size();
  std::vector<std::vector<bool>> missing(config.scenes.size());
  for (std::size_t s = 0; s < config.scenes.size(); ++s)
    for (const TreeSpec& t : config.trees) {
      missing[s].push_back(!store.load(cell_key(config, config.scenes[s], t)));
      summary.skipped += missing[s].back() ? 0 : 1;
    }

  Progress progress(options.progress, summary.cells, summary.skipped);
  for (std::size_t s = 0; s < config.scenes.size(); ++s) {
    if (std::find(missing[s].begin(), missing[s].end(), true) == missing[s].end()) continue;
    const SceneEntry& entry = config.scenes[s];
    const auto load_start = Clock::now();
    Scene scene = load_scene(entry.path, entry.load);
    const double load_seconds = since(load_start);
    const SceneBench bench(std::move(scene), config.rays, config.cost, entry.camera,
                           options.save_rays ? ray_dir(out_dir, config, entry) : "");
    progress.note(fmt::format(
        "{}: {} triangles, loaded in {:.2f} s, rays and Embree's hits in {:.2f} s", entry.name,
        bench.scene().triangles.size(), load_seconds, bench.prepare_seconds()));
    for (const std::string& w : bench.scene().report.warnings)
      progress.note(fmt::format("{}: warning: {}", entry.name, w));
    for (std::size_t t = 0; t < config.trees.size(); ++t) {
      if (!missing[s][t]) continue;
      const TreeSpec& tree = config.trees[t];
      const auto cell_start = Clock::now();
      store.store(cell_key(config, entry, tree),
                  compute_cell(config, entry, tree, bench, out_dir, options.threads));
      ++summary.computed;
      progress.cell_done(entry.name + " / " + tree.label, since(cell_start));
    }
  }

  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  nlohmann::ordered_json heatmaps = nlohmann::ordered_json::array();
  for (const SceneEntry& entry : config.scenes)
    for (const TreeSpec& tree : config.trees) {
      const auto cell = store.load(cell_key(config, entry, tree));
      for (const auto& row : cell->at("rows")) rows.push_back(row);
      if (cell->contains("heatmap"))
        heatmaps.push_back(
            {{"scene", entry.name}, {"tree", tree.label}, {"file", cell->at("heatmap")}});
    }
  summary.rows = rows.size();
  summary.results_csv = out_dir + "/results.csv";
  summary.results_json = out_dir + "/results.json";
  write_results_csv(summary.results_csv, rows);
  write_results_json(summary.results_json, rows);
  progress.finish();
  summary.seconds = since(start);
  write_run_info(config, out_dir, summary, heatmaps, options.threads);
  return summary;
}

RunSummary run_experiment(const std::string& config_path, const std::string& out_dir,
                          const RunOptions& options) {
  return run_experiment(parse_config(config_path), out_dir, options);
}

std::string default_out_dir(const std::string& config_path) {
  return "out/" + std::filesystem::path(config_path).stem().string();
}

}  // namespace epobvh
