#include "epo_index.h"

#include <fmt/format.h>

#include "epobvh/core/error.h"

namespace epobvh::detail {

namespace {

// Children after their parent and every node but the root the child of exactly one node: then
// following parents strictly decreases the index and ends at the root, so the nodes form one tree.
void check_structure(const Bvh& bvh, std::size_t triangle_count) {
  const std::size_t n = bvh.nodes.size();
  if (n == 0) throw InputError("bvh: the tree has no nodes");
  std::vector<std::uint8_t> has_parent(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const BvhNode& node = bvh.nodes[i];
    if (node.is_leaf()) {
      if (std::uint64_t(node.index) + node.count > bvh.refs.size())
        throw InputError(fmt::format("bvh: leaf {} references past the end of refs", i));
      continue;
    }
    if (node.index <= i || std::size_t(node.index) + 1 >= n)
      throw InputError(
          fmt::format("bvh: node {} has children {} out of order or range", i, node.index));
    for (std::uint32_t c : {node.left(), node.right()}) {
      if (has_parent[c]) throw InputError(fmt::format("bvh: node {} has two parents", c));
      has_parent[c] = 1;
    }
  }
  for (std::size_t i = 1; i < n; ++i)
    if (!has_parent[i])
      throw InputError(fmt::format("bvh: node {} is not reached from the root", i));
  for (std::size_t k = 0; k < bvh.refs.size(); ++k)
    if (bvh.refs[k] >= triangle_count)
      throw InputError(
          fmt::format("bvh: reference {} names triangle {} of {}", k, bvh.refs[k], triangle_count));
}

}  // namespace

EpoIndex::EpoIndex(const Bvh& bvh, std::size_t triangle_count) {
  check_structure(bvh, triangle_count);
  const std::size_t n = bvh.nodes.size();
  const auto& nodes = bvh.nodes;
  leaf_count_.assign(n, 0);
  for (std::size_t i = n; i-- > 0;)
    leaf_count_[i] =
        nodes[i].is_leaf() ? 1 : leaf_count_[nodes[i].left()] + leaf_count_[nodes[i].right()];

  first_leaf_.assign(n, 0);
  depth_.assign(n, 0);
  flags_.assign(n, kNested);
  std::vector<std::uint32_t> leaf_by_rank(leaf_count_[0]);
  for (std::uint32_t i = 0; i < n; ++i) {
    const BvhNode& node = nodes[i];
    if (node.is_leaf()) {
      leaf_by_rank[first_leaf_[i]] = i;
      continue;
    }
    first_leaf_[node.left()] = first_leaf_[i];
    first_leaf_[node.right()] = first_leaf_[i] + leaf_count_[node.left()];
    for (std::uint32_t c : {node.left(), node.right()}) {
      depth_[c] = depth_[i] + 1;
      if (!node.bounds.contains(nodes[c].bounds)) flags_[c] = 0;
    }
  }
  for (std::size_t i = n; i-- > 0;) {
    if (nodes[i].is_leaf()) continue;
    for (std::uint32_t c : {nodes[i].left(), nodes[i].right()})
      if (!nested(c) || loose_below(c)) flags_[i] |= kLooseBelow;
  }

  offsets_.assign(triangle_count + 1, 0);
  for (std::uint32_t leaf : leaf_by_rank)
    for (std::uint32_t k = nodes[leaf].index; k < nodes[leaf].index + nodes[leaf].count; ++k)
      ++offsets_[bvh.refs[k] + 1];
  for (std::size_t t = 0; t < triangle_count; ++t) offsets_[t + 1] += offsets_[t];
  ranks_.resize(offsets_.back());
  std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
  // Visiting the leaves by rank leaves every triangle's list sorted.
  for (std::uint32_t rank = 0; rank < leaf_by_rank.size(); ++rank) {
    const BvhNode& leaf = nodes[leaf_by_rank[rank]];
    for (std::uint32_t k = leaf.index; k < leaf.index + leaf.count; ++k)
      ranks_[fill[bvh.refs[k]]++] = rank;
  }
}

}  // namespace epobvh::detail
