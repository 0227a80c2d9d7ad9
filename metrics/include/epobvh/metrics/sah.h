#pragma once

#include <cstdint>
#include <vector>

#include "epobvh/core/bvh.h"
#include "epobvh/core/cost.h"

namespace epobvh {

// SAH = (1/A(root)) * (c_t * sum_inner A(n) + c_i * sum_leaves |n| A(n))  (Aila et al. 2013, eq. 1)
double sah(const Bvh& bvh, const CostConstants& cost);

// The SAH terms of the nodes at one depth: c_t A(n) / A(root) summed over its inner nodes,
// c_i |n| A(n) / A(root) over its leaves.
struct SahDepth {
  double inner = 0, leaves = 0;
};

struct TreeStats {
  double sah = 0;
  std::uint64_t nodes = 0, inner = 0, leaves = 0, refs = 0;
  std::uint32_t max_depth = 0;
  double mean_leaf_depth = 0;
  // leaf_sizes[k] = number of leaves with k references (index 0 unused).
  std::vector<std::uint64_t> leaf_sizes;
  // sah_by_depth[d]: the terms of the nodes at depth d (root 0), beside EPO's by_depth; they sum
  // to `sah` (a root of zero area: all of it at depth 0).
  std::vector<SahDepth> sah_by_depth;
};

TreeStats tree_stats(const Bvh& bvh, const CostConstants& cost);

}  // namespace epobvh
