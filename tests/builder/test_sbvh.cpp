// The spatial-split layer: SBVH's bins against brute force, the `sbvh` builder's trees (valid,
// within the reference cap, the same for any thread count, the `sah` tree when no spatial split
// pays), and the split-cost concept's pairing rules.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "epobvh/builder/build.h"
#include "epobvh/builder/epo_cost.h"
#include "epobvh/builder/median_split.h"
#include "epobvh/builder/sah_cost.h"
#include "epobvh/builder/spatial_search.h"
#include "epobvh/builder/split_search.h"
#include "epobvh/builder/sweep.h"
#include "epobvh/core/builtin_scenes.h"
#include "epobvh/core/clip.h"
#include "epobvh/core/validate.h"
#include "epobvh/metrics/sah.h"

namespace epobvh {

// Costs whose sides are boxes and sizes only pair with every search; the EPO cost pairs only with
// the binned searches, which hand it its histograms.
static_assert(BoxCountCost<SahCost>);
static_assert(!BoxCountCost<EpoCost>);
template <typename C>
concept Sweepable = requires {
  typename SweepSearch<C>::Split;
};
static_assert(Sweepable<SahCost>);
static_assert(!Sweepable<EpoCost>);
static_assert(SplitSearch<SpatialSearch<EpoCost>, EpoCost>);
static_assert(SplitSearch<SpatialSearch<SahCost>, SahCost>);

namespace {

std::vector<Triangle> scene(const std::string& kind, std::size_t tris) {
  return make_builtin({kind, tris, 3});
}

BuildOptions options(int threads = 0) {
  BuildOptions o;
  o.threads = threads;
  return o;
}

// The spatial bins of a node against each reference clipped to each bin's slab directly.
TEST(SpatialBins, MatchBruteForceClipping) {
  const auto t = scene("tilted", 300);
  std::vector<Reference> refs = make_references(t);
  const NodeInfo node = make_node_info(refs, 0);
  for (int axis = 0; axis < 3; ++axis) {
    const auto b = spatial_bins(node, t, axis, 7);
    ASSERT_TRUE(b.has_value());
    std::size_t enter = 0, exit = 0;
    for (int i = 0; i < 7; ++i) {
      Boxd slab(node.bounds);
      slab.lo[axis] = b->plane(i);
      slab.hi[axis] = i == 6 ? double(node.bounds.hi[axis]) : double(b->plane(i + 1));
      Boxd want;
      for (const Triangle& tri : t) want.extend(clip(tri, slab).bounds());
      const Boxf got = b->bounds[std::size_t(i)];
      for (int k = 0; k < 3; ++k) {
        if (want.empty()) break;
        // Rounded outward to float, clipped to the slab: within a float ulp of the exact bounds.
        EXPECT_NEAR(got.lo[k], want.lo[k], 1e-5 * (1 + std::abs(want.lo[k]))) << axis << i;
        EXPECT_NEAR(got.hi[k], want.hi[k], 1e-5 * (1 + std::abs(want.hi[k]))) << axis << i;
      }
      enter += b->enter[std::size_t(i)];
      exit += b->exit[std::size_t(i)];
    }
    EXPECT_EQ(enter, t.size());
    EXPECT_EQ(exit, t.size());
  }
}

TEST(Sbvh, ValidWithinTheCapAndBetterThanSahOnTiltedWalls) {
  for (const char* kind : {"tilted", "room", "foliage", "slivers"}) {
    const auto t = scene(kind, 3000);
    BuildOptions o = options();
    const Bvh s = build(t, "sbvh", o);
    EXPECT_EQ(validate(s, t), std::vector<std::string>{}) << kind;
    EXPECT_LE(double(s.refs.size()), o.max_refs * double(t.size())) << kind;
    if (std::string(kind) == "tilted") {
      EXPECT_GT(s.refs.size(), t.size());
      EXPECT_LT(sah(s, o.cost), 0.95 * sah(build(t, "sah", o), o.cost));
    }
  }
}

// With a price no spatial split can pay, the layer leaves the object search alone.
TEST(Sbvh, UnaffordableSplitsGiveTheSahTree) {
  const auto t = scene("tilted", 3000);
  BuildOptions o = options();
  o.spatial_price = 1e6;
  o.final_treelet = 0;
  EXPECT_TRUE(build(t, "sbvh", o) == build(t, "sah", o));
}

TEST(Sbvh, CapHoldsAndPriceRations) {
  const auto t = scene("tilted", 3000);
  BuildOptions o = options();
  o.max_refs = 0;
  o.spatial_price = 0;
  const Bvh free = build(t, "sbvh", o);
  o.spatial_price = 10;
  const Bvh dear = build(t, "sbvh", o);
  EXPECT_LT(dear.refs.size(), free.refs.size());
  o.spatial_price = 0;
  o.max_refs = 1.05;
  const Bvh capped = build(t, "sbvh", o);
  EXPECT_LE(double(capped.refs.size()), 1.05 * double(t.size()));
  EXPECT_EQ(validate(capped, t), std::vector<std::string>{});
}

TEST(Sbvh, SameTreeForOneAndTwoThreads) {
  // Over 32768 references, so that the spatial bins of the root are binned in parallel chunks.
  const auto t = scene("tilted", 40000);
  EXPECT_TRUE(build(t, "sbvh", options(1)) == build(t, "sbvh", options(2)));
}

}  // namespace
}  // namespace epobvh
