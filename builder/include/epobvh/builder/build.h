#pragma once
// The builders by name: the one entry point the CLI, the experiments and library users call.

#include <string>
#include <string_view>
#include <vector>

#include "epobvh/builder/options.h"
#include "epobvh/core/bvh.h"
#include "epobvh/core/triangle.h"

namespace epobvh {

struct BuilderInfo {
  std::string name;
  std::string description;
};

// sah, sweep, median, sbvh, embree-low, embree-medium, embree-high, epo, lookahead.
const std::vector<BuilderInfo>& builders();

// Builds a tree over `triangles` (which must be non-empty, finite). Throws InputError for an
// unknown builder name (listing the valid ones) or invalid options (naming the option).
Bvh build(const std::vector<Triangle>& triangles, std::string_view builder,
          const BuildOptions& options);

// Checks option ranges; throws InputError naming the option.
void check(const BuildOptions& options);

}  // namespace epobvh
