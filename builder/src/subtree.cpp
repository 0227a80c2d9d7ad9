#include "epobvh/builder/subtree.h"

namespace epobvh {

namespace {

BvhNode rebase(BvhNode n, std::size_t node_offset, std::size_t ref_offset) {
  n.index += std::uint32_t(n.is_leaf() ? ref_offset : node_offset);
  return n;
}

std::size_t node_total(const Subtree& s) {
  std::size_t n = s.nodes.size();
  for (const Subtree::Link& l : s.links) n += node_total(*l.left) + node_total(*l.right);
  return n;
}

std::size_t ref_total(const Subtree& s) {
  std::size_t n = s.refs.size();
  for (const Subtree::Link& l : s.links) n += ref_total(*l.left) + ref_total(*l.right);
  return n;
}

void place(const Subtree& s, Bvh& out) {
  const std::size_t node_offset = out.nodes.size(), ref_offset = out.refs.size();
  for (const BvhNode& n : s.nodes) out.nodes.push_back(rebase(n, node_offset, ref_offset));
  out.refs.insert(out.refs.end(), s.refs.begin(), s.refs.end());
  for (const Subtree::Link& l : s.links) {
    for (int k = 0; k < 2; ++k) {
      const Subtree& child = k == 0 ? *l.left : *l.right;
      out.nodes[node_offset + l.pair + k] =
          rebase(s.nodes[l.pair + k], out.nodes.size(), out.refs.size());
      place(child, out);
    }
  }
}

}  // namespace

Bvh flatten(const Subtree& top, std::uint32_t triangle_count) {
  Bvh bvh;
  bvh.triangle_count = triangle_count;
  bvh.nodes.reserve(node_total(top));
  bvh.refs.reserve(ref_total(top));
  place(top, bvh);
  return bvh;
}

}  // namespace epobvh
