#pragma once
// The split search: how candidate splits are enumerated (binning, spatial binning, a full sweep,
// the median), separate from how they are scored (the SplitCost), as Embree separates its
// builders' recursion from their split heuristics.

#include <concepts>
#include <optional>
#include <utility>

#include "epobvh/builder/split_cost.h"

namespace epobvh {

template <typename S, typename C>
concept SplitSearch = SplitCost<C> &&
    requires(const S& search, const NodeInfo& node, const C& cost, const typename C::State& state,
             const typename S::Split& split) {
  // The best split under `cost`, or nullopt when the search has no candidate (for binning: every
  // centre in one bin). find does not reorder the references.
  { search.find(node, cost, state) } -> std::same_as<std::optional<typename S::Split>>;
  { split.cost } -> std::convertible_to<double>;
  { split.notes } -> std::convertible_to<std::pair<typename C::Note, typename C::Note>>;
  // Applies the split found by find.
  { search.partition(node, split) } -> std::same_as<Children>;
};

}  // namespace epobvh
