#include "epobvh/experiments/run.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "epobvh/core/parallel.h"
#include "epobvh/experiments/progress.h"
#include "steps.h"

namespace epobvh {

namespace {

using steps::Clock;
using steps::since;

// Computes the missing cells of scene s. The scene is loaded now in any case, so its fingerprint
// is verified: a file edited without changing its recorded stamp gets new keys here.
void run_scene(steps::Matrix& m, std::size_t s, const SceneFingerprints& fingerprints,
               const std::string& out_dir, const RunOptions& options, Progress& progress,
               RunSummary& summary) {
  const ExperimentConfig& config = m.config;
  const SceneEntry& entry = config.scenes[s];
  const auto load_start = Clock::now();
  const std::string before = m.contents[s];
  Scene scene = steps::load_checked(entry, fingerprints, m.contents[s]);
  const double load_seconds = since(load_start);
  if (m.contents[s] != before) {
    progress.note(
        fmt::format("{}: {} changed since its fingerprint was recorded: every cell "
                    "of the scene is computed again",
                    entry.name, entry.path));
    const auto was = std::count(m.missing[s].begin(), m.missing[s].end(), true);
    summary.skipped = summary.skipped + was - m.find_missing(s);
  }
  const SceneBench bench(std::move(scene), config.rays, config.cost, entry.camera,
                         options.save_rays ? steps::ray_dir(out_dir, config, entry) : "",
                         config.timing_repeats);
  progress.note(fmt::format(
      "{}: {} triangles, loaded in {:.2f} s, rays and Embree's hits in {:.2f} s", entry.name,
      bench.scene().triangles.size(), load_seconds, bench.prepare_seconds()));
  for (const std::string& w : bench.scene().report.warnings)
    progress.note(fmt::format("{}: warning: {}", entry.name, w));
  for (const std::string& n : bench.notes()) progress.note(fmt::format("{}: {}", entry.name, n));
  for (std::size_t t = 0; t < config.trees.size(); ++t) {
    if (!m.missing[s][t]) continue;
    const TreeSpec& tree = config.trees[t];
    const auto cell_start = Clock::now();
    m.store.store(m.key(s, t),
                  steps::compute_cell(config, entry, tree, bench, out_dir, options.threads));
    ++summary.computed;
    progress.cell_done(entry.name + " / " + tree.label, since(cell_start));
  }
}

}  // namespace

const std::vector<std::string>& experiment_outputs() {
  static const std::vector<std::string> v = {"config.toml", "results.csv", "results.json",
                                             "run.json",    "plan.json",   "cells",
                                             "rays",        "heatmaps",    "scenes"};
  return v;
}

RunSummary run_experiment(const ExperimentConfig& config, const std::string& out_dir,
                          const RunOptions& options) {
  const auto start = Clock::now();
  steps::prepare_out_dir(config, out_dir, options);
  ThreadLimit limit(options.threads);
  const CellStore store(out_dir);
  const SceneFingerprints fingerprints(out_dir);

  RunSummary summary;
  summary.cells = config.scenes.size() * config.trees.size();
  steps::Matrix m{config, store, steps::scene_contents(config, fingerprints), {}};
  for (std::size_t s = 0; s < config.scenes.size(); ++s)
    summary.skipped += config.trees.size() - m.find_missing(s);

  Progress progress(options.progress, summary.cells, summary.skipped);
  for (const std::string& w : config.warnings) progress.note("warning: " + w);
  for (std::size_t s = 0; s < config.scenes.size(); ++s)
    if (std::find(m.missing[s].begin(), m.missing[s].end(), true) != m.missing[s].end())
      run_scene(m, s, fingerprints, out_dir, options, progress, summary);

  steps::write_outputs(m, out_dir, summary, options.threads, start);
  progress.finish();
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
