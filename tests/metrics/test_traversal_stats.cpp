// The per-ray-type statistics against values worked out by hand.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "epobvh/metrics/ray_stats.h"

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
}

}  // namespace
}  // namespace epobvh
