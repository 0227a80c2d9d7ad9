#pragma once
// The one walk that decides whether a Bvh is a proper tree in the layout of bvh.h, and gives
// every node its parent and depth on the way. Readers, metrics and the validator all rely on it,
// so that a damaged tree is rejected by the same rules (and in the same words) everywhere.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "epobvh/core/bvh.h"

namespace epobvh {

inline constexpr std::uint32_t kNoParent = UINT32_MAX;

// A node as the walk reaches it.
struct WalkNode {
  std::uint32_t index;
  std::uint32_t parent;  // kNoParent for the root
  std::uint32_t depth;   // 0 for the root
};

// What keeps the nodes from being a tree: the first fault the walk meets.
struct TreeFault {
  enum class Kind : std::uint8_t {
    no_nodes,
    leaf_refs,      // leaf `node` covers references past the end of refs
    children,       // inner `node` has children before it (a cycle) or past the last node
    reached_twice,  // inner `node` has child `child`, which another node has too
    unreachable,    // `node` is the first node the walk from the root did not reach
  };
  Kind kind;
  std::uint32_t node = 0;
  std::uint32_t child = 0;
};

// The fault in validate()'s words, e.g. "node 4 is reached twice".
std::string describe(const TreeFault& fault, const Bvh& bvh);

// Walks `bvh` depth-first from the root, a node before its children and the left subtree before
// the right one (so leaves come in depth-first rank order), and calls visit(const WalkNode&) for
// every node whose own fields are sound before going below it. Stops at the first fault; after a
// walk that met none, the first node it did not reach is a fault too. nullopt: a proper tree,
// every node visited exactly once.
template <typename Visit>
std::optional<TreeFault> walk_tree(const Bvh& bvh, Visit&& visit) {
  using Kind = TreeFault::Kind;
  const std::size_t n = bvh.nodes.size();
  if (n == 0) return TreeFault{Kind::no_nodes};
  std::vector<std::uint8_t> reached(n, 0);
  std::vector<WalkNode> stack{{0, kNoParent, 0}};
  reached[0] = 1;
  while (!stack.empty()) {
    const WalkNode w = stack.back();
    stack.pop_back();
    const BvhNode& node = bvh.nodes[w.index];
    if (node.is_leaf()) {
      if (std::uint64_t(node.index) + node.count > bvh.refs.size())
        return TreeFault{Kind::leaf_refs, w.index};
      visit(w);
      continue;
    }
    // Children after their parent rule out cycles; together with a single parent per node they
    // make the reached nodes a tree. right() wraps to 0 for index 2^32-1, hence left() + 1 here.
    if (node.left() <= w.index || std::uint64_t(node.left()) + 1 >= n)
      return TreeFault{Kind::children, w.index};
    for (std::uint32_t c : {node.left(), node.right()})
      if (reached[c]++) return TreeFault{Kind::reached_twice, w.index, c};
    visit(w);
    stack.push_back({node.right(), w.index, w.depth + 1});
    stack.push_back({node.left(), w.index, w.depth + 1});
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!reached[i]) return TreeFault{Kind::unreachable, std::uint32_t(i)};
  return std::nullopt;
}

// Throws InputError("<what>: <describe(fault)>").
[[noreturn]] void throw_tree_fault(const TreeFault& fault, const Bvh& bvh, const char* what);

// walk_tree for callers that cannot go on with a broken tree: throws throw_tree_fault's error.
template <typename Visit>
void walk_proper_tree(const Bvh& bvh, const char* what, Visit&& visit) {
  if (const std::optional<TreeFault> fault = walk_tree(bvh, visit))
    throw_tree_fault(*fault, bvh, what);
}

}  // namespace epobvh
