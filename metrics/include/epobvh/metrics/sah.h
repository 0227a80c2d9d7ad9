#pragma once

#include <cstdint>
#include <vector>

#include "epobvh/core/bvh.h"
#include "epobvh/core/cost.h"

namespace epobvh {

// SAH = (1/A(root)) * (c_t * sum_inner A(n) + c_i * sum_leaves |n| A(n))  (Aila et al. 2013, eq. 1)
double sah(const Bvh& bvh, const CostConstants& cost);

struct TreeStats {
  double sah = 0;
  std::uint64_t nodes = 0, inner = 0, leaves = 0, refs = 0;
  std::uint32_t max_depth = 0;
  double mean_leaf_depth = 0;
  // leaf_sizes[k] = number of leaves with k references (index 0 unused).
  std::vector<std::uint64_t> leaf_sizes;
};

TreeStats tree_stats(const Bvh& bvh, const CostConstants& cost);

}  // namespace epobvh
