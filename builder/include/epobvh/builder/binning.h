#pragma once
// Binned SAH split search (Wald 2007; Embree's HeuristicArrayBinningSAH): the centre bounds of a
// node are cut into equal bins on each axis, every reference is counted into the bin of its
// centre, and only the bins' boundaries are candidate planes. O(n) per node, against the full
// sweep's O(n log n), at a small cost in tree quality.

#include <algorithm>
#include <cstdint>
#include <optional>

#include "epobvh/builder/object_partition.h"
#include "epobvh/builder/split_cost.h"

namespace epobvh {

inline constexpr int kMaxBins = 256;

// kMaxBins slots of which a node uses only `bins`: left uninitialised so that a node does not pay
// for constructing 256 empty boxes per axis (Boxf's members have default initialisers).
template <typename T>
struct BinArray {
  union {
    T v[kMaxBins];
  };
  BinArray() {}
  T& operator[](int i) { return v[i]; }
  const T& operator[](int i) const { return v[i]; }
};

// Which bin a reference falls into on each axis.
struct BinMapping {
  Vec3f offset;  // twice the low corner of the centre bounds
  Vec3f scale;   // bins per unit of (lo + hi); 0 on an axis where all centres coincide
  int bins = 0;

  BinMapping(const NodeInfo& node, int bins);

  int bin(const Reference& r, int axis) const {
    // Clamping the float before the conversion keeps an overflowing product defined; the low
    // side needs no clamp since a key is never below the offset.
    const float f = (rank_key(r, axis) - offset[axis]) * scale[axis];
    return int(std::min(f, float(bins - 1)));
  }
};

struct Bins {
  BinArray<Boxf> bounds[3];
  BinArray<std::uint32_t> count[3];

  explicit Bins(int bins);
  void merge(const Bins& o, int bins);
};

// Counts node.refs into bins (in parallel, on fixed chunks, for large nodes; bin boxes and
// counts merge exactly, so the result is the same for any thread count).
void bin_references(const NodeInfo& node, const BinMapping& map, Bins& bins);

// The candidate planes of one axis. Only the boundaries after non-empty bins are distinct
// candidates (across empty bins neither side changes); small nodes, the vast majority, have few
// non-empty bins, and scoring only those is what makes the search cheap there.
struct BinSweep {
  BinArray<int> used;  // the non-empty bins, in order; used[0 .. m)
  int m = 0;
  BinArray<Boxf> suffix;  // suffix[j]: the union of the bins used[j .. m), for j >= 1
  BinArray<std::size_t> suffix_count;

  BinSweep(const Bins& b, int axis, int bins) {
    for (int i = 0; i < bins; ++i) {  // branch-free: emptiness is unpredictable
      used[m] = i;
      m += b.count[axis][i] != 0;
    }
    Boxf acc;
    std::size_t n = 0;
    for (int j = m - 1; j > 0; --j) {
      acc.extend(b.bounds[axis][used[j]]);
      n += b.count[axis][used[j]];
      suffix[j] = acc;
      suffix_count[j] = n;
    }
  }
};

struct BinnedSearch {
  int bins = 32;  // of large nodes

  // Embree's bin count, min(bins, 4 + n / 20): a small node has few distinct centres, and
  // binning it finely costs more than it finds. On the shared scenes it also keeps the SAH of the
  // worst scene closest to Embree's (docs/builders.md).
  int bins_for(std::size_t n) const {
    return int(std::min<std::size_t>(std::size_t(bins), 4 + n / 20));
  }

  struct Split {
    BinMapping map;
    int axis = 0;
    int bin = 0;  // references in bins [0, bin) go left
    double cost = 0;
  };

  template <SplitCost C>
  std::optional<Split> find(const NodeInfo& node, const C& cost,
                            const typename C::State& state) const {
    const BinMapping map(node, bins_for(node.size()));
    Bins b(map.bins);
    bin_references(node, map, b);
    std::optional<Split> best;
    for (int axis = 0; axis < 3; ++axis) {
      if (map.scale[axis] == 0.0f) continue;
      const BinSweep sw(b, axis, map.bins);
      Candidate c;
      for (int j = 1; j < sw.m; ++j) {
        c.left.extend(b.bounds[axis][sw.used[j - 1]]);
        c.left_count += b.count[axis][sw.used[j - 1]];
        c.right = sw.suffix[j];
        c.right_count = sw.suffix_count[j];
        const double s = cost.split_cost(node, state, c);
        if (!best || s < best->cost) best = Split{map, axis, sw.used[j], s};
      }
    }
    return best;
  }

  Children partition(const NodeInfo& node, const Split& split) const {
    return partition_by(
        node, [&](const Reference& r) { return split.map.bin(r, split.axis) < split.bin; });
  }
};

}  // namespace epobvh
