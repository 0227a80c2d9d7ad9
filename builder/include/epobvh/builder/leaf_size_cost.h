#pragma once
// A split cost without a cost model, for baselines that split by size alone.

#include "epobvh/builder/split_cost.h"

namespace epobvh {

// No cost model: a leaf is never worse than a split, so nodes split exactly when they hold more
// than max_leaf references. The object-median builder uses it.
struct LeafSizeCost : StatelessCost {
  double leaf_cost(const NodeInfo&, const State&) const { return 0.0; }
  double split_cost(const NodeInfo&, const State&, const Context&, const SahBin&,
                    const SahBin&) const {
    return 1.0;
  }
};
static_assert(BoxCountCost<LeafSizeCost>);

}  // namespace epobvh
