// epobvh: build BVHs, measure SAH, EPO and traversal cost, fit alpha, run experiments.
//
// Exit statuses (docs/cli.md, "Exit status"): 0 success, 1 a command line of the wrong shape,
// 2 bad input (a file, a scene, an option's value), 3 out of memory, 4 internal error.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <exception>
#include <filesystem>
#include <optional>

#include "commands.h"
#include "epobvh/core/error.h"
#include "epobvh/core/huge_pages.h"

namespace {

enum Status { kSuccess = 0, kUsage = 1, kBadInput = 2, kOutOfMemory = 3, kInternal = 4 };

// `epobvh bogus` or `epobvh experiment bogus`: a word where a command must be, which CLI11 reports
// as a missing subcommand.
std::optional<std::string> unknown_command(const CLI::App& app) {
  const CLI::App* a = &app;
  while (!a->get_subcommands().empty()) a = a->get_subcommands().front();
  const std::vector<std::string> rest = a->remaining();
  if (a->get_require_subcommand_min() == 0 || rest.empty() || rest.front().starts_with("-"))
    return std::nullopt;
  std::vector<std::string> names;
  for (const CLI::App* sub : a->get_subcommands({})) names.push_back(sub->get_name());
  const std::string path = a == &app ? "" : a->get_name() + " ";
  return fmt::format("unknown command '{}{}' (commands: {})", path, rest.front(),
                     fmt::join(names, ", "));
}

// CLI11's own errors: --help and --version succeed; a value that fails an option's check (a file
// that does not exist, an unknown builder) is bad input; the rest is a command line of the wrong
// shape (unknown option, missing or extra argument).
int parse_error(const CLI::App& app, const CLI::ParseError& e) {
  if (e.get_exit_code() == 0) return app.exit(e);
  if (const auto unknown = unknown_command(app)) {
    fmt::print(stderr, "epobvh: error: {}\nRun with --help for more information.\n", *unknown);
    return kUsage;
  }
  if (dynamic_cast<const CLI::ValidationError*>(&e) ||
      dynamic_cast<const CLI::ConversionError*>(&e)) {
    fmt::print(stderr, "epobvh: error: {}\n", e.what());
    return kBadInput;
  }
  fmt::print(stderr, "epobvh: error: {}\nRun with --help for more information.\n", e.what());
  return kUsage;
}

}  // namespace

int main(int argc, char** argv) {
  epobvh::use_huge_pages(argv);
  CLI::App app{"epobvh: EPO-aware BVH builders and metrics (see docs/ and `epobvh CMD --help`)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "epobvh 0.1.0");
  epobvh::cli::add_scene_command(app);
  epobvh::cli::add_build_command(app);
  epobvh::cli::add_optimize_command(app);
  epobvh::cli::add_info_command(app);
  epobvh::cli::add_metrics_command(app);
  epobvh::cli::add_trace_command(app);
  epobvh::cli::add_compare_command(app);
  epobvh::cli::add_fit_command(app);
  epobvh::cli::add_experiment_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return parse_error(app, e);
  } catch (const epobvh::InputError& e) {
    fmt::print(stderr, "epobvh: error: {}\n", e.what());
    return kBadInput;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the user gave that cannot be used (a file where a folder must go, no permission).
    fmt::print(stderr, "epobvh: error: {}: {}\n", e.path1().string(), e.code().message());
    return kBadInput;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "epobvh: error: out of memory\n");
    return kOutOfMemory;
  } catch (const std::exception& e) {
    fmt::print(stderr, "epobvh: internal error: {}\n", e.what());
    return kInternal;
  }
  return kSuccess;
}
