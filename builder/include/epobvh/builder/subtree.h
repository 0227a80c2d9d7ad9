#pragma once
// Per-task storage of the top-down recursion. Subtrees built in parallel each write into their own
// Subtree; flatten() then lays them out in a fixed order that does not depend on which thread
// built what, so the tree is the same bits for any thread count.

#include <cstdint>
#include <memory>
#include <vector>

#include "epobvh/core/bvh.h"

namespace epobvh {

struct Subtree {
  // Nodes below this task's root (the root itself is returned to the parent), in the layout of
  // bvh.h with indices local to this Subtree: an inner node's children are nodes[index] and
  // nodes[index + 1], a leaf's references are refs[index .. index + count).
  std::vector<BvhNode> nodes;
  std::vector<std::uint32_t> refs;

  // A child pair whose subtrees were built in separate Subtrees: nodes[pair] is left's root and
  // nodes[pair + 1] right's, with indices local to left and right respectively.
  struct Link {
    std::uint32_t pair;
    std::unique_ptr<Subtree> left, right;
  };
  std::vector<Link> links;
};

// Lays out `top` (whose nodes[0] is the root) and everything it links to: a Subtree's nodes, then
// its links' subtrees in link order, left before right. Children stay adjacent and after their
// parent, as bvh.h requires.
Bvh flatten(const Subtree& top, std::uint32_t triangle_count);

}  // namespace epobvh
