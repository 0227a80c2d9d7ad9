#pragma once
// The benchmark programs' command lines, parsed by CLI11 as the CLI's are: --help prints the
// usage, a malformed or unknown option is an error naming it, with the CLI's statuses (0 for help,
// 1 for a command line of the wrong shape; docs/cli.md).

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <string>
#include <vector>

namespace epobvh::bench {

inline void parse_or_exit(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e);
    std::exit(status == 0 ? 0 : 1);
  }
}

// --threads N, as the CLI's: 0 for all cores.
inline CLI::Option* add_threads(CLI::App& app, int& threads) {
  return app.add_option("--threads", threads, "worker threads (0: all cores)")
      ->check(CLI::NonNegativeNumber);
}

// A repeatable option that takes one value per use: --config a --config b.
template <typename T>
CLI::Option* add_repeated(CLI::App& app, const std::string& name, std::vector<T>& values,
                          const std::string& help) {
  return app.add_option(name, values, help)->allow_extra_args(false);
}

}  // namespace epobvh::bench
