#pragma once
// The split cost: the pluggable part of the top-down recursion (as the cost model is a template
// parameter of Mitsuba 3's kd-tree builder). A split search enumerates candidate splits and asks
// the cost to score each; the recursion compares the best score with the cost of a leaf to decide
// termination (the SAH termination rule of pbrt and Embree).
//
// Costs are area-weighted: they are a node's contribution to the unnormalised SAH sum of Aila et
// al. 2013 eq. 1 (cost times A(n)), so no division by the node area is needed and a node of zero
// area (all references on one point or one segment) compares cleanly: every cost is 0, and the
// node becomes a leaf if it may.
//
// A cost may carry per-node state that is handed down to the children (the EPO cost hands down
// the list of foreign triangles that overlap a node's box); costs without state use NoState.

#include <concepts>
#include <cstddef>
#include <utility>

#include "epobvh/builder/node_info.h"

namespace epobvh {

// A candidate split as the search sees it: the boxes and sizes of the two sides.
struct Candidate {
  Boxf left;
  std::size_t left_count = 0;
  Boxf right;
  std::size_t right_count = 0;
};

struct NoState {};

template <typename C>
concept SplitCost = std::copy_constructible<C> && std::movable<typename C::State> &&
    requires(const C& cost, const NodeInfo& node, const typename C::State& state,
             const Candidate& candidate, const Children& children) {
  { cost.root_state(node) } -> std::same_as<typename C::State>;
  // Cost of making `node` a leaf.
  { cost.leaf_cost(node, state) } -> std::convertible_to<double>;
  // Cost of splitting `node` into the two sides of `candidate`.
  { cost.split_cost(node, state, candidate) } -> std::convertible_to<double>;
  // The states of the two children, once the split has been applied.
  {
    cost.child_states(node, state, children)
    } -> std::same_as<std::pair<typename C::State, typename C::State>>;
};

}  // namespace epobvh
