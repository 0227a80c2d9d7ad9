#pragma once
// A bench config: a builder name, or BUILDER:KEY=VALUE,... with the keys and values of the option
// table (docs/cli.md): "epo:alpha=0.5,spatial_splits=true".

#include <fmt/format.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "epobvh/builder/build.h"
#include "epobvh/builder/option_table.h"
#include "epobvh/core/error.h"

namespace epobvh::bench {

// The builder of `config`; its options are set in `o`. A width other than 2 is refused. A "+opt"
// suffix may follow the options too
// ("epo:spatial_splits=true+opt"): it belongs to the builder.
inline std::string configure(std::string config, BuildOptions& o) {
  const auto colon = config.find(':');
  if (colon == std::string::npos) return config;
  std::string suffix;
  if (config.ends_with(kOptSuffix)) {
    suffix = kOptSuffix;
    config.resize(config.size() - suffix.size());
  }
  std::stringstream ss(config.substr(colon + 1));
  for (std::string kv; std::getline(ss, kv, ',');) {
    try {
      set_assignment(o, kv);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: {}", config, e.what()));
    }
  }
  // The benches measure the binary tree a config builds (bench_wide collapses it itself): a width
  // here would be silently ignored.
  if (o.width != BuildOptions{}.width)
    throw InputError(
        fmt::format("{}: the benches build binary trees; bench_wide measures the "
                    "widths",
                    config));
  return config.substr(0, colon) + suffix;
}

// Checks every config before the first is measured, so that a typo in the last one does not
// surface after an hour of the first ones. False (after a message on stderr) when one is bad.
inline bool configs_valid(const std::vector<std::string>& configs, const char* program) {
  try {
    for (const std::string& config : configs) {
      BuildOptions o;
      configure(config, o);
      check(o);
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return false;
  }
  return true;
}

}  // namespace epobvh::bench
