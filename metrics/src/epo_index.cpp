#include "epo_index.h"

#include <fmt/format.h>

#include "epobvh/core/error.h"
#include "epobvh/core/walk.h"

namespace epobvh::detail {

EpoIndex::EpoIndex(const Bvh& bvh, std::size_t triangle_count) {
  const std::size_t n = bvh.nodes.size();
  const auto& nodes = bvh.nodes;
  first_leaf_.assign(n, 0);
  depth_.assign(n, 0);
  flags_.assign(n, kNested);
  // The walk reaches leaves in depth-first order: a node's first leaf rank is the number of
  // leaves reached before it.
  std::vector<std::uint32_t> leaf_by_rank;
  walk_proper_tree(bvh, "bvh", [&](const WalkNode& w) {
    first_leaf_[w.index] = std::uint32_t(leaf_by_rank.size());
    depth_[w.index] = w.depth;
    if (w.parent != kNoParent && !nodes[w.parent].bounds.contains(nodes[w.index].bounds))
      flags_[w.index] = 0;
    if (nodes[w.index].is_leaf()) leaf_by_rank.push_back(w.index);
  });
  for (std::size_t k = 0; k < bvh.refs.size(); ++k)
    if (bvh.refs[k] >= triangle_count)
      throw InputError(
          fmt::format("bvh: reference {} names triangle {} of {}", k, bvh.refs[k], triangle_count));

  // Children after their parent (the walk checked it): backward passes see children first.
  leaf_count_.assign(n, 0);
  for (std::size_t i = n; i-- > 0;)
    leaf_count_[i] =
        nodes[i].is_leaf() ? 1 : leaf_count_[nodes[i].left()] + leaf_count_[nodes[i].right()];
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
