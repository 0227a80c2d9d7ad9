#pragma once

#include <cstdint>

#include "epobvh/core/cost.h"

namespace epobvh {

// Options shared by every builder, with the same names as the CLI flags. A builder ignores what it
// has no use for (the Embree builders use no bins, `median` no costs).
struct BuildOptions {
  CostConstants cost;  // --ct, --ci
  int max_leaf = 4;    // --max-leaf: a leaf never holds more references
  int min_leaf = 1;    // --min-leaf: nodes this small become leaves without a split search
  int bins = 32;       // --bins
  // --alpha: the EPO weight of the `epo` builder's split cost. 0.25 is the measured default for
  // object splits (docs/results.md: never above `sah` on the scenes measured); 0.5 is better with
  // --spatial-splits. 0 gives exactly the `sah` tree.
  double alpha = 0.25;
  // The `epo` builder's splitting (docs/builder.md). Budgets are extra references as a fraction
  // of the triangle count.
  bool spatial_splits = false;              // --spatial-splits
  double spatial_budget = 0.5;              // --spatial-budget
  double spatial_overlap_threshold = 1e-5;  // --spatial-overlap: SBVH's alpha, of A(root)
  double presplit_budget = 0.0;             // --presplit BUDGET
  bool presplit_by_overlap = true;          // --presplit-priority overlap|area
  bool epo_depth_weight = true;             // --epo-weight depth|plain
  int threads = 0;         // --threads: 0 = all cores; trees are identical for every value
  std::uint64_t seed = 1;  // --seed
};

}  // namespace epobvh
