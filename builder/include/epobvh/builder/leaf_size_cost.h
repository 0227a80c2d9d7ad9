#pragma once
// A split cost without a cost model, for baselines that split by size alone.

#include "epobvh/builder/split_cost.h"

namespace epobvh {

// No cost model: a leaf is never worse than a split, so nodes split exactly when they hold more
// than max_leaf references. The object-median builder uses it.
struct LeafSizeCost {
  using State = NoState;

  State root_state(const NodeInfo&) const { return {}; }
  double leaf_cost(const NodeInfo&, const State&) const { return 0.0; }
  double split_cost(const NodeInfo&, const State&, const Candidate&) const { return 1.0; }
  std::pair<State, State> child_states(const NodeInfo&, const State&, const Children&) const {
    return {};
  }
};
static_assert(SplitCost<LeafSizeCost>);

}  // namespace epobvh
