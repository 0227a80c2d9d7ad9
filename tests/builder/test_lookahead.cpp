// The look-ahead search (lookahead_search.h) and the `lookahead` builder: the greedy tree at depth
// 1, never more SAH than the greedy tree where the temporary subtrees reach the leaves, the
// candidate list's order, and valid trees, the same for any thread count, in every mode.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "epobvh/builder/binned_search.h"
#include "epobvh/builder/build.h"
#include "epobvh/builder/lookahead_search.h"
#include "epobvh/builder/sah_cost.h"
#include "epobvh/builder/top_down.h"
#include "epobvh/core/builtin_scenes.h"
#include "epobvh/core/validate.h"
#include "epobvh/metrics/sah.h"

namespace epobvh {

static_assert(SplitSearch<LookaheadSearch<SahCost, BinnedSearch<SahCost>>, SahCost>);

namespace {

std::vector<Triangle> scene(const std::string& kind, std::size_t tris, std::uint64_t seed = 3) {
  return make_builtin({kind, tris, seed});
}

BuildOptions lookahead(int depth, int candidates, bool epo = false, bool spatial = false) {
  BuildOptions o;
  o.lookahead_depth = depth;
  o.lookahead_candidates = candidates;
  o.lookahead_epo = epo;
  o.spatial_splits = spatial;
  return o;
}

// Depth 1, or a single candidate, is the greedy search: the tree of the builder with the same
// cost and splits, bit for bit.
TEST(Lookahead, DepthOneIsTheGreedyBuilderOfTheSameCost) {
  const auto t = scene("tilted", 1500);
  for (const auto& [depth, candidates] : {std::pair{1, 4}, std::pair{4, 1}}) {
    EXPECT_TRUE(build(t, "lookahead", lookahead(depth, candidates)) ==
                build(t, "sah", BuildOptions{}));
    BuildOptions spatial = lookahead(depth, candidates, false, true);
    EXPECT_TRUE(build(t, "lookahead", spatial) == build(t, "sbvh", BuildOptions{}));
    for (const bool s : {false, true}) {
      BuildOptions epo;
      epo.spatial_splits = s;
      EXPECT_TRUE(build(t, "lookahead", lookahead(depth, candidates, true, s)) ==
                  build(t, "epo", epo))
          << "spatial " << s;
    }
  }
}

// The candidate list is sorted by cost, and its first is the greedy search's split.
TEST(Lookahead, CandidatesAreCheapestFirstAndLedByTheGreedySplit) {
  const auto t = scene("room", 2000);
  std::vector<Reference> refs = make_references(t);
  const NodeInfo root = make_node_info(refs, 0);
  const SahCost cost;
  const BinnedSearch<SahCost> search{32};
  const auto greedy = search.find(root, cost, {});
  ASSERT_TRUE(greedy.has_value());
  const auto list = search.candidates(root, cost, {}, 8);
  ASSERT_EQ(list.size(), 8u);
  EXPECT_EQ(list[0].axis, greedy->axis);
  EXPECT_EQ(list[0].bin, greedy->bin);
  EXPECT_EQ(list[0].cost, greedy->cost);
  for (std::size_t i = 1; i < list.size(); ++i) EXPECT_LE(list[i - 1].cost, list[i].cost);
  // Each candidate's cost is the SAH split cost of the sides it names.
  for (const auto& c : list) {
    SahBin l, r;
    for (const Reference& ref : refs) (c.map.bin(ref, c.axis) < c.bin ? l : r).add(ref.bounds);
    EXPECT_DOUBLE_EQ(c.cost, cost.split_cost(root, l, r)) << c.axis << " " << c.bin;
  }
}

// Where the temporary subtrees reach the leaves and the frontier is priced as leaves, a
// candidate's score is the SAH of the subtree the greedy search would build under it, with the
// best leaf decisions; the greedy split is among the candidates, so by induction over the nodes
// the tree's SAH is at most the greedy tree's.
TEST(Lookahead, FullDepthNeverHasMoreSahThanTheGreedyTree) {
  for (const std::string kind : {"room", "tilted", "soup"})
    for (const std::uint64_t seed : {1, 2, 3}) {
      const auto t = scene(kind, 150, seed);
      const SahCost cost;
      LookaheadSearch<SahCost, BinnedSearch<SahCost>> search{BinnedSearch<SahCost>{32}, 64, 4};
      search.estimate_frontier = false;
      const Bvh deep = TopDown<SahCost, decltype(search)>(cost, search, {1, 4})
                           .build(make_references(t), std::uint32_t(t.size()));
      const Bvh greedy = build(t, "sah", BuildOptions{});
      EXPECT_EQ(validate(deep, t), std::vector<std::string>{});
      EXPECT_LE(sah(deep, cost.cost), sah(greedy, cost.cost) * (1 + 1e-12)) << kind << seed;
    }
}

TEST(Lookahead, ValidInEveryModeAndSameForOneAndTwoThreads) {
  // Over 4096 references, so that the root's candidates are scored as parallel tasks.
  const auto t = scene("tilted", 4500);
  for (const bool epo : {false, true})
    for (const bool spatial : {false, true}) {
      BuildOptions o = lookahead(2, 3, epo, spatial);
      o.threads = 1;
      const Bvh one = build(t, "lookahead", o);
      o.threads = 2;
      const Bvh two = build(t, "lookahead", o);
      EXPECT_EQ(validate(one, t), std::vector<std::string>{}) << epo << spatial;
      EXPECT_TRUE(one == two) << epo << spatial;
      EXPECT_LE(double(one.refs.size()), o.max_refs * double(t.size()));
    }
}

}  // namespace
}  // namespace epobvh
