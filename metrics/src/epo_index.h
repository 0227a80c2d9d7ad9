#pragma once
// What the EPO walk asks of a tree besides its boxes, each answered in O(1) after one pass over
// the nodes and references: "does the subtree of n reference triangle t" (t ∈ Q(n)), and "may a
// descendant's box stick out of its parent's" (which forbids pruning by the parent's box).

#include <algorithm>
#include <cstdint>
#include <vector>

#include "epobvh/core/bvh.h"

namespace epobvh::detail {

class EpoIndex {
 public:
  // Throws InputError unless `bvh` is a proper binary tree over `triangle_count` triangles in
  // the layout of core/bvh.h (children after their parent, every node reached exactly once).
  EpoIndex(const Bvh& bvh, std::size_t triangle_count);

  // Leaves are numbered in depth-first order, so the leaves under n are the ranks
  // [first_leaf[n], first_leaf[n] + leaf_count[n]); a triangle is in Q(n) when one of its
  // leaves' ranks (a sorted list, one entry unless it was split) falls in that interval.
  bool in_subtree(std::uint32_t node, std::uint32_t triangle) const {
    const std::uint32_t lo = first_leaf_[node], hi = lo + leaf_count_[node];
    const std::uint32_t* b = ranks_.data() + offsets_[triangle];
    const std::uint32_t* e = ranks_.data() + offsets_[triangle + 1];
    const std::uint32_t* it = std::lower_bound(b, e, lo);
    return it != e && *it < hi;
  }

  // The node's box lies inside its parent's (true for the root): the piece of a triangle in it
  // can be clipped from the piece in the parent.
  bool nested(std::uint32_t node) const { return flags_[node] & kNested; }
  // Some node strictly below n is not nested: its subtree may not be pruned by n's box.
  bool loose_below(std::uint32_t node) const { return flags_[node] & kLooseBelow; }

  const std::vector<std::uint32_t>& depth() const { return depth_; }

 private:
  static constexpr std::uint8_t kNested = 1, kLooseBelow = 2;
  std::vector<std::uint32_t> first_leaf_, leaf_count_, depth_;
  std::vector<std::uint32_t> offsets_, ranks_;  // per triangle, its leaves' ranks (CSR)
  std::vector<std::uint8_t> flags_;
};

}  // namespace epobvh::detail
