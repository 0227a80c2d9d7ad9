#include "epobvh/experiments/plan.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "epobvh/core/error.h"
#include "epobvh/core/parallel.h"
#include "epobvh/experiments/results.h"
#include "steps.h"

namespace epobvh {

namespace {

using steps::Clock;
using steps::since;

std::string plan_path(const std::string& out_dir) { return out_dir + "/plan.json"; }

std::string again(const std::string& config, const std::string& out_dir) {
  return fmt::format("plan again: epobvh experiment plan {} --out {}", config, out_dir);
}

InputError scene_changed(const SceneEntry& e, const std::string& config,
                         const std::string& out_dir) {
  return InputError(fmt::format("{}: {} changed since {} was planned; {}", e.origin, e.path,
                                out_dir, again(config, out_dir)));
}

std::uint64_t rays_traced(const ExperimentConfig& c, const TreeSpec& tree) {
  std::uint64_t n = 0;
  for (const RaySetEntry& r : c.rays) n += r.count;
  for (const std::string& label : c.heatmap.trees)
    if (label == tree.label) n += std::uint64_t(c.heatmap.width) * c.heatmap.height;
  return n;
}

// A plan as read back, checked against the config and the scene files as they are now.
struct Plan {
  ExperimentConfig config;
  std::vector<std::string> contents;  // per scene, as planned
  std::vector<std::string> ids;       // per cell, in matrix order
};

nlohmann::json read_plan_json(const std::string& out_dir) {
  const std::string file = plan_path(out_dir);
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw InputError(fmt::format(
        "{}: not a plan (no plan.json): make one with `epobvh experiment plan CONFIG --out {}`",
        out_dir, out_dir));
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object() || j.value("format", 0) != plan_format_version || !j.contains("config") ||
      !j["config"].is_string() || !j.contains("scenes") || !j.contains("cells"))
    throw InputError(fmt::format("{}: not a plan of this version of epobvh (format {}); {}", file,
                                 plan_format_version, again("CONFIG", out_dir)));
  return j;
}

Plan read_plan(const std::string& out_dir) {
  const nlohmann::json j = read_plan_json(out_dir);
  const std::string config = j["config"].get<std::string>();
  if (!std::filesystem::is_regular_file(config))
    throw InputError(fmt::format("{}: the config of the plan in {} is gone", config, out_dir));
  if (cell_id(steps::read_text(config)) != j.value("config_hash", ""))
    throw InputError(fmt::format("{}: changed since {} was planned; {}", config, out_dir,
                                 again(config, out_dir)));
  Plan p{parse_config(config), {}, {}};
  for (const auto& s : j["scenes"]) p.contents.push_back(s.value("content", ""));
  for (const auto& c : j["cells"]) p.ids.push_back(c.value("id", ""));
  const SceneFingerprints fingerprints(out_dir);
  for (std::size_t s = 0; s < p.config.scenes.size() && s < p.contents.size(); ++s) {
    const SceneEntry& e = p.config.scenes[s];
    const auto fp = steps::is_builtin(e) ? std::nullopt : fingerprints.recorded(e);
    if (!steps::is_builtin(e) && (!fp || fingerprint_content(*fp) != p.contents[s]))
      throw scene_changed(e, config, out_dir);
  }
  // Another version of epobvh keys its cells otherwise: its plan names cells this one never
  // stores.
  const CellStore store(out_dir);
  const steps::Matrix m{p.config, store, p.contents, {}};
  bool same = p.contents.size() == p.config.scenes.size() &&
              p.ids.size() == p.config.scenes.size() * p.config.trees.size();
  for (std::size_t i = 0; same && i < p.ids.size(); ++i)
    same = p.ids[i] == cell_id(m.key(i / p.config.trees.size(), i % p.config.trees.size()));
  if (!same)
    throw InputError(fmt::format("{}: not the cells of {} for this version of epobvh; {}",
                                 plan_path(out_dir), config, again(config, out_dir)));
  return p;
}

// Saves scene s's rays and returns its entry of plan.json; `content` as in load_checked().
nlohmann::ordered_json plan_scene(const ExperimentConfig& config, std::size_t s,
                                  const std::string& out_dir, const SceneFingerprints& fingerprints,
                                  std::string& content, std::FILE* progress) {
  const SceneEntry& e = config.scenes[s];
  const Scene scene = steps::load_checked(e, fingerprints, content);
  for (const std::string& note :
       save_scene_rays(scene, config.rays, e.camera, steps::ray_dir(out_dir, config, e)))
    if (progress) fmt::print(progress, "{}: {}\n", e.name, note);
  return {{"name", e.name}, {"content", content}, {"triangles", scene.triangles.size()}};
}

}  // namespace

CellResources estimate_resources(std::uint64_t triangles, std::uint64_t rays) {
  // About twice the peak resident size measured on shared scenes (docs/experiments.md), a margin
  // for the builders and budgets not measured; a job that outgrows its memory is killed.
  constexpr std::uint64_t base_mb = 64, per_triangle = 512, per_ray = 96;
  CellResources r;
  r.mem_mb = base_mb + (triangles * per_triangle + rays * per_ray + (1u << 20) - 1) / (1u << 20);
  // Below ~100k triangles a cell takes a second or two: more single-threaded cells at once pack
  // the cores better than threads within a cell.
  r.threads = triangles < 100'000 ? 1 : triangles < 1'000'000 ? 2 : 4;
  return r;
}

PlanSummary plan_experiment(const std::string& config_path, const std::string& out_dir,
                            const RunOptions& options) {
  // Absolute, so that a cell run from any folder finds the config, and its scene paths are the
  // plan's (they name the saved rays and the fingerprint records).
  const std::string config_file = std::filesystem::absolute(config_path).lexically_normal();
  const ExperimentConfig config = parse_config(config_file);
  steps::prepare_out_dir(config, out_dir, options);
  ThreadLimit limit(options.threads);
  const CellStore store(out_dir);
  const SceneFingerprints fingerprints(out_dir);
  steps::Matrix m{config, store, steps::scene_contents(config, fingerprints), {}};

  nlohmann::ordered_json plan;
  plan["format"] = plan_format_version;
  plan["name"] = config.name;
  plan["config"] = config_file;
  plan["config_hash"] = cell_id(steps::read_text(config_file));
  plan["scenes"] = nlohmann::ordered_json::array();
  plan["cells"] = nlohmann::ordered_json::array();
  PlanSummary summary;
  for (std::size_t s = 0; s < config.scenes.size(); ++s) {
    plan["scenes"].push_back(
        plan_scene(config, s, out_dir, fingerprints, m.contents[s], options.progress));
    summary.finished += config.trees.size() - m.find_missing(s);
    const std::uint64_t triangles = plan["scenes"][s]["triangles"];
    for (std::size_t t = 0; t < config.trees.size(); ++t) {
      const CellResources r = estimate_resources(triangles, rays_traced(config, config.trees[t]));
      plan["cells"].push_back({{"id", cell_id(m.key(s, t))},
                               {"scene", config.scenes[s].name},
                               {"tree", config.trees[t].label},
                               {"threads", r.threads},
                               {"mem_mb", r.mem_mb}});
    }
  }
  summary.cells = plan["cells"].size();
  summary.plan_file = plan_path(out_dir);
  write_file_atomically(summary.plan_file, plan.dump(1) + "\n");
  return summary;
}

CellSummary run_cell(const std::string& out_dir, const std::string& id, const RunOptions& options) {
  const auto start = Clock::now();
  const Plan p = read_plan(out_dir);
  const auto at = std::find(p.ids.begin(), p.ids.end(), id);
  if (at == p.ids.end())
    throw InputError(fmt::format("{}: its plan has no cell '{}' (the {} cells are listed in {})",
                                 out_dir, id, p.ids.size(), plan_path(out_dir)));
  const std::size_t i = at - p.ids.begin(), trees = p.config.trees.size();
  const SceneEntry& entry = p.config.scenes[i / trees];
  const TreeSpec& tree = p.config.trees[i % trees];
  const CellStore store(out_dir);
  const steps::Matrix m{p.config, store, p.contents, {}};
  const std::string key = m.key(i / trees, i % trees);
  CellSummary summary{entry.name, tree.label, store.path(key)};
  if (store.load(key)) return summary;

  ThreadLimit limit(options.threads);
  Scene scene = steps::load_entry(entry);
  if (!steps::is_builtin(entry) &&
      fingerprint_content(fingerprint(scene.triangles)) != p.contents[i / trees])
    throw scene_changed(entry, p.config.file, out_dir);
  const SceneBench bench(std::move(scene), p.config.rays, p.config.cost, entry.camera,
                         steps::ray_dir(out_dir, p.config, entry), p.config.timing_repeats);
  for (const std::string& n : bench.notes())
    if (options.progress) fmt::print(options.progress, "{}: {}\n", entry.name, n);
  store.store(key, steps::compute_cell(p.config, entry, tree, bench, out_dir, options.threads));
  summary.computed = true;
  summary.seconds = since(start);
  return summary;
}

RunSummary merge_experiment(const std::string& out_dir, const RunOptions& options) {
  const auto start = Clock::now();
  const Plan p = read_plan(out_dir);
  const CellStore store(out_dir);
  steps::Matrix m{p.config, store, p.contents, {}};
  RunSummary summary;
  summary.cells = p.ids.size();
  std::size_t missing = 0;
  std::string first;
  for (std::size_t s = 0; s < p.config.scenes.size(); ++s) {
    missing += m.find_missing(s);
    for (std::size_t t = 0; first.empty() && t < p.config.trees.size(); ++t)
      if (m.missing[s][t]) first = p.ids[s * p.config.trees.size() + t];
  }
  if (missing)
    throw InputError(fmt::format(
        "{}: {} of the plan's {} cells are not computed yet (the first: {}); compute them with "
        "`epobvh experiment cell {} ID`",
        out_dir, missing, summary.cells, first, out_dir));
  summary.skipped = summary.cells;
  steps::write_outputs(m, out_dir, summary, options.threads, start);
  return summary;
}

}  // namespace epobvh
