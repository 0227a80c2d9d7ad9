#pragma once
// One function per subcommand: each adds itself to the app with its options and callback.

#include <CLI/CLI.hpp>

namespace epobvh::cli {

void add_scene_command(CLI::App& app);
void add_build_command(CLI::App& app);
void add_optimize_command(CLI::App& app);
void add_info_command(CLI::App& app);
void add_metrics_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_trace_command(CLI::App& app);
void add_fit_command(CLI::App& app);
void add_experiment_command(CLI::App& app);

}  // namespace epobvh::cli
