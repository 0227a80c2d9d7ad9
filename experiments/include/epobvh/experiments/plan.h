#pragma once
// The run of run.h in three steps, for a workflow engine that spreads the cells over machines
// (experiments/workflow/Snakefile): plan_experiment() prepares the folder as a run does, saves
// each scene's rays once and writes OUT/plan.json, the work list; run_cell() computes one cell of
// it, on any machine that sees OUT; merge_experiment() writes the results as a run does. The cells
// are the run's: a run and the steps may follow one another on one folder, each keeping what the
// other finished.

#include <cstdint>
#include <string>

#include "epobvh/experiments/run.h"

namespace epobvh {

// Bumped whenever plan.json changes shape.
inline constexpr int plan_format_version = 1;

// What a cell is estimated to need at most (docs/experiments.md, "Scale-out"), from its scene's
// triangles and the rays it traces, for the scheduler to pack the cells.
struct CellResources {
  int threads = 1;
  std::uint64_t mem_mb = 0;
};
CellResources estimate_resources(std::uint64_t triangles, std::uint64_t rays);

struct PlanSummary {
  std::size_t cells = 0;     // scenes x trees
  std::size_t finished = 0;  // stored already, by a run or by run_cell()
  std::string plan_file;     // OUT/plan.json
};

// Checks the config and the folder as run_experiment() does (InputError, before anything is
// written), loads every scene, saves its rays and writes OUT/plan.json: the config (its absolute
// path and a hash of its text), each scene's content and the cells in matrix order, each with
// its id (the name of its file under OUT/cells/), scene, tree and CellResources.
PlanSummary plan_experiment(const std::string& config_path, const std::string& out_dir,
                            const RunOptions& options = {});

struct CellSummary {
  std::string scene, tree;
  std::string file;       // OUT/cells/<id>.json
  bool computed = false;  // false: it was stored already and is kept
  double seconds = 0;
};

// Computes cell `id` of OUT's plan unless it is stored already. Throws InputError when OUT holds
// no plan, the plan has no such cell, or the config or a scene file changed since the plan was
// made (the cell would not be the planned one: plan again).
CellSummary run_cell(const std::string& out_dir, const std::string& id,
                     const RunOptions& options = {});

// Writes OUT/results.csv, results.json and run.json from the plan's cells, as run_experiment()
// does. Throws InputError as run_cell() does, and when a cell is not computed yet.
RunSummary merge_experiment(const std::string& out_dir, const RunOptions& options = {});

}  // namespace epobvh
