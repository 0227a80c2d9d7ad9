#include "steps.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include "epobvh/builder/build.h"
#include "epobvh/builder/collapse.h"
#include "epobvh/core/error.h"
#include "epobvh/core/scene_io.h"
#include "epobvh/experiments/heatmap_file.h"
#include "epobvh/experiments/results.h"

namespace epobvh::steps {

namespace {

bool rendered(const ExperimentConfig& c, const TreeSpec& t) {
  return std::find(c.heatmap.trees.begin(), c.heatmap.trees.end(), t.label) !=
         c.heatmap.trees.end();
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

// `inner` is `outer` or lies inside it.
bool within(const std::filesystem::path& inner, const std::filesystem::path& outer) {
  std::error_code ec;
  const auto a = std::filesystem::weakly_canonical(inner, ec),
             b = std::filesystem::weakly_canonical(outer, ec);
  const auto [ai, bi] = std::mismatch(a.begin(), a.end(), b.begin(), b.end());
  return bi == b.end();
}

void refuse_writing_over_inputs(const ExperimentConfig& config, const std::string& out_dir) {
  std::vector<std::pair<std::string, std::string>> inputs = {{config.file, "the config"}};
  for (const SceneEntry& s : config.scenes)
    if (!is_builtin(s)) inputs.emplace_back(s.path, s.origin);
  for (const auto& [input, what] : inputs) {
    std::error_code ec;
    if (!std::filesystem::exists(input, ec)) continue;
    for (const std::string& entry : experiment_outputs()) {
      const std::filesystem::path written = std::filesystem::path(out_dir) / entry;
      if (within(input, written))
        throw InputError(
            fmt::format("{}: {} is inside the results folder, where the run writes "
                        "{}; refusing to write over it",
                        what, input, written.string()));
    }
  }
}

std::string run_json_name(const std::string& out_dir) {
  std::ifstream in(out_dir + "/run.json", std::ios::binary);
  if (!in) return "";
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return j.is_object() && j.contains("name") && j["name"].is_string() ? j["name"].get<std::string>()
                                                                      : "";
}

// Another experiment's results, or files that are no experiment's, are never replaced silently.
void refuse_other_experiment(const ExperimentConfig& config, const std::string& out_dir,
                             bool force) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(out_dir, ec)) return;
  if (!fs::is_directory(out_dir, ec))
    throw InputError(fmt::format("{}: not a folder (the results go into a folder)", out_dir));
  if (force || fs::is_empty(out_dir, ec)) return;
  const std::string name = run_json_name(out_dir);
  if (name == config.name) return;
  const std::string copy = out_dir + "/config.toml";
  if (fs::is_regular_file(copy) && fs::is_regular_file(config.file) &&
      read_text(copy) == read_text(config.file))
    return;
  const std::string held = !name.empty() ? fmt::format("the results of experiment '{}'", name)
                           : fs::exists(copy, ec)
                               ? "the results of another config (its config.toml differs)"
                               : "files of no experiment (no run.json, no config.toml)";
  throw InputError(fmt::format(
      "{}: holds {}, not of experiment '{}' ({}); refusing to replace them: give another --out, "
      "or --force to write over its results.csv, results.json, config.toml and run.json",
      out_dir, held, config.name, config.file));
}

}  // namespace

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool is_builtin(const SceneEntry& e) { return e.path.rfind("builtin:", 0) == 0; }

Scene load_entry(const SceneEntry& e) {
  try {
    return load_scene(e.path, e.load);
  } catch (const InputError& x) {
    if (e.origin.empty()) throw;
    throw InputError(fmt::format("{}: {}", e.origin, x.what()));
  }
}

std::string ray_dir(const std::string& out_dir, const ExperimentConfig& c, const SceneEntry& s) {
  std::string what = fmt::format("{}|{}|{}", s.path, s.load.keep_degenerate, s.camera);
  for (const RaySetEntry& r : c.rays)
    what += fmt::format("|{}:{}x{}:{}:{}", r.type, r.width, r.height, r.count, r.seed);
  return fmt::format("{}/rays/{}-{}", out_dir, s.name, cell_id(what));
}

void prepare_out_dir(const ExperimentConfig& config, const std::string& out_dir,
                     const RunOptions& options) {
  check_scene_files(config);
  refuse_writing_over_inputs(config, out_dir);
  refuse_other_experiment(config, out_dir, options.force);
  std::filesystem::create_directories(out_dir + "/heatmaps");
  std::error_code ec;
  const std::string copy = out_dir + "/config.toml";
  if (std::filesystem::is_regular_file(config.file) &&
      !std::filesystem::equivalent(config.file, copy, ec))
    write_file_atomically(copy, read_text(config.file));
  RunSummary summary;
  summary.cells = config.scenes.size() * config.trees.size();
  if (!std::filesystem::exists(out_dir + "/run.json"))
    write_run_info(config, out_dir, summary, nlohmann::ordered_json::array(), options.threads);
}

std::vector<std::string> scene_contents(const ExperimentConfig& config,
                                        const SceneFingerprints& fingerprints) {
  std::vector<std::string> contents;
  for (const SceneEntry& e : config.scenes) {
    if (is_builtin(e)) {
      contents.push_back(builtin_content());
      continue;
    }
    std::optional<std::uint64_t> fp = fingerprints.recorded(e);
    if (!fp) {
      const std::string stamp = fingerprints.stamp(e);
      fp = fingerprint(load_entry(e).triangles);
      fingerprints.record(e, stamp, *fp);
    }
    contents.push_back(fingerprint_content(*fp));
  }
  return contents;
}

Scene load_checked(const SceneEntry& e, const SceneFingerprints& fingerprints,
                   std::string& content) {
  const std::string stamp = is_builtin(e) ? "" : fingerprints.stamp(e);
  Scene scene = load_entry(e);
  if (is_builtin(e)) return scene;
  const std::uint64_t fp = fingerprint(scene.triangles);
  if (fingerprint_content(fp) != content) {
    fingerprints.record(e, stamp, fp);
    content = fingerprint_content(fp);
  }
  return scene;
}

std::string Matrix::key(std::size_t s, std::size_t t) const {
  return cell_key(config, config.scenes[s], contents[s], config.trees[t]);
}

std::size_t Matrix::find_missing(std::size_t s) {
  missing.resize(config.scenes.size());
  missing[s].assign(config.trees.size(), false);
  std::size_t n = 0;
  for (std::size_t t = 0; t < config.trees.size(); ++t)
    n += (missing[s][t] = !store.load(key(s, t)));
  return n;
}

nlohmann::ordered_json compute_cell(const ExperimentConfig& config, const SceneEntry& entry,
                                    const TreeSpec& tree, const SceneBench& bench,
                                    const std::string& out_dir, int threads) {
  BuildOptions options = tree.options;
  options.threads = threads;
  const auto start = Clock::now();
  const Bvh bvh = build(bench.scene().triangles, tree.builder, options);
  std::optional<WideBvh> wide;
  if (options.width > 2) wide = collapse(bvh, collapse_options(options));
  const double build_seconds = since(start);
  const TreeMeasurement m = wide ? bench.measure(*wide) : bench.measure(bvh);

  nlohmann::ordered_json cell;
  cell["scene"] = entry.name;
  cell["tree"] = tree.label;
  cell["topology_hash"] = fmt::format("{:016x}", wide ? topology_hash(*wide) : topology_hash(bvh));
  cell["rows"] = result_rows(entry, bench.scene(), tree, build_seconds, m);
  if (rendered(config, tree)) {
    const Heatmap h = wide ? bench.heatmap(*wide, config.heatmap.width, config.heatmap.height)
                           : bench.heatmap(bvh, config.heatmap.width, config.heatmap.height);
    const std::string file = fmt::format("heatmaps/{}.npy", cell_id(tree.label + entry.name));
    write_heatmap_npy(out_dir + "/" + file, h);
    cell["heatmap"] = file;
  }
  return cell;
}

void write_outputs(const Matrix& m, const std::string& out_dir, RunSummary& summary, int threads,
                   Clock::time_point start) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  nlohmann::ordered_json heatmaps = nlohmann::ordered_json::array();
  for (std::size_t s = 0; s < m.config.scenes.size(); ++s)
    for (std::size_t t = 0; t < m.config.trees.size(); ++t) {
      const auto cell = m.store.load(m.key(s, t));
      for (const auto& row : cell->at("rows")) rows.push_back(row);
      if (cell->contains("heatmap"))
        heatmaps.push_back({{"scene", m.config.scenes[s].name},
                            {"tree", m.config.trees[t].label},
                            {"file", cell->at("heatmap")}});
    }
  summary.rows = rows.size();
  summary.results_csv = out_dir + "/results.csv";
  summary.results_json = out_dir + "/results.json";
  write_results_csv(summary.results_csv, rows);
  write_results_json(summary.results_json, rows);
  summary.seconds = since(start);
  write_run_info(m.config, out_dir, summary, heatmaps, threads);
}

}  // namespace epobvh::steps
