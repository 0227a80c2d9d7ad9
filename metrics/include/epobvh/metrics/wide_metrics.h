#pragma once
// The SAH and the exact EPO of a wide tree (core/wide_bvh.h), node by node as for a binary tree
// (docs/metrics.md): the nodes are the root and every slot's child; C_n = c_t for an inner node,
// c_i |n| for a leaf of |n| references.
//   SAH = (1/A(root)) (c_t sum_inner A(n) + c_i sum_leaves |n| A(n))   (Ylitie et al. 2017)
//   EPO = (1/A_P) sum_n C_n Area((S_P \ Q(n)) ∩ B_n)

#include <cstdint>
#include <vector>

#include "epobvh/core/cost.h"
#include "epobvh/core/triangle.h"
#include "epobvh/core/wide_bvh.h"

namespace epobvh {

double wide_sah(const WideBvh& wide, const CostConstants& cost);

struct WideTreeStats {
  double sah = 0;
  std::uint64_t nodes = 0;  // wide inner nodes
  std::uint64_t leaves = 0, refs = 0;
  double mean_children = 0;     // used slots per node
  std::uint32_t max_depth = 0;  // of a leaf; the root's children are at depth 1
  double mean_leaf_depth = 0;
  std::vector<std::uint64_t> leaf_sizes;  // leaf_sizes[k]: leaves of k references
};
// Throws InputError unless `wide` is a proper wide tree.
WideTreeStats wide_tree_stats(const WideBvh& wide, const CostConstants& cost);

struct WideEpoResult {
  double epo = 0, inner = 0, leaves = 0;  // epo = inner + leaves
  double surface_area = 0;                // A_P
  CostConstants cost;
};
// Exact EPO by the binary kernel of epo.h on the tree's binary expansion (expand_to_binary), whose
// nodes include every wide node with its box and its references; the chain nodes the expansion
// adds weigh nothing. The same bits for any thread count. Throws InputError when the tree does
// not fit the triangles or is not a proper wide tree.
WideEpoResult wide_epo(const WideBvh& wide, const std::vector<Triangle>& triangles,
                       const CostConstants& cost);

}  // namespace epobvh
