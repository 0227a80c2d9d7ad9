// Exact EPO against hand-derived trees and against a brute force over all (node, triangle) pairs.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "epobvh/builder/build.h"
#include "epobvh/core/error.h"
#include "epobvh/core/parallel.h"
#include "epobvh/core/scene_io.h"
#include "epobvh/metrics/epo.h"
#include "epobvh/metrics/predictor.h"
#include "test_epo_util.h"
#include "test_support.h"

namespace epobvh {
namespace {

BvhNode leaf(Boxf b, std::uint32_t index, std::uint32_t count) { return {b, index, count}; }
BvhNode inner(Boxf b, std::uint32_t left) { return {b, left, 0}; }
Boxf box(Vec3f lo, Vec3f hi) { return {lo, hi}; }

Boxf bounds_of(const std::vector<Triangle>& tris) {
  Boxf b;
  for (const Triangle& t : tris) b.extend(t.bounds());
  return b;
}

// The triangles of the hand-derived cases. A lies in z = 0 (area 8), B crosses it (area √5),
// C is far away (area 2).
const Triangle kA{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}};
const Triangle kB{{2, 0, -1}, {4, 1, -1}, {4, 1, 1}};
const Triangle kC{{10, 0, 0}, {12, 0, 0}, {10, 2, 0}};

TEST(EpoHandDerived, OneLeafHoldingEverythingIsZero) {
  const std::vector<Triangle> tris = test::random_scene(50, 3);
  Bvh bvh;
  bvh.triangle_count = 50;
  bvh.nodes = {leaf(bounds_of(tris), 0, 50)};
  for (std::uint32_t i = 0; i < 50; ++i) bvh.refs.push_back(i);
  EXPECT_EQ(epo(bvh, tris).epo, 0.0);
}

TEST(EpoHandDerived, TwoLeavesWithDisjointBoxesGiveZero) {
  const std::vector<Triangle> tris = {kA, kC};
  Bvh bvh;
  bvh.triangle_count = 2;
  bvh.nodes = {inner(bounds_of(tris), 1), leaf(kA.bounds(), 0, 1), leaf(kC.bounds(), 1, 1)};
  bvh.refs = {0, 1};
  EXPECT_EQ(epo(bvh, tris).epo, 0.0);
}

// B's leaf box [2,4]x[0,1]x[-1,1] holds the part of A with 2 <= x <= 4, y <= 1, x + y <= 4:
// the integral of (2 - y) over y in [0, 1] = 1.5. A's leaf box (flat, z = 0) meets B in a
// segment only. So EPO = c_i * 1 * 1.5 / (8 + √5).
TEST(EpoHandDerived, TwoLeavesOverlappingAKnownPiece) {
  const std::vector<Triangle> tris = {kA, kB};
  Bvh bvh;
  bvh.triangle_count = 2;
  bvh.nodes = {inner(bounds_of(tris), 1), leaf(kA.bounds(), 0, 1), leaf(kB.bounds(), 1, 1)};
  bvh.refs = {0, 1};
  const EpoResult r = epo(bvh, tris, {CostConstants{1.2, 2.0}});
  EXPECT_NEAR(r.epo, 2.0 * 1.5 / (8 + std::sqrt(5.0)), 1e-12);
  EXPECT_NEAR(r.node_area[2], 1.5, 1e-12);
  EXPECT_EQ(r.node_area[0], 0.0);
  EXPECT_EQ(r.node_area[1], 0.0);
  EXPECT_EQ(r.inner, 0.0);
}

// After a spatial split, A is referenced by two leaves whose boxes overlap and each hold more of
// A than their own fragment; A is in Q of both (any reference counts), so nothing overlaps.
TEST(EpoHandDerived, SplitTriangleIsInQOfEveryLeafReferencingIt) {
  const std::vector<Triangle> tris = {kA, kC};
  Bvh bvh;
  bvh.triangle_count = 2;
  bvh.nodes = {inner(bounds_of(tris), 1), inner(kA.bounds(), 3), leaf(kC.bounds(), 2, 1),
               leaf(box({0, 0, 0}, {2, 4, 0}), 0, 1), leaf(box({0, 0, 0}, {4, 2, 0}), 1, 1)};
  bvh.refs = {0, 0, 1};
  EXPECT_EQ(epo(bvh, tris).epo, 0.0);
  EXPECT_EQ(test::brute_force_epo(bvh, tris, {}), 0.0);
}

// The worked example of docs/metrics.md: root -> (L1: A, N2 -> (L2: B, L3: C)).
struct WorkedExample {
  std::vector<Triangle> tris = {kA, kB, kC};
  Bvh bvh;
  WorkedExample() {
    bvh.triangle_count = 3;
    bvh.nodes = {inner(box({0, 0, -1}, {12, 4, 1}), 1), leaf(box({0, 0, 0}, {4, 4, 0}), 0, 1),
                 inner(box({2, 0, -1}, {12, 2, 1}), 3), leaf(box({2, 0, -1}, {4, 1, 1}), 1, 1),
                 leaf(box({10, 0, 0}, {12, 2, 0}), 2, 1)};
    bvh.refs = {0, 1, 2};
  }
};

TEST(EpoWorkedExample, MatchesTheNumbersInTheDocs) {
  const WorkedExample ex;
  const MetricsReport m = metrics_report(ex.bvh, ex.tris);
  const double a_p = 10 + std::sqrt(5.0);
  // N2 holds the part of A with x >= 2, y <= 2: the integral of (2 - y) over [0, 2] = 2.
  EXPECT_NEAR(m.epo.node_area[2], 2.0, 1e-12);
  EXPECT_NEAR(m.epo.node_area[3], 1.5, 1e-12);
  EXPECT_NEAR(m.epo.inner, 1.2 * 2.0 / a_p, 1e-12);
  EXPECT_NEAR(m.epo.leaves, 1.5 / a_p, 1e-12);
  EXPECT_NEAR(m.epo.epo, 3.9 / a_p, 1e-12);
  EXPECT_NEAR(m.epo.epo, 0.318730, 1e-6);  // as printed in docs/metrics.md
  ASSERT_EQ(m.epo.by_depth.size(), 3u);
  EXPECT_NEAR(m.epo.by_depth[1].inner, 2.4 / a_p, 1e-12);
  EXPECT_NEAR(m.epo.by_depth[2].leaves, 1.5 / a_p, 1e-12);
  // SAH = (1.2 * (160 + 88) + 32 + 16 + 8) / 160.
  EXPECT_NEAR(m.stats.sah, 2.21, 1e-12);
  EXPECT_NEAR(m.predictor, 0.29 * 2.21 + 0.71 * 3.9 / a_p, 1e-12);
  EXPECT_NEAR(m.predictor, 0.867198, 1e-6);
  ASSERT_EQ(m.epo.worst.size(), 2u);
  EXPECT_EQ(m.epo.worst[0].node, 2u);  // 2.4 / A_P before 1.5 / A_P
  EXPECT_EQ(m.epo.worst[0].overlapping, 1u);
  ASSERT_EQ(m.epo.worst[0].triangles.size(), 1u);
  EXPECT_EQ(m.epo.worst[0].triangles[0].triangle, 0u);
  EXPECT_NEAR(m.epo.worst[0].triangles[0].area, 2.0, 1e-12);
  EXPECT_EQ(m.epo.worst[1].node, 3u);
}

TEST(EpoBreakdown, CsvListsEveryNodeAndSumsToEpo) {
  const std::vector<Triangle> tris = test::random_scene(300, 5);
  const Bvh bvh = test::median_tree(tris, 2);
  const EpoResult r = epo(bvh, tris);
  test::TempDir dir;
  write_epo_breakdown(dir.file("nodes.csv"), bvh, r);
  std::ifstream in(dir.file("nodes.csv"));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "node,depth,kind,lo_x,lo_y,lo_z,hi_x,hi_y,hi_z,c_n,area,contribution");
  std::size_t rows = 0;
  double sum = 0;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string field[12];
    for (std::string& f : field) std::getline(ss, f, ',');
    EXPECT_EQ(std::stoul(field[0]), rows);
    EXPECT_EQ(field[2], bvh.nodes[rows].is_leaf() ? "leaf" : "inner");
    EXPECT_EQ(std::stof(field[3]), bvh.nodes[rows].bounds.lo.x);
    EXPECT_EQ(std::stod(field[10]), r.node_area[rows]);
    sum += std::stod(field[11]);
    ++rows;
  }
  EXPECT_EQ(rows, bvh.nodes.size());
  EXPECT_NEAR(sum, test::brute_force_epo(bvh, tris, {}), 1e-9 * sum);
  EXPECT_THROW(write_epo_breakdown(dir.file("no/such/dir.csv"), bvh, r), InputError);
}

TEST(EpoBruteForce, MedianTreesOfRandomScenes) {
  for (std::uint64_t seed : {1, 2, 3}) {
    for (std::uint32_t max_leaf : {1u, 3u}) {
      const std::vector<Triangle> tris = test::random_scene(400, seed);
      const Bvh bvh = test::median_tree(tris, max_leaf);
      const CostConstants cost{1.5, 0.7};
      const double expected = test::brute_force_epo(bvh, tris, cost);
      ASSERT_GT(expected, 0.0);
      EXPECT_NEAR(epo(bvh, tris, {cost}).epo, expected, 1e-9 * expected)
          << "seed " << seed << " max_leaf " << max_leaf;
    }
  }
}

// References added to other leaves (as spatial splits make) and boxes that stick out of their
// parent's (which forbid pruning by the parent's piece).
TEST(EpoBruteForce, DuplicatedReferencesAndLooseBoxes) {
  const std::vector<Triangle> tris = test::random_scene(400, 7);
  Bvh bvh = test::median_tree(tris, 2);
  test::Rng rng(11);
  for (std::uint32_t n = 0; n < bvh.nodes.size(); ++n) {
    BvhNode& node = bvh.nodes[n];
    if (node.is_leaf() && n % 3 == 0) {
      std::vector<std::uint32_t> refs(bvh.refs.begin() + node.index,
                                      bvh.refs.begin() + node.index + node.count);
      refs.push_back(std::uint32_t(rng.next() % tris.size()));
      node.index = std::uint32_t(bvh.refs.size());
      node.count = std::uint32_t(refs.size());
      bvh.refs.insert(bvh.refs.end(), refs.begin(), refs.end());
    }
    if (n % 5 == 4) node.bounds.hi += Vec3f(0.05f);
  }
  const double expected = test::brute_force_epo(bvh, tris, {});
  EXPECT_NEAR(epo(bvh, tris).epo, expected, 1e-9 * expected);
}

TEST(EpoBruteForce, EveryBuilder) {
  const std::vector<Triangle> tris = test::random_scene(500, 9);
  BuildOptions options;
  options.threads = 1;
  std::vector<Triangle> nondegenerate;
  for (const Triangle& t : tris)
    if (t.area() > 0) nondegenerate.push_back(t);
  for (const BuilderInfo& b : builders()) {
    const Bvh bvh = build(nondegenerate, b.name, options);
    const double expected = test::brute_force_epo(bvh, nondegenerate, options.cost);
    EXPECT_NEAR(epo(bvh, nondegenerate).epo, expected, 1e-9 * expected) << b.name;
  }
}

TEST(EpoDeterminism, SameBitsForAnyThreadCount) {
  const std::vector<Triangle> tris = test::random_scene(6000, 13);
  const Bvh bvh = test::median_tree(tris, 4);
  EpoResult one, two;
  {
    ThreadLimit limit(1);
    one = epo(bvh, tris);
  }
  {
    ThreadLimit limit(2);
    two = epo(bvh, tris);
  }
  EXPECT_EQ(std::memcmp(&one.epo, &two.epo, sizeof(double)), 0);
  EXPECT_TRUE(one.node_area == two.node_area);
  ASSERT_EQ(one.worst.size(), two.worst.size());
  for (std::size_t i = 0; i < one.worst.size(); ++i) {
    EXPECT_EQ(one.worst[i].node, two.worst[i].node);
    EXPECT_EQ(one.worst[i].overlapping, two.worst[i].overlapping);
  }
}

// The worst nodes are the largest C_n * area / A_P, with their overlapping triangles recounted
// here by clipping every triangle outside Q(n).
TEST(EpoWorst, LargestContributionsAndTheirTriangles) {
  const std::vector<Triangle> tris = test::random_scene(600, 17);
  const Bvh bvh = test::median_tree(tris, 2);
  const EpoResult r = epo(bvh, tris, {CostConstants{}, 3, 4});
  ASSERT_EQ(r.worst.size(), 3u);
  double best = 0;
  for (std::uint32_t n = 0; n < bvh.nodes.size(); ++n)
    best = std::max(best, epo_node_cost(bvh.nodes[n], r.cost) * r.node_area[n]);
  EXPECT_EQ(r.worst[0].contribution, best / r.surface_area);
  EXPECT_GE(r.worst[0].contribution, r.worst[1].contribution);
  EXPECT_GE(r.worst[1].contribution, r.worst[2].contribution);

  const EpoNode& w = r.worst[0];
  std::set<std::uint32_t> q;
  std::function<void(std::uint32_t)> gather = [&](std::uint32_t n) {
    const BvhNode& node = bvh.nodes[n];
    if (node.is_leaf()) {
      q.insert(bvh.refs.begin() + node.index, bvh.refs.begin() + node.index + node.count);
    } else {
      gather(node.left());
      gather(node.right());
    }
  };
  gather(w.node);
  std::uint64_t count = 0;
  double largest = 0;
  for (std::uint32_t t = 0; t < tris.size(); ++t) {
    const double a = clipped_area(tris[t], Boxd(w.bounds));
    if (!q.count(t) && tris[t].area() > 0 && a > 0) {
      ++count;
      largest = std::max(largest, a);
    }
  }
  EXPECT_EQ(w.overlapping, count);
  ASSERT_FALSE(w.triangles.empty());
  EXPECT_EQ(w.triangles[0].area, largest);
  EXPECT_LE(w.triangles.size(), 4u);
}

TEST(EpoInput, RejectsTreesThatDoNotFit) {
  const std::vector<Triangle> tris = {kA, kC};
  Bvh bvh;
  bvh.triangle_count = 2;
  bvh.nodes = {inner(bounds_of(tris), 1), leaf(kA.bounds(), 0, 1), leaf(kC.bounds(), 1, 1)};
  bvh.refs = {0, 1};
  EXPECT_THROW(epo(bvh, {kA}), InputError);  // built for another scene
  Bvh bad = bvh;
  bad.refs[1] = 5;
  EXPECT_THROW(epo(bad, tris), InputError);
  bad = bvh;
  bad.nodes[0].index = 0;  // its own child
  EXPECT_THROW(epo(bad, tris), InputError);
  bad = bvh;
  bad.nodes[2].count = 4;  // past the end of refs
  EXPECT_THROW(epo(bad, tris), InputError);
}

TEST(EpoPredictor, BlendsSahAndEpo) {
  EXPECT_DOUBLE_EQ(predictor(40.0, 4.0, 0.0), 40.0);
  EXPECT_DOUBLE_EQ(predictor(40.0, 4.0, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(predictor(40.0, 4.0, 0.25), 31.0);
  EXPECT_THROW(predictor(40.0, 4.0, 1.5), InputError);
  EXPECT_THROW(predictor(40.0, 4.0, std::nan("")), InputError);
  const WorkedExample ex;
  EXPECT_THROW(metrics_report(ex.bvh, ex.tris, {CostConstants{}, -0.1}), InputError);
}

// Embree MEDIUM on a shared scene lands near the figure in REFERENCES.md (built there by an
// independent tool), within what Embree's own run-to-run tree differences allow.
TEST(EpoSharedScene, SponzaEmbreeMediumNearTheReference) {
  EPOBVH_REQUIRE_SHARED_SCENE(path, "sponza_dabrovic.ply.gz");
  LoadOptions load;
  load.keep_degenerate = true;
  const Scene scene = load_scene(path, load);
  BuildOptions options;
  options.threads = 1;
  const Bvh bvh = build(scene.triangles, "embree-medium", options);
  EXPECT_NEAR(epo(bvh, scene.triangles).epo, 9.454, 0.005 * 9.454);
}

}  // namespace
}  // namespace epobvh
