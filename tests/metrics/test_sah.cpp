// The SAH and the tree statistics on trees small enough to work out by hand, and the SAH's
// meaning checked by shooting random lines.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "epobvh/metrics/sah.h"

namespace epobvh {
namespace {

BvhNode inner(Vec3f lo, Vec3f hi, std::uint32_t first_child) {
  return {Boxf(lo, hi), first_child, 0};
}
BvhNode leaf(Vec3f lo, Vec3f hi, std::uint32_t first_ref, std::uint32_t count) {
  return {Boxf(lo, hi), first_ref, count};
}

// Three triangles, each in a unit cube: [0,1]^3, [2,3]x[0,1]x[0,1] and [2,3]x[0,1]x[2,3]. A unit
// cube has area 6.
//
//   node 0  inner  [0,3]x[0,1]x[0,3]  extents 3,1,3: A = 2 (3*1 + 1*3 + 3*3) = 30
//   node 1  leaf   [0,1]^3            1 triangle,   A = 6
//   node 2  inner  [2,3]x[0,1]x[0,3]  extents 1,1,3: A = 2 (1*1 + 1*3 + 3*1) = 14
//   node 3  leaf   [2,3]x[0,1]x[0,1]  1 triangle,   A = 6
//   node 4  leaf   [2,3]x[0,1]x[2,3]  1 triangle,   A = 6
//
// SAH = (c_t (30 + 14) + c_i (6 + 6 + 6)) / 30; with c_t = 1.2, c_i = 1: (52.8 + 18) / 30 = 2.36.
Bvh three_leaves() {
  Bvh b;
  b.nodes = {inner({0, 0, 0}, {3, 1, 3}, 1), leaf({0, 0, 0}, {1, 1, 1}, 0, 1),
             inner({2, 0, 0}, {3, 1, 3}, 3), leaf({2, 0, 0}, {3, 1, 1}, 1, 1),
             leaf({2, 0, 2}, {3, 1, 3}, 2, 1)};
  b.refs = {0, 1, 2};
  b.triangle_count = 3;
  return b;
}

// The same triangles with node 2 as one leaf of two: SAH = (1.2 * 30 + 1 * 6 + 2 * 14) / 30
// = 70 / 30.
Bvh two_leaves() {
  Bvh b;
  b.nodes = {inner({0, 0, 0}, {3, 1, 3}, 1), leaf({0, 0, 0}, {1, 1, 1}, 0, 1),
             leaf({2, 0, 0}, {3, 1, 3}, 1, 2)};
  b.refs = {0, 1, 2};
  b.triangle_count = 3;
  return b;
}

TEST(Sah, HandComputedTrees) {
  EXPECT_NEAR(sah(three_leaves(), {1.2, 1.0}), 2.36, 1e-12);
  EXPECT_NEAR(sah(two_leaves(), {1.2, 1.0}), 70.0 / 30.0, 1e-12);
  // c_t = 1, c_i = 2: (44 + 2 * 18) / 30.
  EXPECT_NEAR(sah(three_leaves(), {1.0, 2.0}), 80.0 / 30.0, 1e-12);
  // One leaf of three: c_i * 3 * A / A.
  Bvh one;
  one.nodes = {leaf({0, 0, 0}, {3, 1, 3}, 0, 3)};
  one.refs = {0, 1, 2};
  one.triangle_count = 3;
  EXPECT_NEAR(sah(one, {1.2, 1.0}), 3.0, 1e-12);
  // A root of zero area (all triangles on one point) costs its own test.
  one.nodes[0].bounds = Boxf({1, 1, 1}, {1, 1, 1});
  EXPECT_EQ(sah(one, {1.2, 1.0}), 3.0);
}

TEST(Sah, TreeStatsCountsAndHistogram) {
  const TreeStats s = tree_stats(three_leaves(), {1.2, 1.0});
  EXPECT_NEAR(s.sah, 2.36, 1e-12);
  EXPECT_EQ(s.nodes, 5u);
  EXPECT_EQ(s.inner, 2u);
  EXPECT_EQ(s.leaves, 3u);
  EXPECT_EQ(s.refs, 3u);
  EXPECT_EQ(s.max_depth, 2u);
  EXPECT_NEAR(s.mean_leaf_depth, (1 + 2 + 2) / 3.0, 1e-12);
  EXPECT_EQ(s.leaf_sizes, (std::vector<std::uint64_t>{0, 3}));

  const TreeStats t = tree_stats(two_leaves(), {1.2, 1.0});
  EXPECT_EQ(t.nodes, 3u);
  EXPECT_EQ(t.inner, 1u);
  EXPECT_EQ(t.leaves, 2u);
  EXPECT_EQ(t.max_depth, 1u);
  EXPECT_NEAR(t.mean_leaf_depth, 1.0, 1e-12);
  EXPECT_EQ(t.leaf_sizes, (std::vector<std::uint64_t>{0, 1, 1}));
}

// By depth, from the node table above: depth 0 the root, 1.2 * 30 / 30; depth 1 node 2 inner
// (1.2 * 14 / 30) and node 1 a leaf (6 / 30); depth 2 the two leaves (12 / 30).
TEST(Sah, ByDepthIsTheHandComputedSplit) {
  const TreeStats s = tree_stats(three_leaves(), {1.2, 1.0});
  ASSERT_EQ(s.sah_by_depth.size(), 3u);
  EXPECT_NEAR(s.sah_by_depth[0].inner, 1.2, 1e-12);
  EXPECT_EQ(s.sah_by_depth[0].leaves, 0.0);
  EXPECT_NEAR(s.sah_by_depth[1].inner, 1.2 * 14 / 30, 1e-12);
  EXPECT_NEAR(s.sah_by_depth[1].leaves, 6.0 / 30, 1e-12);
  EXPECT_EQ(s.sah_by_depth[2].inner, 0.0);
  EXPECT_NEAR(s.sah_by_depth[2].leaves, 12.0 / 30, 1e-12);
}

// Whether the infinite line o + t d meets box b (slabs).
bool line_hits(const Vec3d& o, const Vec3d& d, const Boxf& b) {
  double t0 = -INFINITY, t1 = INFINITY;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0) {
      if (o[a] < b.lo[a] || o[a] > b.hi[a]) return false;
      continue;
    }
    const double u = (b.lo[a] - o[a]) / d[a], v = (b.hi[a] - o[a]) / d[a];
    t0 = std::max(t0, std::min(u, v));
    t1 = std::min(t1, std::max(u, v));
  }
  return t0 <= t1;
}

// The SAH is the expected cost of a random line through the root (the probability that it meets
// a convex node is A(n) / A(root), Cauchy-Crofton): isotropic lines, uniform over the plane
// perpendicular to their direction, kept when they meet the root.
TEST(Sah, IsTheExpectedCostOfRandomLines) {
  const Bvh b = three_leaves();
  const CostConstants cost{1.2, 1.0};
  std::mt19937_64 gen(7);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> u(-3, 3);
  const Vec3d centre(1.5, 0.5, 1.5);
  double total = 0;
  int lines = 0;
  while (lines < 100000) {
    const Vec3d d = normalize(Vec3d(normal(gen), normal(gen), normal(gen)));
    const Vec3d any = std::abs(d.x) < 0.9 ? Vec3d(1, 0, 0) : Vec3d(0, 1, 0);
    const Vec3d e1 = normalize(cross(d, any)), e2 = cross(d, e1);
    const Vec3d o = centre + e1 * u(gen) + e2 * u(gen);  // the root fits in radius 2.2
    if (!line_hits(o, d, b.root().bounds)) continue;
    ++lines;
    for (const BvhNode& n : b.nodes)
      if (line_hits(o, d, n.bounds)) total += n.is_leaf() ? cost.c_i * n.count : cost.c_t;
  }
  EXPECT_NEAR(total / lines, sah(b, cost), 0.01 * sah(b, cost));
}

}  // namespace
}  // namespace epobvh
