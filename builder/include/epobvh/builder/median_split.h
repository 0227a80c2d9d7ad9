#pragma once
// Object-median split search: the median reference in rank order on the longest axis of the
// centre bounds (the weak baseline, and the recursion's fallback when a search finds nothing).

#include <optional>

#include "epobvh/builder/object_partition.h"
#include "epobvh/builder/split_cost.h"

namespace epobvh {

struct MedianSplit {
  int axis = 0;
  std::size_t rank = 0;
};

MedianSplit median_split(const NodeInfo& node);

// The two sides of the median split as the cost sees them (on a copy: find must not reorder the
// references).
std::pair<SahBin, SahBin> median_sides(const NodeInfo& node, const MedianSplit& split);

template <BoxCountCost C>
struct MedianSearch {
  struct Split {
    MedianSplit at;
    double cost = 0;
    std::pair<typename C::Note, typename C::Note> notes;
  };

  std::optional<Split> find(const NodeInfo& node, const C& cost,
                            const typename C::State& state) const {
    const MedianSplit at = median_split(node);
    const auto [l, r] = median_sides(node, at);
    return Split{at, cost.split_cost(node, state, cost.context(node, state, 0), l, r), {}};
  }

  Children partition(const NodeInfo& node, const Split& split) const {
    return partition_by_rank(node, split.at.axis, split.at.rank);
  }
};

}  // namespace epobvh
