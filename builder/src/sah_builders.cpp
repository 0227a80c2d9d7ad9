#include "epobvh/builder/sah_builders.h"

#include "epobvh/builder/binning.h"
#include "epobvh/builder/leaf_size_cost.h"
#include "epobvh/builder/sah_cost.h"
#include "epobvh/builder/sweep.h"
#include "epobvh/builder/top_down.h"

namespace epobvh {

namespace {

LeafLimits limits(const BuildOptions& o) { return {o.min_leaf, o.max_leaf}; }

template <SplitCost C, typename S>
requires SplitSearch<S, C> Bvh run(const std::vector<Triangle>& triangles, C cost, S search,
                                   const BuildOptions& o) {
  return TopDown<C, S>(std::move(cost), std::move(search), limits(o))
      .build(make_references(triangles), std::uint32_t(triangles.size()));
}

}  // namespace

Bvh build_binned_sah(const std::vector<Triangle>& triangles, const BuildOptions& options) {
  return run(triangles, SahCost{options.cost}, BinnedSearch{options.bins}, options);
}

Bvh build_sweep_sah(const std::vector<Triangle>& triangles, const BuildOptions& options) {
  return run(triangles, SahCost{options.cost}, SweepSearch{}, options);
}

Bvh build_median(const std::vector<Triangle>& triangles, const BuildOptions& options) {
  return run(triangles, LeafSizeCost{}, MedianSearch{}, options);
}

}  // namespace epobvh
