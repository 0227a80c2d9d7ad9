// epobvh: build BVHs, measure SAH, EPO and traversal cost, fit alpha, run experiments.

#include <fmt/format.h>

#include <exception>

#include "commands.h"
#include "epobvh/core/error.h"

int main(int argc, char** argv) {
  CLI::App app{"epobvh: EPO-aware BVH builders and metrics (see docs/ and `epobvh CMD --help`)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "epobvh 0.1.0");
  epobvh::cli::add_scene_command(app);
  epobvh::cli::add_build_command(app);
  epobvh::cli::add_info_command(app);
  epobvh::cli::add_metrics_command(app);
  epobvh::cli::add_trace_command(app);
  epobvh::cli::add_compare_command(app);
  epobvh::cli::add_fit_command(app);
  epobvh::cli::add_experiment_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const epobvh::InputError& e) {
    fmt::print(stderr, "epobvh: error: {}\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "epobvh: error: out of memory\n");
    return 3;
  } catch (const std::exception& e) {
    fmt::print(stderr, "epobvh: internal error: {}\n", e.what());
    return 4;
  }
  return 0;
}
