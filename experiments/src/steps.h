#pragma once
// The steps of a run that `experiment run` and the scale-out commands (plan.h) share, so that a
// cell computed by either is the same cell and the results written by either are the same bytes.

#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "epobvh/core/scene.h"
#include "epobvh/experiments/cells.h"
#include "epobvh/experiments/config.h"
#include "epobvh/experiments/measure.h"
#include "epobvh/experiments/run.h"

namespace epobvh::steps {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t);

std::string read_text(const std::string& path);
bool is_builtin(const SceneEntry& e);
// The scene, or an InputError prefixed with where the config names it.
Scene load_entry(const SceneEntry& e);
// Where a scene's rays are kept: named by everything that determines them.
std::string ray_dir(const std::string& out_dir, const ExperimentConfig& c, const SceneEntry& s);

// The checks of run.h's run_experiment(), then the folders, the copy of the config and a first
// run.json, so that an interrupted first run is known as this experiment.
void prepare_out_dir(const ExperimentConfig& config, const std::string& out_dir,
                     const RunOptions& options);

// What each scene holds, for the cell keys (cells.h): a scene file's recorded fingerprint while
// the file is unchanged, else the file is loaded (failing here, before any cell, when it does
// not load) and its fingerprint recorded.
std::vector<std::string> scene_contents(const ExperimentConfig& config,
                                        const SceneFingerprints& fingerprints);

// Loads scene file `e` and gives `content` (its entry of scene_contents()) the fingerprint of the
// triangles as loaded, recording it when it differs: a file restored with its old times.
Scene load_checked(const SceneEntry& e, const SceneFingerprints& fingerprints,
                   std::string& content);

struct Matrix {
  const ExperimentConfig& config;
  const CellStore& store;
  std::vector<std::string> contents;       // per scene
  std::vector<std::vector<bool>> missing;  // per scene and tree, after find_missing()

  std::string key(std::size_t s, std::size_t t) const;
  // Marks the trees of scene s that have no stored cell; returns how many.
  std::size_t find_missing(std::size_t s);
};

// Builds and measures one tree: the cell's content (rows, and the heat map's file).
nlohmann::ordered_json compute_cell(const ExperimentConfig& config, const SceneEntry& entry,
                                    const TreeSpec& tree, const SceneBench& bench,
                                    const std::string& out_dir, int threads);

// OUT/results.csv and results.json from every cell of the matrix (all stored), in matrix order,
// then OUT/run.json with the summary, which gets the rows, the files and the time since `start`.
void write_outputs(const Matrix& m, const std::string& out_dir, RunSummary& summary, int threads,
                   Clock::time_point start);

}  // namespace epobvh::steps
