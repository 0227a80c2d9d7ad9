#pragma once
// Full-sweep SAH split search (MacDonald & Booth 1990; Wald 2007's "sweep" builder): on every axis
// the references are sorted by centre and every one of the n - 1 positions in that order is a
// candidate, scored with the prefix and suffix boxes. The strong classic baseline; O(n log n) per
// node. It knows the sides by box and size only, so it takes only a BoxCountCost.

#include <cstdint>
#include <optional>
#include <vector>

#include "epobvh/builder/object_partition.h"
#include "epobvh/builder/split_cost.h"

namespace epobvh {

// A node's references in rank order on one axis, with the suffix boxes of that order.
struct SweepOrder {
  std::vector<std::uint32_t> order;  // positions in node.refs
  std::vector<Boxf> suffix;          // suffix[i] = union of the boxes of order[i..n)
};

void sweep_order(const NodeInfo& node, int axis, SweepOrder& out);

template <BoxCountCost C>
struct SweepSearch {
  struct Split {
    int axis = 0;
    std::size_t rank = 0;  // the first `rank` references in rank order go left
    double cost = 0;
    std::pair<typename C::Note, typename C::Note> notes;
  };

  std::optional<Split> find(const NodeInfo& node, const C& cost,
                            const typename C::State& state) const {
    const std::size_t n = node.size();
    const typename C::Context ctx = cost.context(node, state, 0);
    SweepOrder s;
    std::optional<Split> best;
    // Among equal costs the most balanced split wins: with coincident references every split
    // costs the same, and taking the first would peel one reference per level.
    auto imbalance = [n](std::size_t i) { return i * 2 > n ? i * 2 - n : n - i * 2; };
    for (int axis = 0; axis < 3; ++axis) {
      sweep_order(node, axis, s);
      SahBin left;
      for (std::size_t i = 1; i < n; ++i) {
        left.add(node.refs[s.order[i - 1]].bounds);
        const SahBin right{s.suffix[i], std::uint32_t(n - i)};
        const double v = cost.split_cost(node, state, ctx, left, right);
        if (!best || v < best->cost || (v == best->cost && imbalance(i) < imbalance(best->rank)))
          best = Split{axis, i, v, {}};
      }
    }
    return best;
  }

  Children partition(const NodeInfo& node, const Split& split) const {
    return partition_by_rank(node, split.axis, split.rank);
  }
};

}  // namespace epobvh
