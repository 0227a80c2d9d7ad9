#pragma once
// Running an experiment: every cell (scene x tree) of the config's matrix is built, measured with
// every ray set and stored under OUT/cells/; cells finished by an earlier run are skipped. At the
// end OUT/results.csv and OUT/results.json are regenerated from all cells (docs/experiments.md).

#include <cstdio>
#include <string>
#include <vector>

#include "epobvh/experiments/config.h"

namespace epobvh {

struct RunOptions {
  int threads = 0;               // worker threads, 0: all cores; results are the same bits for any
  std::FILE* progress = stderr;  // the progress bar or lines; null: silent
  bool save_rays = true;         // keep each scene's rays under OUT/rays/ and reuse them
  // Write into a folder that holds another experiment's results (or is not empty and holds no
  // experiment), replacing its results.csv, results.json, config.toml and run.json.
  bool force = false;
};

// What a run writes inside OUT: these files, and everything under these folders.
const std::vector<std::string>& experiment_outputs();

struct RunSummary {
  std::size_t cells = 0;     // scenes x trees
  std::size_t computed = 0;  // by this run
  std::size_t skipped = 0;   // finished by an earlier run
  std::size_t rows = 0;      // of the results: cells x ray sets
  double seconds = 0;
  std::string results_csv, results_json;
};

// Where a run writes when the caller names no folder: out/<config file stem>.
std::string default_out_dir(const std::string& config_path);

// Before any cell is computed or any file written, a run checks that every scene file exists,
// that OUT holds no input (the config or a scene) where the run writes, and that OUT is new,
// empty, or holds this experiment (the same name in OUT/run.json, or the same config text in
// OUT/config.toml) unless `force`; each failure is an InputError naming the folder or the
// config line. Then it fingerprints the scene files that changed since the last run (loading
// them: a scene that does not load fails here, naming its config line).
RunSummary run_experiment(const std::string& config_path, const std::string& out_dir,
                          const RunOptions& options = {});
RunSummary run_experiment(const ExperimentConfig& config, const std::string& out_dir,
                          const RunOptions& options = {});

}  // namespace epobvh
