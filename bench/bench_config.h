#pragma once
// A bench config: a builder name, or BUILDER:KEY=VALUE,... with the keys and values of the option
// table (docs/cli.md): "epo:alpha=0.5,spatial_splits=true".

#include <fmt/format.h>

#include <sstream>
#include <string>

#include "epobvh/builder/option_table.h"
#include "epobvh/core/error.h"

namespace epobvh::bench {

// The builder of `config`; its options are set in `o`.
inline std::string configure(const std::string& config, BuildOptions& o) {
  const auto colon = config.find(':');
  if (colon == std::string::npos) return config;
  std::stringstream ss(config.substr(colon + 1));
  for (std::string kv; std::getline(ss, kv, ',');) {
    try {
      set_assignment(o, kv);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: {}", config, e.what()));
    }
  }
  return config.substr(0, colon);
}

}  // namespace epobvh::bench
