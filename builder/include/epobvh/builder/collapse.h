#pragma once
// Collapsing a binary tree into a BVH4 or BVH8 with the SAH-optimal dynamic programme of Ylitie,
// Karras and Laine, "Efficient Incoherent Ray Traversal on GPUs Through Compressed Wide BVHs"
// (HPG 2017, section 4.1). For every binary node n and slot count i in 1..W the programme keeps
// C(n, i), the least cost of at most i subtrees covering n's references:
//   C(n, 1)  = min(C_leaf(n), C_internal(n))
//   C(n, i)  = min(C(n, i - 1), C_distribute(n, i))                 for i > 1
//   C_leaf(n) = c_i |n| A(n)  when |n| <= max_leaf (a binary leaf is one at any size)
//   C_internal(n) = C_distribute(n, W) + c_t A(n)
//   C_distribute(n, j) = min over 0 < k < j of C(left, k) + C(right, j - k)
// The root is an inner node. The cost is the wide SAH of docs/metrics.md times A(root).

#include <cstdint>

#include "epobvh/builder/options.h"
#include "epobvh/core/bvh.h"
#include "epobvh/core/cost.h"
#include "epobvh/core/wide_bvh.h"

namespace epobvh {

struct CollapseOptions {
  std::uint32_t width = 4;  // 4 or 8
  // A wide leaf made of several binary leaves holds at most this many references; one binary
  // leaf is kept whole whatever its size (the collapse never splits a leaf).
  std::uint32_t max_leaf = 4;
  CostConstants cost = {};
};

// The collapse of `bvh` (a proper tree, walk.h): wide nodes in breadth-first order, slots in the
// binary tree's left-to-right order, every wide leaf's references (its binary leaves', in
// depth-first order) contiguous in the new `refs`. Deterministic (no threads). Throws InputError
// for a width other than 4 or 8, a max_leaf of 0 or a binary tree that is not a proper tree.
WideBvh collapse(const Bvh& bvh, const CollapseOptions& options);

// The collapse the build options ask for (width, wide_max_leaf, ct, ci); width must be 4 or 8.
CollapseOptions collapse_options(const BuildOptions& options);

}  // namespace epobvh
