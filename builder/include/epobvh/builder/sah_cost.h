#pragma once
// The surface area heuristic as a split cost (Goldsmith & Salmon 1987, MacDonald & Booth 1990):
// a split costs one traversal step plus the children intersected as leaves,
//   c_t A(n) + c_i (A(l) |l| + A(r) |r|),
// a leaf costs c_i |n| A(n). It is the greedy local form of the SAH of Aila et al. 2013 eq. 1.

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "epobvh/builder/split_cost.h"
#include "epobvh/core/cost.h"

namespace epobvh {

// What a ray through the box of n references costs per unit of its area once they are a subtree:
// c_i n as a leaf, or about a root-to-leaf path of a balanced tree of leaves of L = max_leaf,
// c_t (1 + 2 log2(n / L)) + c_i L, whichever is less. It prices a subtree before it is built.
inline double subtree_cost_per_area(std::size_t n, CostConstants c, int max_leaf) {
  const double leaf = c.c_i * double(n);
  if (n <= std::size_t(max_leaf)) return leaf;
  return std::min(leaf, c.c_t * (1 + 2 * std::log2(double(n) / max_leaf)) + c.c_i * max_leaf);
}

struct SahCost : StatelessCost {
  CostConstants cost;

  SahCost() = default;
  explicit SahCost(CostConstants c) : cost(c) {}

  double leaf_cost(const NodeInfo& node, const State& = {}) const {
    return cost.c_i * double(node.size()) * double(node.bounds.area());
  }

  double split_cost(const NodeInfo& node, const State&, const Context&, const SahBin& l,
                    const SahBin& r) const {
    return split_cost(node, l, r);
  }
  // The same without the concept's bookkeeping, for the costs that contain an SAH cost.
  double split_cost(const NodeInfo& node, const SahBin& l, const SahBin& r) const {
    return cost.c_t * double(node.bounds.area()) +
           cost.c_i *
               (double(l.box.area()) * double(l.count) + double(r.box.area()) * double(r.count));
  }
};
static_assert(BoxCountCost<SahCost>);

// The SAH times a constant share: what a blended cost such as EpoCost scores, to the bit, on the
// nodes where its other terms are off, and hands those nodes to (top_down.h, "handoff"), sparing
// them its heavier bins.
struct ScaledSahCost : StatelessCost {
  SahCost sah;
  double share = 1;

  double leaf_cost(const NodeInfo& node, const State& = {}) const {
    return share * sah.leaf_cost(node);
  }
  double split_cost(const NodeInfo& node, const State&, const Context&, const SahBin& l,
                    const SahBin& r) const {
    return share * sah.split_cost(node, l, r);
  }
};
static_assert(BoxCountCost<ScaledSahCost>);

// The SAH term of a cost and its weight there: what the look-ahead builds its temporary subtrees
// by and corrects (lookahead_search.h).
inline const SahCost& sah_part(const SahCost& c) { return c; }
inline double sah_share(const SahCost&) { return 1.0; }

}  // namespace epobvh
