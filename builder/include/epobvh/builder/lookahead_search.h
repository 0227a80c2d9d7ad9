#pragma once
// Split candidates scored on temporary subtrees (Wodniok and Goesele, "Construction of bounding
// volume hierarchies with SAH cost approximation on temporary subtrees", Computers & Graphics
// 2017), as a layer over any search that can list its best candidates (binned_search.h,
// spatial_search.h) and under any SplitCost.
//
// The greedy search scores a split as if both children became leaves. The look-ahead takes the
// `candidates` cheapest splits of a node instead, builds below each child a temporary subtree of
// depth - 1 levels by the greedy search, and keeps the split whose score is least: its greedy
// cost with each child's leaf term c_i |X| A(X) replaced by the SAH term of the child's
// temporary subtree,
//
//   score(c)    = cost(c) + s * sum over the children X of c of [value(X, depth - 1) - leaf(X)]
//   value(X, 0) = the frontier: leaf(X), or A(X) subtree_cost_per_area(|X|) (sah_cost.h)
//   value(X, d) = c_t A(X) + value(L, d - 1) + value(R, d - 1) for the greedy split of X into
//                 L and R, or leaf(X) where X may be a leaf and that is less,
//
// with s the cost's share of the SAH (1, or 1 - alpha for the SAH+EPO cost, whose EPO term keeps
// its one-level estimate; sah_share()). Depth 1 is the greedy search. A spatial split that wins
// under the greedy cost is kept as it is, since its reference price is set against that cost.
// The subtrees are thrown away; the recursion builds the chosen children with look-ahead again.

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "epobvh/builder/binned_search.h"
#include "epobvh/builder/options.h"
#include "epobvh/builder/sah_cost.h"
#include "epobvh/builder/spatial_search.h"
#include "epobvh/builder/split_search.h"

namespace epobvh {

// The temporary subtrees are built by the greedy search under the SAH alone, which is what they
// are valued by: the same search, with SahCost for the split cost and no log.
template <SplitCost C>
BinnedSearch<SahCost> sah_twin(const BinnedSearch<C>& s) {
  return {s.bins};
}
template <SplitCost C, typename Object>
auto sah_twin(const SpatialSearch<C, Object>& s) {
  using Twin = decltype(sah_twin(s.object));
  return SpatialSearch<SahCost, Twin>{sah_twin(s.object), s.options, s.root_area, s.triangles,
                                      nullptr};
}

template <SplitCost C, typename S>
requires SplitSearch<S, C>
struct LookaheadSearch {
  using Split = typename S::Split;
  using State = typename C::State;
  using Probe = decltype(sah_twin(std::declval<const S&>()));

  S search;
  int depth = 2;       // levels of the temporary subtrees; 1: the greedy search
  int candidates = 4;  // splits of a node scored on temporary subtrees
  int min_leaf = 1, max_leaf = 4;
  // How the frontier of a temporary subtree is priced: as leaves, or as the subtrees they will
  // become (subtree_cost_per_area, sah_cost.h).
  bool estimate_frontier = true;

  // Nodes at least this large score their candidates as parallel tasks (each one's subtree is
  // independent, and the winner is chosen in candidate order, so the result does not depend on
  // the thread count).
  static constexpr std::size_t kParallelSize = 4096;

  std::optional<Split> find(const NodeInfo& node, const C& cost, const State& state) const {
    if (depth <= 1 || candidates <= 1) return search.find(node, cost, state);
    auto list = search.candidates(node, cost, state, std::size_t(candidates));
    if (list.size() <= 1 || adds_references(list.front()))
      return list.empty() ? std::nullopt : std::optional(list.front());
    const Probe probe = sah_twin(search);
    const SahCost& sah = sah_part(cost);
    std::vector<double> score(list.size());
    auto score_one = [&](std::size_t i) { score[i] = scored(probe, sah, node, cost, list[i]); };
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
  // A spatial split that beat the best object split under the greedy cost and the reference
  // price is taken as it is: the price is set against the greedy cost (spatial_search.h).
  static bool adds_references(const Split& s) {
    if constexpr (requires { s.plane.has_value(); })
      return s.plane.has_value();
    else
      return false;
  }

  // A node's children under a split, on a copy of its references (a partition reorders them):
  // what a temporary subtree is built on.
  struct Applied {
    std::vector<Reference> refs;
    Children children;
  };
  template <typename Search>
  static Applied apply(const Search& search, const NodeInfo& node,
                       const typename Search::Split& split) {
    Applied a{std::vector<Reference>(node.refs.begin(), node.refs.end()), {}};
    a.children = search.partition(NodeInfo{a.refs, node.bounds, node.centers, node.depth}, split);
    return a;
  }

  // score(c): the candidate's cost with its children's leaf terms replaced by the SAH of their
  // temporary subtrees, weighted by the cost's share of the SAH.
  double scored(const Probe& probe, const SahCost& sah, const NodeInfo& node, const C& cost,
                const Split& c) const {
    const Applied a = apply(search, node, c);
    const Children& x = a.children;
    const double correction = value(probe, sah, x.left, depth - 1) - sah.leaf_cost(x.left) +
                              value(probe, sah, x.right, depth - 1) - sah.leaf_cost(x.right);
    return double(c.cost) + sah_share(cost) * correction;
  }

  // value(X, d): the SAH term of a temporary subtree of d levels over X.
  double value(const Probe& probe, const SahCost& sah, const NodeInfo& x, int d) const {
    const double as_leaf = sah.leaf_cost(x);
    if (x.size() <= std::size_t(min_leaf)) return as_leaf;
    if (d == 0)
      return estimate_frontier
                 ? double(x.bounds.area()) * subtree_cost_per_area(x.size(), sah.cost, max_leaf)
                 : as_leaf;
    const auto s = probe.find(x, sah, {});
    if (!s) return as_leaf;
    const Applied a = apply(probe, x, *s);
    const double sub = sah.cost.c_t * double(x.bounds.area()) +
                       value(probe, sah, a.children.left, d - 1) +
                       value(probe, sah, a.children.right, d - 1);
    return x.size() <= std::size_t(max_leaf) ? std::min(as_leaf, sub) : sub;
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
  template <typename S>
  LookaheadSearch<C, S> operator()(S s) const {
    return {std::move(s), depth, candidates, min_leaf, max_leaf, estimate_frontier};
  }
};

// The look-ahead of the `lookahead` builder's options.
template <SplitCost C>
Lookahead<C> lookahead(const BuildOptions& o) {
  return {o.lookahead_depth, o.lookahead_candidates, o.min_leaf, o.max_leaf,
          o.lookahead_subtree_frontier};
}

}  // namespace epobvh
