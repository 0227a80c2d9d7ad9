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

// A builder name is one of builders(), or one with the suffix "+opt" ("embree-high+opt"): that
// builder's tree then optimised by reinsertion (reinsertion.h) with the opt_* options.
inline constexpr std::string_view kOptSuffix = "+opt";
struct BuilderName {
  std::string_view base;
  bool optimized = false;
};
BuilderName split_builder_name(std::string_view name);
// Every valid name: builders() and each with "+opt".
const std::vector<std::string>& builder_names();

// Builds a tree over `triangles` (which must be non-empty, finite), optimised after with "+opt".
// Throws InputError for an unknown builder name (listing the valid ones) or invalid options (naming
// the option).
Bvh build(const std::vector<Triangle>& triangles, std::string_view builder,
          const BuildOptions& options);

// What build() does after the builder's own recursion: the final treelet round of the spatial
// builders (final_treelet), then, for a "+opt" name, reinsertion. For callers that build with a
// builder's own function to get its statistics (build_epo).
Bvh refine(Bvh bvh, const std::vector<Triangle>& triangles, std::string_view builder,
           const BuildOptions& options);

// Checks option ranges; throws InputError naming the option.
void check(const BuildOptions& options);

}  // namespace epobvh
