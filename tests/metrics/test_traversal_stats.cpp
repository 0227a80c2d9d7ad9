// The per-ray-type statistics and the oracle cost against values worked out by hand.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "epobvh/core/validate.h"
#include "epobvh/metrics/ray_stats.h"
#include "epobvh/metrics/trace.h"

namespace epobvh {
namespace {

TEST(RayStats, MeanDeviationPercentilesAndLcvByHand) {
  RaySet set;
  set.kind = RayKind::diffuse;
  TraceCounts c;
  c.counts = {{1, 0, 0}, {2, 1, 1}, {3, 2, 0}, {4, 5, 1}};
  c.t = {1.0f, std::numeric_limits<float>::infinity(), 2.0f, 3.0f};
  c.seconds = 2e-6;
  const RayTypeStats s = ray_stats(set, c, CostConstants{1.2, 1.0});
  // m = 1.2 * inner + tris = {1.2, 3.4, 3.6, 5.8}: mean 3.5, deviations +-2.3 and +-0.1.
  EXPECT_EQ(s.rays, 4u);
  EXPECT_EQ(s.hits, 3u);
  EXPECT_NEAR(s.mean_cost, 3.5, 1e-12);
  EXPECT_NEAR(s.stddev_cost, std::sqrt((2 * 2.3 * 2.3 + 2 * 0.01) / 4), 1e-12);
  EXPECT_NEAR(s.p50_cost, 3.4, 1e-12);  // nearest rank: the 2nd of 4
  EXPECT_NEAR(s.p90_cost, 5.8, 1e-12);
  EXPECT_NEAR(s.p99_cost, 5.8, 1e-12);
  EXPECT_DOUBLE_EQ(s.mean_inner, 2.5);
  EXPECT_DOUBLE_EQ(s.mean_leaves, 2.0);
  EXPECT_DOUBLE_EQ(s.mean_tris, 0.5);
  // Leaves {0, 1, 2, 5}: mean 2, squared deviations 4 + 1 + 0 + 9.
  EXPECT_NEAR(s.lcv, std::sqrt(14.0 / 4), 1e-12);
  EXPECT_NEAR(s.mrays_per_second, 2.0, 1e-9);
  EXPECT_TRUE(std::isnan(s.embree_agreement));
  // Rays 0, 2, 3 hit: leaves {0, 2, 5}, tris {0, 0, 1}; ray 1 misses: 1 leaf, 1 tri.
  EXPECT_DOUBLE_EQ(s.mean_leaves_hit, 7.0 / 3);
  EXPECT_DOUBLE_EQ(s.mean_tris_hit, 1.0 / 3);
  EXPECT_DOUBLE_EQ(s.mean_leaves_miss, 1.0);
  EXPECT_DOUBLE_EQ(s.mean_tris_miss, 1.0);
}

TEST(RayStats, NoMissesLeaveTheMissMeansUndefined) {
  RaySet set;
  TraceCounts c;
  c.counts = {{1, 1, 1}};
  c.t = {1.0f};
  const RayTypeStats s = ray_stats(set, c, CostConstants{});
  EXPECT_DOUBLE_EQ(s.mean_tris_hit, 1.0);
  EXPECT_TRUE(std::isnan(s.mean_tris_miss));
  EXPECT_TRUE(std::isnan(s.mean_leaves_miss));
}

// The root's left child is entered first (t = 1) but holds only a miss (LL, z in [0, 0.5]) and a
// far triangle (LR, z = 8); the right leaf, entered at t = 2, holds the hit at z = 1.5. The
// traversal tests LL, LR (hit at t = 9), then the right leaf (hit at t = 2.5): 2 inner nodes,
// 3 leaves, 3 triangles, m = 5.4. Knowing t = 2.5 from the start culls LR (entry 8): m = 4.4.
TEST(OracleCost, KnowingTheHitDistanceCullsTheNodeBeyondIt) {
  const std::vector<Triangle> tris = {{{2, 2, 0.25f}, {3, 2, 0.25f}, {2, 3, 0.25f}},
                                      {{0, 0, 8}, {1, 0, 8}, {0, 1, 8}},
                                      {{0, 0, 1.5f}, {1, 0, 1.5f}, {0, 1, 1.5f}}};
  Bvh bvh;
  bvh.triangle_count = 3;
  bvh.refs = {0, 1, 2};
  bvh.nodes = {{Boxf({0, 0, 0}, {3, 3, 8}), 1, 0},     // root: children 1, 2
               {Boxf({0, 0, 0}, {3, 3, 8}), 3, 0},     // left: children 3, 4
               {Boxf({0, 0, 1}, {1, 1, 2}), 2, 1},     // right leaf: triangle 2
               {Boxf({0, 0, 0}, {3, 3, 0.5f}), 0, 1},  // LL: triangle 0, beside the ray
               {Boxf({0, 0, 7}, {1, 1, 8}), 1, 1}};    // LR: triangle 1
  ASSERT_TRUE(validate(bvh, tris).empty());
  const Traverser tree(bvh, tris);
  RaySet set;
  set.kind = RayKind::diffuse;
  set.rays = {{{0.2f, 0.2f, -1}, 0.0f, {0, 0, 1}, std::numeric_limits<float>::infinity()}};
  const TraceCounts counts = trace(tree, set);
  EXPECT_EQ(counts.counts[0], (RayCounts{2, 3, 3}));
  EXPECT_EQ(counts.t[0], 2.5f);
  const CostConstants cost{1.2, 1.0};
  EXPECT_NEAR(counts.counts[0].cost(cost), 5.4, 1e-12);
  EXPECT_NEAR(oracle_cost(tree, set, counts, cost), 4.4, 1e-12);
}

}  // namespace
}  // namespace epobvh
