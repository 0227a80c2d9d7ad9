#pragma once
// The one top-down recursion behind every builder of ours: a node becomes a leaf or is split by a
// SplitSearch whose candidates a SplitCost scores, and the cost's per-node state travels down with
// the references. An Observer notes what it wants of every node where the node is made; its
// records come back indexed like the tree's nodes.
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
#include <utility>
#include <vector>

#include "epobvh/builder/median_split.h"
#include "epobvh/builder/split_search.h"
#include "epobvh/builder/subtree.h"

namespace epobvh {

struct LeafLimits {
  int min_leaf = 1;
  int max_leaf = 4;
};

// An observer that notes nothing (of a node under any cost, handoffs included).
struct NoObserver {
  struct Record {};
  template <typename AnyState>
  Record record(const NodeInfo&, const AnyState&) const {
    return {};
  }
};

// A handoff: a cost that scores some nodes exactly as a cheaper cost does names that cost as its
// Handoff and says which nodes go (a node's subtree never comes back); the search rebinds to it.
// The subtrees of those nodes are built by the recursion under the cheaper cost with the same
// observer (which then sees that cost's states), and the tree is the same bits as without it.
template <typename C, typename S>
concept HandsOff = requires(const C& c, const S& s, const NodeInfo& n) {
  { c.hands_off(n) } -> std::convertible_to<bool>;
  { c.handoff() } -> std::same_as<typename C::Handoff>;
  s.template rebind<typename C::Handoff>();
};

template <SplitCost C, typename S, typename Observer = NoObserver>
requires SplitSearch<S, C>
class TopDown;

namespace detail {

struct NoHandoff {};

template <typename C, typename S, typename Observer>
struct HandoffRecursion {
  using type = NoHandoff;
};
template <typename C, typename S, typename Observer>
requires HandsOff<C, S>
struct HandoffRecursion<C, S, Observer> {
  using H = typename C::Handoff;
  using type = TopDown<H, decltype(std::declval<const S&>().template rebind<H>()), Observer>;
};

}  // namespace detail

template <SplitCost C, typename S, typename Observer>
requires SplitSearch<S, C>
class TopDown {
 public:
  using State = typename C::State;
  using Record = typename Observer::Record;

  // Nodes at least this large build their children as separate tasks (Embree's single-thread
  // threshold): large enough that a task outweighs its Subtree, small enough to balance 2 cores.
  static constexpr std::size_t kParallelSize = 1024;
  // Beyond this depth the search is skipped and nodes split by the median, which bounds the
  // recursion at about 256 + log2(n) levels on any input (a cost that peels one reference at a
  // time, as pure EPO does on large scenes, or nested triangles of geometric sizes). A level
  // takes a few KB of stack with the EPO cost's states, so the bound keeps a build within a
  // TBB worker's 4 MB; trees of real scenes stay far shallower (under 100 levels).
  static constexpr int kMaxSearchDepth = 256;

  TopDown(C cost, S search, LeafLimits limits, Observer observer = {})
      : cost_(std::move(cost)),
        search_(std::move(search)),
        limits_(limits),
        observer_(std::move(observer)),
        handoff_(make_handoff()) {}

  Bvh build(std::vector<Reference> refs, std::uint32_t triangle_count,
            std::vector<Record>* records = nullptr) const {
    const NodeInfo root = make_node_info(refs, 0);
    Sub top;
    top.nodes.emplace_back();  // the root's slot
    top.records.emplace_back();
    Made r = node(root, cost_.root_state(root), top);  // appends to top
    top.nodes[0] = r.node;
    top.records[0] = std::move(r.record);
    std::vector<Record> local;
    return flatten(top, triangle_count, records ? *records : local);
  }

  // The subtree of `info`, appended to `out`, its root returned: the entry of a handoff.
  BvhNode subtree(const NodeInfo& info, Subtree<Record>& out) const {
    return node(info, State{}, out).node;
  }

 private:
  using Sub = Subtree<Record>;
  struct Made {
    BvhNode node;
    Record record;
  };

  using Handoff = typename detail::HandoffRecursion<C, S, Observer>::type;

  Handoff make_handoff() const {
    if constexpr (HandsOff<C, S>)
      return Handoff(cost_.handoff(), search_.template rebind<typename C::Handoff>(), limits_,
                     observer_);
    else
      return {};
  }

  Made node(const NodeInfo& info, State state, Sub& out) const {
    Record record = observer_.record(info, state);
    if constexpr (HandsOff<C, S>)
      if (cost_.hands_off(info)) return {handoff_.subtree(info, out), std::move(record)};
    const std::size_t n = info.size();
    if (n <= std::size_t(limits_.min_leaf)) return {leaf(info, out), std::move(record)};
    std::optional<typename S::Split> split;
    if (info.depth < kMaxSearchDepth) split = find(info, state);
    if (n <= std::size_t(limits_.max_leaf) &&
        (!split || cost_.leaf_cost(info, state) <= double(split->cost)))
      return {leaf(info, out), std::move(record)};
    Children children = split ? search_.partition(info, *split) : median_partition(info);
    auto [left_state, right_state] = cost_.child_states(
        info, state, children, split ? std::optional(split->notes) : std::nullopt);
    state = State{};  // handed down: free it while the subtrees are built
    const BvhNode inner =
        n >= kParallelSize
            ? parallel_children(info, children, std::move(left_state), std::move(right_state), out)
            : serial_children(info, children, std::move(left_state), std::move(right_state), out);
    return {inner, std::move(record)};
  }

  // Out of line: a search holds its bins on the stack (several KB), and inlined into node() it
  // would hold them in every frame of the recursion, which overflowed a worker thread's stack on
  // trees a thousand levels deep.
  [[gnu::noinline]] std::optional<typename S::Split> find(const NodeInfo& info,
                                                          const State& state) const {
    return search_.find(info, cost_, state);
  }

  static Children median_partition(const NodeInfo& info) {
    const MedianSplit m = median_split(info);
    return partition_by_rank(info, m.axis, m.rank);
  }

  static BvhNode leaf(const NodeInfo& info, Sub& out) {
    const auto first = std::uint32_t(out.refs.size());
    for (const Reference& r : info.refs) out.refs.push_back(r.tri);
    return {info.bounds, first, std::uint32_t(info.size())};
  }

  void place(Sub& out, std::uint32_t slot, Made m) const {
    out.nodes[slot] = m.node;
    out.records[slot] = std::move(m.record);
  }

  BvhNode serial_children(const NodeInfo& info, const Children& c, State ls, State rs,
                          Sub& out) const {
    const auto pair = std::uint32_t(out.nodes.size());
    out.nodes.resize(pair + 2);
    out.records.resize(pair + 2);
    // node() appends to out: assign through an index, never through a held reference.
    place(out, pair, node(c.left, std::move(ls), out));
    place(out, pair + 1, node(c.right, std::move(rs), out));
    return {info.bounds, pair, 0};
  }

  BvhNode parallel_children(const NodeInfo& info, const Children& c, State ls, State rs,
                            Sub& out) const {
    const auto pair = std::uint32_t(out.nodes.size());
    typename Sub::Link link{pair, std::make_unique<Sub>(), std::make_unique<Sub>()};
    std::optional<Made> left, right;
    tbb::parallel_invoke([&] { left.emplace(node(c.left, std::move(ls), *link.left)); },
                         [&] { right.emplace(node(c.right, std::move(rs), *link.right)); });
    out.nodes.resize(pair + 2);
    out.records.resize(pair + 2);
    place(out, pair, std::move(*left));
    place(out, pair + 1, std::move(*right));
    out.links.push_back(std::move(link));
    return {info.bounds, pair, 0};
  }

  C cost_;
  S search_;
  LeafLimits limits_;
  Observer observer_;
  Handoff handoff_;
};

}  // namespace epobvh
