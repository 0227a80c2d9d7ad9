#pragma once
// Our own SAH builders: binned SAH, full-sweep SAH, the object median, and binned SAH with
// spatial splits (SBVH).

#include <vector>

#include "epobvh/builder/options.h"
#include "epobvh/builder/spatial_search.h"
#include "epobvh/core/bvh.h"
#include "epobvh/core/triangle.h"

namespace epobvh {

Bvh build_binned_sah(const std::vector<Triangle>& triangles, const BuildOptions& options);
Bvh build_sweep_sah(const std::vector<Triangle>& triangles, const BuildOptions& options);
Bvh build_median(const std::vector<Triangle>& triangles, const BuildOptions& options);
// `price`: the reference price of the tree returned (in units of c_i A(root) / N); `builds`: the
// trees built to meet --max-refs.
struct SpatialBuildStats {
  int builds = 1;
  double price = 0;
};
Bvh build_sbvh(const std::vector<Triangle>& triangles, const BuildOptions& options,
               SpatialBuildStats* stats = nullptr);

// The `lookahead` builder under the SAH: binned SAH, or SBVH with spatial_splits, with the
// candidates of every node scored on temporary subtrees (lookahead_search.h).
Bvh build_lookahead_sah(const std::vector<Triangle>& triangles, const BuildOptions& options,
                        SpatialBuildStats* stats = nullptr);

// The spatial layer's options from the build options, at an absolute reference price.
SpatialOptions spatial_options(const BuildOptions& o, double absolute_price);

}  // namespace epobvh
