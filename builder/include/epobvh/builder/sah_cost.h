#pragma once
// The surface area heuristic as a split cost (Goldsmith & Salmon 1987, MacDonald & Booth 1990):
// a split costs one traversal step plus the children intersected as leaves,
//   c_t A(n) + c_i (A(l) |l| + A(r) |r|),
// a leaf costs c_i |n| A(n). It is the greedy local form of the SAH of Aila et al. 2013 eq. 1.

#include "epobvh/builder/split_cost.h"
#include "epobvh/core/cost.h"

namespace epobvh {

struct SahCost {
  using State = NoState;
  CostConstants cost;

  State root_state(const NodeInfo&) const { return {}; }

  double leaf_cost(const NodeInfo& node, const State&) const {
    return cost.c_i * double(node.size()) * double(node.bounds.area());
  }

  double split_cost(const NodeInfo& node, const State&, const Candidate& c) const {
    return cost.c_t * double(node.bounds.area()) +
           cost.c_i * (double(c.left.area()) * double(c.left_count) +
                       double(c.right.area()) * double(c.right_count));
  }

  std::pair<State, State> child_states(const NodeInfo&, const State&, const Children&) const {
    return {};
  }
};
static_assert(SplitCost<SahCost>);

}  // namespace epobvh
