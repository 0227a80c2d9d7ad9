#pragma once
// Per-task storage of the top-down recursion. Subtrees built in parallel each write into their own
// Subtree; flatten() then lays them out in a fixed order that does not depend on which thread
// built what, so the tree is the same bits for any thread count. Each node carries a Record, what
// an observer of the recursion noted when the node was made; flatten() lays the records out with
// the nodes, so they end up indexed like Bvh::nodes.

#include <cstdint>
#include <memory>
#include <vector>

#include "epobvh/core/bvh.h"

namespace epobvh {

template <typename Record>
struct Subtree {
  // Nodes below this task's root (the root itself is returned to the parent), in the layout of
  // bvh.h with indices local to this Subtree: an inner node's children are nodes[index] and
  // nodes[index + 1], a leaf's references are refs[index .. index + count).
  std::vector<BvhNode> nodes;
  std::vector<Record> records;  // one per node
  std::vector<std::uint32_t> refs;

  // A child pair whose subtrees were built in separate Subtrees: nodes[pair] is left's root and
  // nodes[pair + 1] right's, with indices local to left and right respectively.
  struct Link {
    std::uint32_t pair;
    std::unique_ptr<Subtree> left, right;
  };
  std::vector<Link> links;
};

namespace detail {

inline BvhNode rebase(BvhNode n, std::size_t node_offset, std::size_t ref_offset) {
  n.index += std::uint32_t(n.is_leaf() ? ref_offset : node_offset);
  return n;
}

template <typename R>
std::size_t node_total(const Subtree<R>& s) {
  std::size_t n = s.nodes.size();
  for (const auto& l : s.links) n += node_total(*l.left) + node_total(*l.right);
  return n;
}

template <typename R>
void place(const Subtree<R>& s, Bvh& out, std::vector<R>& records) {
  const std::size_t node_offset = out.nodes.size(), ref_offset = out.refs.size();
  for (const BvhNode& n : s.nodes) out.nodes.push_back(rebase(n, node_offset, ref_offset));
  records.insert(records.end(), s.records.begin(), s.records.end());
  out.refs.insert(out.refs.end(), s.refs.begin(), s.refs.end());
  for (const auto& l : s.links) {
    for (int k = 0; k < 2; ++k) {
      const Subtree<R>& child = k == 0 ? *l.left : *l.right;
      out.nodes[node_offset + l.pair + k] =
          rebase(s.nodes[l.pair + k], out.nodes.size(), out.refs.size());
      place(child, out, records);
    }
  }
}

}  // namespace detail

// Lays out `top` (whose nodes[0] is the root) and everything it links to: a Subtree's nodes, then
// its links' subtrees in link order, left before right. Children stay adjacent and after their
// parent, as bvh.h requires. The records come out in the order of the nodes.
template <typename R>
Bvh flatten(const Subtree<R>& top, std::uint32_t triangle_count, std::vector<R>& records) {
  Bvh bvh;
  bvh.triangle_count = triangle_count;
  const std::size_t n = detail::node_total(top);
  bvh.nodes.reserve(n);
  records.clear();
  records.reserve(n);
  detail::place(top, bvh, records);
  return bvh;
}

}  // namespace epobvh
