#pragma once
// The one top-down recursion behind the `sah`, `sweep` and `median` builders (and the split-cost
// builders to come): a node becomes a leaf or is split by a SplitSearch whose candidates a
// SplitCost scores, and the cost's per-node state travels down with the references.
//
// Termination (pbrt-v4's and Embree's SAH rule): a node of at most min_leaf references is a leaf
// without a search; a node of at most max_leaf references is a leaf when the leaf costs no more
// than the best split; a larger node is always split, by the object median when the search finds
// no candidate (all centres coincide).
//
// Large nodes build their two children as parallel TBB tasks into separate Subtrees. Whether a node
// is built in parallel depends on its size only, and every step is deterministic, so the tree is
// the same for any thread count.

#include <tbb/parallel_invoke.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "epobvh/builder/median_split.h"
#include "epobvh/builder/split_search.h"
#include "epobvh/builder/subtree.h"

namespace epobvh {

struct LeafLimits {
  int min_leaf = 1;
  int max_leaf = 4;
};

template <SplitCost C, typename S>
requires SplitSearch<S, C>
class TopDown {
 public:
  // Nodes at least this large build their children as separate tasks (Embree's single-thread
  // threshold): large enough that a task outweighs its Subtree, small enough to balance 2 cores.
  static constexpr std::size_t kParallelSize = 1024;
  // Beyond this depth the search is skipped and nodes split by the median, which bounds the stack
  // depth on adversarial input (nested triangles of geometric sizes) at about 1024 + log2(n).
  static constexpr int kMaxSearchDepth = 1024;

  TopDown(C cost, S search, LeafLimits limits)
      : cost_(std::move(cost)), search_(std::move(search)), limits_(limits) {}

  Bvh build(std::vector<Reference> refs, std::uint32_t triangle_count) const {
    const NodeInfo root = make_node_info(refs, 0);
    Subtree top;
    top.nodes.emplace_back();                                   // the root's slot
    const BvhNode r = node(root, cost_.root_state(root), top);  // appends to top.nodes
    top.nodes[0] = r;
    return flatten(top, triangle_count);
  }

 private:
  using State = typename C::State;

  BvhNode node(const NodeInfo& info, State state, Subtree& out) const {
    const std::size_t n = info.size();
    if (n <= std::size_t(limits_.min_leaf)) return leaf(info, out);
    std::optional<typename S::Split> split;
    if (info.depth < kMaxSearchDepth) split = search_.find(info, cost_, state);
    if (n <= std::size_t(limits_.max_leaf) &&
        (!split || cost_.leaf_cost(info, state) <= double(split->cost)))
      return leaf(info, out);
    Children children = split ? search_.partition(info, *split) : median_partition(info);
    auto [left_state, right_state] = cost_.child_states(info, state, children);
    state = State{};  // handed down: free it while the subtrees are built
    return n >= kParallelSize ? parallel_children(info, children, std::move(left_state),
                                                  std::move(right_state), out)
                              : serial_children(info, children, std::move(left_state),
                                                std::move(right_state), out);
  }

  static Children median_partition(const NodeInfo& info) {
    const MedianSplit m = median_split(info);
    return partition_by_rank(info, m.axis, m.rank);
  }

  static BvhNode leaf(const NodeInfo& info, Subtree& out) {
    const auto first = std::uint32_t(out.refs.size());
    for (const Reference& r : info.refs) out.refs.push_back(r.tri);
    return {info.bounds, first, std::uint32_t(info.size())};
  }

  BvhNode serial_children(const NodeInfo& info, const Children& c, State ls, State rs,
                          Subtree& out) const {
    const auto pair = std::uint32_t(out.nodes.size());
    out.nodes.resize(pair + 2);
    // node() appends to out.nodes: assign through an index, never through a held reference.
    const BvhNode left = node(c.left, std::move(ls), out);
    out.nodes[pair] = left;
    const BvhNode right = node(c.right, std::move(rs), out);
    out.nodes[pair + 1] = right;
    return {info.bounds, pair, 0};
  }

  BvhNode parallel_children(const NodeInfo& info, const Children& c, State ls, State rs,
                            Subtree& out) const {
    const auto pair = std::uint32_t(out.nodes.size());
    Subtree::Link link{pair, std::make_unique<Subtree>(), std::make_unique<Subtree>()};
    BvhNode left, right;
    tbb::parallel_invoke([&] { left = node(c.left, std::move(ls), *link.left); },
                         [&] { right = node(c.right, std::move(rs), *link.right); });
    out.nodes.push_back(left);
    out.nodes.push_back(right);
    out.links.push_back(std::move(link));
    return {info.bounds, pair, 0};
  }

  C cost_;
  S search_;
  LeafLimits limits_;
};

}  // namespace epobvh
