#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "epobvh/experiments/plan.h"
#include "epobvh/experiments/report.h"
#include "epobvh/experiments/run.h"

namespace epobvh::cli {

namespace {

void print_results(const RunSummary& s) {
  fmt::print("results: {}\n         {}\n", s.results_csv, s.results_json);
}

void add_run(CLI::App& parent) {
  struct Args {
    std::string config, out;
    BuildOptions options;  // only --threads: the trees' options are the config's
    bool force = false;
  };
  auto [cmd, args] = add_command<Args>(
      parent, "run",
      "run every cell (scene x tree x ray set) of a TOML config; finished cells are kept "
      "and skipped by a re-run (docs/experiments.md)");
  add_input_file(*cmd, "CONFIG", args->config, "the experiment's TOML file");
  output_folder(*cmd,
                cmd->add_option("--out", args->out, "results folder (default: out/<config name>)")
                    ->check(folder_or_nothing()),
                experiment_outputs());
  cmd->add_flag("--force", args->force,
                "write into a folder that holds another experiment's results (or other files), "
                "replacing its results.csv, results.json, config.toml and run.json");
  add_build_options(*cmd, args->options, {"threads"});
  cmd->callback([args] {
    const std::string out = args->out.empty() ? default_out_dir(args->config) : args->out;
    RunOptions o;
    o.threads = args->options.threads;
    o.force = args->force;
    const RunSummary s = run_experiment(args->config, out, o);
    fmt::print("{} cells ({} computed, {} kept from earlier runs), {} rows in {:.1f} s\n", s.cells,
               s.computed, s.skipped, s.rows, s.seconds);
    print_results(s);
  });
}

void add_plan(CLI::App& parent) {
  struct Args {
    std::string config, out;
    BuildOptions options;  // only --threads
    bool force = false;
  };
  auto [cmd, args] = add_command<Args>(
      parent, "plan",
      "check a TOML config and its results folder as `run` does, save each scene's rays and "
      "write DIR/plan.json, the cells for `experiment cell` (docs/experiments.md, \"Scale-out\")");
  add_input_file(*cmd, "CONFIG", args->config, "the experiment's TOML file");
  output_folder(
      *cmd,
      cmd->add_option("--out", args->out, "results folder")->required()->check(folder_or_nothing()),
      experiment_outputs());
  cmd->add_flag("--force", args->force, "as for `experiment run`");
  add_build_options(*cmd, args->options, {"threads"});
  cmd->callback([args] {
    const PlanSummary s = plan_experiment(args->config, args->out,
                                          {.threads = args->options.threads, .force = args->force});
    fmt::print("{} cells ({} finished, {} to compute): {}\n", s.cells, s.finished,
               s.cells - s.finished, s.plan_file);
  });
}

void add_cell(CLI::App& parent) {
  struct Args {
    std::string dir, id;
    BuildOptions options;  // only --threads
  };
  auto [cmd, args] = add_command<Args>(
      parent, "cell", "compute one cell of DIR's plan, unless it is finished already");
  cmd->add_option("DIR", args->dir, "the folder `experiment plan` wrote")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("CELL", args->id, "the cell's id, as in DIR/plan.json")->required();
  add_build_options(*cmd, args->options, {"threads"});
  cmd->callback([args] {
    const CellSummary s = run_cell(args->dir, args->id, {.threads = args->options.threads});
    const std::string what = s.computed ? fmt::format("computed in {:.1f} s", s.seconds)
                                        : std::string("finished earlier, kept");
    fmt::print("{} / {}: {}: {}\n", s.scene, s.tree, what, s.file);
  });
}

void add_merge(CLI::App& parent) {
  auto dir = std::make_shared<std::string>();
  CLI::App* cmd = parent.add_subcommand(
      "merge",
      "write DIR/results.csv and results.json from the cells of DIR's plan, as `run` does");
  cmd->add_option("DIR", *dir, "the folder `experiment plan` wrote")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->callback([dir] {
    const RunSummary s = merge_experiment(*dir);
    fmt::print("{} cells, {} rows\n", s.cells, s.rows);
    print_results(s);
  });
}

void add_report(CLI::App& parent) {
  auto dir = std::make_shared<std::string>();
  CLI::App* cmd = parent.add_subcommand(
      "report",
      "fit alpha per scene and ray type and write the Markdown report, LaTeX tables "
      "and plots of a results folder");
  cmd->add_option("RESULTS_DIR", *dir, "the folder `experiment run` wrote")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->callback([dir] { fmt::print("report: {}\n", write_report(*dir)); });
}

}  // namespace

void add_experiment_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "experiment", "batch experiments: run a config (or plan, cell, merge), report on it");
  cmd->require_subcommand(1);
  add_run(*cmd);
  add_plan(*cmd);
  add_cell(*cmd);
  add_merge(*cmd);
  add_report(*cmd);
}

}  // namespace epobvh::cli
