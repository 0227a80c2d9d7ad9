#pragma once
// Running an experiment: every cell (scene x tree) of the config's matrix is built, measured with
// every ray set and stored under OUT/cells/; cells finished by an earlier run are skipped. At the
// end OUT/results.csv and OUT/results.json are regenerated from all cells (docs/experiments.md).

#include <cstdio>
#include <string>

#include "epobvh/experiments/config.h"

namespace epobvh {

struct RunOptions {
  int threads = 0;               // worker threads, 0: all cores; results are the same bits for any
  std::FILE* progress = stderr;  // the progress bar or lines; null: silent
  bool save_rays = true;         // keep each scene's rays under OUT/rays/ and reuse them
};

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

RunSummary run_experiment(const std::string& config_path, const std::string& out_dir,
                          const RunOptions& options = {});
RunSummary run_experiment(const ExperimentConfig& config, const std::string& out_dir,
                          const RunOptions& options = {});

}  // namespace epobvh
