#pragma once

#include <cstdint>
#include <optional>

#include "epobvh/core/cost.h"

namespace epobvh {

// How the reinsertion optimiser makes its moves (reinsertion.h): one after another, or each
// round's best moves searched in parallel on the same tree and the non-conflicting ones applied
// together (Meister and Bittner 2018).
enum class OptSchedule { sequential, batched };

// Options shared by every builder. Their keys, flags, ranges, help and the builders that read them
// are in option_table.h; a builder ignores what it has no use for (the Embree builders use no
// bins, `median` no costs). The comments name the table's keys.
struct BuildOptions {
  CostConstants cost;  // ct, ci
  int max_leaf = 4;    // a leaf never holds more references
  int min_leaf = 1;    // nodes this small become leaves without a split search
  int bins = 32;
  // The EPO weight of the `epo` builder's split cost, 0.25 measured best with and without spatial
  // splits (docs/results.md). 0 gives exactly the `sah` tree.
  double alpha = 0.25;
  // Spatial splits (`sbvh`, and `epo` with spatial_splits; docs/builder.md).
  bool spatial_splits = false;  // the `epo` builder's spatial mode
  // What an added reference must save, in units of c_i A(root) / N: one price for the whole
  // tree, so duplicates go where they save most (docs/builder.md).
  double spatial_price = 1.0;
  double spatial_overlap_threshold = 1e-5;  // spatial_overlap: SBVH's alpha, of A(root)
  // With spatial splits, at most this many references per triangle; a tree over it is built
  // again at a higher price. 0: no cap.
  double max_refs = 1.5;
  bool spatial_unsplit = true;  // no_unsplit turns SBVH reference unsplitting off
  // With spatial splits (`sbvh`, `epo`, `lookahead`), the tree ends with one round of treelet
  // restructuring under the SAH on treelets of this many subtrees and references (reinsertion.h);
  // 0: none.
  int final_treelet = 7;
  double presplit_budget = 0.0;
  bool presplit_by_overlap = true;  // presplit_priority overlap|area
  // epo_weight depth|plain; auto (unset): depth with object splits only, plain with spatial splits
  // (docs/results.md: plain weights explode the SAH of object splits, pay with spatial ones).
  std::optional<bool> epo_depth_weight;
  // epo_min_refs: nodes of fewer references are split by the SAH alone. 0 (auto): 32 with object
  // splits, 16 with spatial splits (docs/builder.md).
  int epo_min_refs = 0;
  // epo_max_refs: with object splits, nodes of at least this many references are split by the SAH
  // alone too; 0: no limit (docs/builder.md).
  int epo_max_refs = 512;
  // The `lookahead` builder (docs/builder.md, "Look-ahead"): the cheapest lookahead_candidates
  // splits of a node are scored on temporary subtrees of lookahead_depth levels, under the SAH or
  // (lookahead_cost epo) the `epo` builder's cost with its options.
  int lookahead_depth = 4;
  int lookahead_candidates = 4;
  bool lookahead_epo = false;
  // lookahead_frontier subtree|leaf: the temporary subtrees' frontier priced as the subtrees it
  // will become (sah_cost.h's subtree_cost_per_area), or as leaves.
  bool lookahead_subtree_frontier = true;
  // The reinsertion optimiser of the `+opt` builders (reinsertion.h): the predictor's alpha it
  // optimises, its rounds at most, the positions per move whose exact p it compares, and how it
  // schedules its moves.
  double opt_alpha = 0.5;
  int opt_iterations = 8;
  int opt_candidates = 4;
  OptSchedule opt_schedule = OptSchedule::sequential;
  int opt_treelet = 0;  // treelet restructuring's leaves per treelet; 0: none
  // The tree's width: 2, the binary tree; 4 or 8, the binary tree collapsed into a BVH4 or BVH8
  // (builder/collapse.h) whose leaves merge binary leaves up to wide_max_leaf references.
  int width = 2;
  int wide_max_leaf = 4;
  int threads = 0;         // 0 = all cores; trees are identical for every value
  std::uint64_t seed = 1;  // of the rays: no builder is random
};

// The weight the `epo` builder uses: the option, or its default for the splitting chosen.
inline bool uses_depth_weight(const BuildOptions& o) {
  return o.epo_depth_weight.value_or(!o.spatial_splits);
}

// The smallest node the `epo` cost scores EPO on: the option, or its default for the splitting
// chosen (docs/builder.md, "Small nodes split by the SAH alone").
inline int resolved_epo_min_refs(const BuildOptions& o) {
  return o.epo_min_refs > 0 ? o.epo_min_refs : o.spatial_splits ? 16 : 32;
}

}  // namespace epobvh
