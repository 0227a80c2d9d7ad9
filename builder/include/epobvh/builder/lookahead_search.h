#pragma once
// Split candidates scored on temporary subtrees (Wodniok and Goesele, "Construction of bounding
// volume hierarchies with SAH cost approximation on temporary subtrees", Computers & Graphics
// 2017), as a layer over any search that can list its best candidates (binned_search.h,
// spatial_search.h) and under any SplitCost.
//
// The greedy search scores a split as if both children became leaves. The look-ahead takes the
// `candidates` cheapest splits of a node instead, builds below each a temporary subtree of
// `depth` levels by the greedy search, and keeps the split whose subtree costs least: the
// candidate's greedy cost, with the leaf cost of each child replaced by the cost of its
// temporary subtree, recursively,
//
//   score(c, d)   = cost(c) + sum over the children X of c of [value(X, d - 1) - leaf(X)]
//   value(X, 0)   = leaf(X)
//   value(X, d)   = score(greedy split of X, d), or leaf(X) where X may be a leaf and that is
//                   less,
//
// where the temporary subtrees' frontier nodes are priced as leaves. Depth 1 is the greedy
// search itself: its score is the candidate's cost and it returns find()'s split. The subtrees
// are thrown away; the recursion builds the chosen child again with the look-ahead of its own.

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstddef>
#include <optional>
#include <vector>

#include "epobvh/builder/sah_cost.h"
#include "epobvh/builder/split_search.h"

namespace epobvh {

// A search with no log to keep: the temporary subtrees use a copy of the search as it is.
template <typename S>
S without_log(S s) {
  return s;
}

template <SplitCost C, typename S>
requires SplitSearch<S, C>
struct LookaheadSearch {
  using Split = typename S::Split;
  using State = typename C::State;

  S search;
  int depth = 2;       // levels of the temporary subtrees; 1: the greedy search
  int candidates = 4;  // splits of a node scored on temporary subtrees
  int min_leaf = 1, max_leaf = 4;
  // How the frontier of a temporary subtree is priced: as leaves (leaf(X)), or as the subtrees
  // they will become, leaf(X) * subtree_cost_per_area(|X|) / (c_i |X|) (sah_cost.h).
  bool estimate_frontier = true;
  CostConstants constants;

  // Nodes at least this large score their candidates as parallel tasks (each one's subtree is
  // independent, and the winner is chosen in candidate order, so the result does not depend on
  // the thread count).
  static constexpr std::size_t kParallelSize = 4096;

  std::optional<Split> find(const NodeInfo& node, const C& cost, const State& state) const {
    if (depth <= 1 || candidates <= 1) return search.find(node, cost, state);
    auto list = search.candidates(node, cost, state, std::size_t(candidates));
    if (list.size() <= 1) return list.empty() ? std::nullopt : std::optional(list.front());
    const S probe = without_log(search);
    std::vector<double> score(list.size());
    auto score_one = [&](std::size_t i) {
      score[i] = scored(probe, node, cost, state, list[i], depth);
    };
    if (node.size() >= kParallelSize)
      tbb::parallel_for(std::size_t(0), list.size(), score_one);
    else
      for (std::size_t i = 0; i < list.size(); ++i) score_one(i);
    std::size_t best = 0;
    for (std::size_t i = 1; i < list.size(); ++i)
      if (score[i] < score[best]) best = i;
    Split s = list[best];
    s.cost = score[best];  // what the recursion weighs against the leaf cost
    return s;
  }

  Children partition(const NodeInfo& node, const Split& split) const {
    return search.partition(node, split);
  }

 private:
  // score(c, d) above, on a copy of the node's references (a partition reorders them).
  double scored(const S& probe, const NodeInfo& node, const C& cost, const State& state,
                const Split& c, int d) const {
    std::vector<Reference> refs(node.refs.begin(), node.refs.end());
    const NodeInfo copy{refs, node.bounds, node.centers, node.depth};
    const Children children = probe.partition(copy, c);
    auto [ls, rs] = cost.child_states(copy, state, children, std::optional(c.notes));
    return double(c.cost) + gain(probe, children.left, cost, ls, d - 1) +
           gain(probe, children.right, cost, rs, d - 1);
  }

  double frontier_factor(std::size_t n) const {
    return subtree_cost_per_area(n, constants, max_leaf) / (constants.c_i * double(n));
  }

  // value(X, d) - leaf(X): what a temporary subtree of d levels saves over the leaf (a negative
  // number, or a positive one where X is too large to be a leaf and splitting it costs more).
  double gain(const S& probe, const NodeInfo& x, const C& cost, const State& state, int d) const {
    const double leaf = cost.leaf_cost(x, state);
    if (x.size() <= std::size_t(min_leaf)) return 0.0;
    if (d == 0) return estimate_frontier ? leaf * (frontier_factor(x.size()) - 1) : 0.0;
    const std::optional<Split> s = probe.find(x, cost, state);
    if (!s) return 0.0;
    const double sub = scored(probe, x, cost, state, *s, d) - leaf;
    return x.size() <= std::size_t(max_leaf) ? std::min(sub, 0.0) : sub;
  }
};

// How a builder takes its search: as it is, or with the look-ahead over it.
struct Greedy {
  template <typename S>
  S operator()(S s) const {
    return s;
  }
};
template <SplitCost C>
struct Lookahead {
  int depth, candidates, min_leaf, max_leaf;
  bool estimate_frontier;
  CostConstants constants;
  template <typename S>
  LookaheadSearch<C, S> operator()(S s) const {
    return {std::move(s), depth, candidates, min_leaf, max_leaf, estimate_frontier, constants};
  }
};

}  // namespace epobvh
