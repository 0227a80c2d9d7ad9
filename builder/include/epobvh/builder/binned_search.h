#pragma once
// Binned object splits (Wald 2007; Embree's HeuristicArrayBinningSAH), generic over the split
// cost: the centre bounds of a node are cut into equal bins on each axis, every reference is
// measured once by the cost and added to the bin of its centre on each axis, and the boundaries
// after non-empty bins are the candidate planes, scored on prefix and suffix sums of the cost's
// bins. O(n) per node.

#include <algorithm>
#include <boost/container/small_vector.hpp>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "epobvh/builder/object_partition.h"
#include "epobvh/builder/split_cost.h"
#include "epobvh/core/parallel.h"

namespace epobvh {

inline constexpr int kMaxBins = 256;

// The bins of a node, on the stack up to the default bin count: a search allocates nothing per
// node, which keeps the small nodes, the vast majority, cheap.
template <typename T>
using BinVector = boost::container::small_vector<T, 32>;

// Embree's bin count, min(bins, 4 + n / 20): a small node has few distinct centres, and binning
// it finely costs more than it finds.
inline int bins_for(int bins, std::size_t n) {
  return int(std::min<std::size_t>(std::size_t(bins), 4 + n / 20));
}

// Which bin a reference falls into on each axis.
struct BinMapping {
  Vec3f offset;  // twice the low corner of the centre bounds
  Vec3f scale;   // bins per unit of (lo + hi); 0 on an axis where all centres coincide
  int bins = 0;

  BinMapping() = default;
  BinMapping(const NodeInfo& node, int bins);

  int bin(const Reference& r, int axis) const {
    // Clamping the float before the conversion keeps an overflowing product defined; the low
    // side needs no clamp since a key is never below the offset.
    const float f = (rank_key(r, axis) - offset[axis]) * scale[axis];
    return int(std::min(f, float(bins - 1)));
  }
};

// A node's bins on the three axes.
template <SplitCost C>
struct AxisBins {
  BinVector<typename C::Bin> axis[3];

  AxisBins(const C& cost, const typename C::Context& ctx, int bins) {
    for (int a = 0; a < 3; ++a) axis[a].assign(std::size_t(bins), cost.empty_bin(ctx, a));
  }
  void merge(const C& cost, const typename C::Context& ctx, const AxisBins& o) {
    for (int a = 0; a < 3; ++a)
      for (std::size_t i = 0; i < axis[a].size(); ++i) cost.merge(ctx, axis[a][i], o.axis[a][i]);
  }
};

// The builder's hottest loop: each reference measured once and added to three bins. Large nodes
// bin fixed chunks in parallel and merge them in order, so the sums are the same bits for any
// thread count.
template <SplitCost C>
AxisBins<C> bin_references(const NodeInfo& node, const BinMapping& map, const C& cost,
                           const typename C::Context& ctx) {
  auto fill = [&](std::size_t b, std::size_t e) {
    AxisBins<C> out(cost, ctx, map.bins);
    for (const Reference& r : node.refs.subspan(b, e - b)) {
      const typename C::Item item = cost.measure(ctx, r);
      for (int a = 0; a < 3; ++a) cost.add(ctx, out.axis[a][std::size_t(map.bin(r, a))], item);
    }
    return out;
  };
  constexpr std::size_t kChunk = 16384;
  if (node.size() <= 2 * kChunk) return fill(0, node.size());
  return parallel_reduce(node.size(), kChunk, AxisBins<C>(cost, ctx, map.bins), fill,
                         [&](AxisBins<C>& acc, AxisBins<C>&& part) { acc.merge(cost, ctx, part); });
}

// The best candidate among two sides' bins, with the sides it was scored on.
template <SplitCost C>
struct ScoredSides {
  double cost = 0;
  typename C::Bin left, right;
};

// Sweeps the candidate planes of one axis: `bins` in order, the boundary after each non-empty bin
// but the last. `take(j, cost, left, right)` sees every candidate (j: the first bin on the right).
// Only non-empty bins give distinct candidates (across empty bins neither side changes); small
// nodes have few of them, and scoring only those is what makes the search cheap there.
template <SplitCost C, typename Take>
void sweep_bins(const NodeInfo& node, const C& cost, const typename C::State& state,
                const typename C::Context& ctx, int axis, const BinVector<typename C::Bin>& bins,
                Take&& take) {
  BinVector<int> used;
  for (int i = 0; i < int(bins.size()); ++i)
    if (bins[std::size_t(i)].count != 0) used.push_back(i);
  const std::size_t m = used.size();
  if (m < 2) return;
  BinVector<typename C::Bin> suffix(m, cost.empty_bin(ctx, axis));  // suffix[j]: bins used[j .. m)
  suffix[m - 1] = bins[std::size_t(used[m - 1])];
  for (std::size_t j = m - 1; j-- > 1;) {
    suffix[j] = suffix[j + 1];
    cost.merge(ctx, suffix[j], bins[std::size_t(used[j])]);
  }
  typename C::Bin prefix = cost.empty_bin(ctx, axis);
  for (std::size_t j = 1; j < m; ++j) {
    cost.merge(ctx, prefix, bins[std::size_t(used[j - 1])]);
    take(used[j], cost.split_cost(node, state, ctx, prefix, suffix[j]), prefix, suffix[j]);
  }
}

template <SplitCost C>
struct BinnedSearch {
  using Note = typename C::Note;
  int bins = 32;  // of large nodes

  struct Split {
    BinMapping map;
    int axis = 0;
    int bin = 0;  // references in bins [0, bin) go left
    double cost = 0;
    Boxf left, right;  // the children's boxes
    std::pair<Note, Note> notes;
  };

  int bins_for(std::size_t n) const { return epobvh::bins_for(bins, n); }

  // The same search under another cost (a handoff, top_down.h).
  template <SplitCost F>
  BinnedSearch<F> rebind() const {
    return {bins};
  }

  std::optional<Split> find(const NodeInfo& node, const C& cost,
                            const typename C::State& state) const {
    return find(node, cost, state, cost.context(node, state, bins_for(node.size())));
  }

  // The same with the node's context built by the caller (the spatial layer shares it).
  std::optional<Split> find(const NodeInfo& node, const C& cost, const typename C::State& state,
                            const typename C::Context& ctx) const {
    const BinMapping map(node, bins_for(node.size()));
    const AxisBins<C> b = bin_references(node, map, cost, ctx);
    std::optional<Split> best;
    std::optional<ScoredSides<C>> sides;
    for (int axis = 0; axis < 3; ++axis) {
      if (map.scale[axis] == 0.0f) continue;
      sweep_bins(node, cost, state, ctx, axis, b.axis[axis],
                 [&](int bin, double s, const typename C::Bin& l, const typename C::Bin& r) {
                   if (best && !(s < best->cost)) return;
                   best = Split{map, axis, bin, s, l.box, r.box, {}};
                   sides = ScoredSides<C>{s, l, r};
                 });
    }
    if (best) best->notes = cost.notes(node, state, ctx, sides->left, sides->right);
    return best;
  }

  BinVector<Split> candidates(const NodeInfo& node, const C& cost, const typename C::State& state,
                              std::size_t k) const {
    return candidates(node, cost, state, cost.context(node, state, bins_for(node.size())), k);
  }

  // The k cheapest candidates, cheapest first; among equal costs the one enumerated first (axis
  // x, y, z, planes from low to high) comes first, so the first is what find() returns (find()
  // is this with k = 1, kept apart because it is the builders' hot path).
  BinVector<Split> candidates(const NodeInfo& node, const C& cost, const typename C::State& state,
                              const typename C::Context& ctx, std::size_t k) const {
    const BinMapping map(node, bins_for(node.size()));
    const AxisBins<C> b = bin_references(node, map, cost, ctx);
    BinVector<Split> best;
    BinVector<ScoredSides<C>> sides;
    for (int axis = 0; axis < 3; ++axis) {
      if (map.scale[axis] == 0.0f) continue;
      sweep_bins(node, cost, state, ctx, axis, b.axis[axis],
                 [&](int bin, double s, const typename C::Bin& l, const typename C::Bin& r) {
                   if (best.size() == k && !(s < best.back().cost)) return;
                   if (best.size() < k) {
                     best.emplace_back();
                     sides.emplace_back();
                   }
                   std::size_t at = best.size() - 1;  // shift the dearer ones down
                   for (; at > 0 && s < best[at - 1].cost; --at) {
                     best[at] = best[at - 1];
                     sides[at] = sides[at - 1];
                   }
                   best[at] = Split{map, axis, bin, s, l.box, r.box, {}};
                   sides[at] = ScoredSides<C>{s, l, r};
                 });
    }
    for (std::size_t i = 0; i < best.size(); ++i)
      best[i].notes = cost.notes(node, state, ctx, sides[i].left, sides[i].right);
    return best;
  }

  Children partition(const NodeInfo& node, const Split& split) const {
    return partition_by(
        node, [&](const Reference& r) { return split.map.bin(r, split.axis) < split.bin; });
  }
};

}  // namespace epobvh
