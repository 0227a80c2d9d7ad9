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
  std::string kv;
  while (std::getline(ss, kv, ',')) {
    const auto eq = kv.find('=');
    const std::string k = kv.substr(0, eq);
    const BuildOption* row = find_build_option(k);
    if (!row)
      throw InputError(
          fmt::format("{}: unknown key '{}'; valid keys: {}", config, k, build_option_keys()));
    if (eq == std::string::npos)
      throw InputError(fmt::format("{}: key '{}' has no value (KEY=VALUE)", config, k));
    row->set_text(o, kv.substr(eq + 1));
  }
  return config.substr(0, colon);
}

}  // namespace epobvh::bench
