// The counting kernel: exact counts on a hand-built tree with hand-traced rays, hits equal to a
// brute-force search over all triangles, watertightness on closed meshes, thread independence.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "epobvh/core/error.h"
#include "epobvh/core/validate.h"
#include "epobvh/metrics/ray_stats.h"
#include "epobvh/metrics/traversal.h"
#include "epobvh/metrics/watertight.h"
#include "test_traversal_support.h"

namespace epobvh {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

Ray make_ray(Vec3f o, Vec3f d, float tmax = kInf) { return {o, 0.0f, d, tmax}; }

// Root over two leaves of two triangles each: the left leaf holds the planes z = 0 and z = 1, the
// right leaf z = 3 and z = 4, all the triangle (0,0) (1,0) (0,1) in x, y.
class ThreeNodeTree : public ::testing::Test {
 protected:
  void SetUp() override {
    for (float z : {0.0f, 1.0f, 3.0f, 4.0f}) tris.push_back({{0, 0, z}, {1, 0, z}, {0, 1, z}});
    bvh.triangle_count = 4;
    bvh.refs = {0, 1, 2, 3};
    bvh.nodes.resize(3);
    bvh.nodes[0] = {Boxf({0, 0, 0}, {1, 1, 4}), 1, 0};
    bvh.nodes[1] = {Boxf({0, 0, 0}, {1, 1, 1}), 0, 2};
    bvh.nodes[2] = {Boxf({0, 0, 3}, {1, 1, 4}), 2, 2};
    ASSERT_TRUE(validate(bvh, tris).empty());
  }
  void expect(const Ray& r, bool any, RayCounts want, std::uint32_t tri, float t) {
    const Traverser tree(bvh, tris);
    RayCounts got;
    const Hit h = any ? tree.occluded(r, got) : tree.intersect(r, got);
    EXPECT_EQ(got.inner, want.inner);
    EXPECT_EQ(got.leaves, want.leaves);
    EXPECT_EQ(got.tris, want.tris);
    EXPECT_EQ(h.triangle, tri);
    EXPECT_EQ(h.t, t);
  }
  std::vector<Triangle> tris;
  Bvh bvh;
};

TEST_F(ThreeNodeTree, NearerLeftChildHitCullsTheRightOne) {
  // Enters the left box at t = 1, the right at t = 4; T0 hit at 1 culls the right leaf.
  expect(make_ray({0.2f, 0.2f, -1}, {0, 0, 1}), false, {1, 1, 2}, 0, 1.0f);
}

TEST_F(ThreeNodeTree, NearerRightChildIsVisitedFirst) {
  // From above: the right box is entered at t = 1 and its z = 4 triangle is hit there.
  expect(make_ray({0.2f, 0.2f, 5}, {0, 0, -1}), false, {1, 1, 2}, 3, 1.0f);
}

TEST_F(ThreeNodeTree, BoxBehindTheOriginIsNotVisited) {
  expect(make_ray({0.2f, 0.2f, 2}, {0, 0, 1}), false, {1, 1, 2}, 2, 1.0f);
}

TEST_F(ThreeNodeTree, OriginInsideALeafBox) {
  // z = 0 lies behind the origin, z = 1 is hit at 0.5; the right box (entry 2.5) is culled.
  expect(make_ray({0.2f, 0.2f, 0.5f}, {0, 0, 1}), false, {1, 1, 2}, 1, 0.5f);
}

TEST_F(ThreeNodeTree, MissingAllTrianglesVisitsBothLeaves) {
  // Inside both boxes but beyond the hypotenuse x + y = 1 of every triangle.
  expect(make_ray({0.9f, 0.9f, -1}, {0, 0, 1}), false, {1, 2, 4}, UINT32_MAX, kInf);
  expect(make_ray({0.9f, 0.9f, -1}, {0, 0, 1}), true, {1, 2, 4}, UINT32_MAX, kInf);
}

TEST_F(ThreeNodeTree, MissingTheRootCountsNothing) {
  expect(make_ray({5, 5, 5}, {1, 0, 0}), false, {0, 0, 0}, UINT32_MAX, kInf);
}

TEST_F(ThreeNodeTree, AnyHitStopsAtTheFirstTriangle) {
  expect(make_ray({0.2f, 0.2f, -1}, {0, 0, 1}), true, {1, 1, 1}, 0, 1.0f);
}

TEST_F(ThreeNodeTree, MaximumDistanceCullsChildren) {
  // From inside the root between the leaves: the left box lies behind, and tmax = 1 ends the
  // segment before the right box (entry 1.5). The root is visited, nothing else.
  expect(make_ray({0.2f, 0.2f, 1.5f}, {0, 0, 1}, 1.0f), false, {1, 0, 0}, UINT32_MAX, kInf);
}

// The nearest hit over all triangles with the same triangle test: the traversal must neither
// miss a triangle nor stop early.
Hit brute_force(const std::vector<Triangle>& tris, const Ray& r) {
  const WatertightRay wt(r);
  Hit best;
  for (std::uint32_t i = 0; i < tris.size(); ++i) {
    const float t = watertight_hit(wt, tris[i], r.tmin, r.tmax);
    if (t < best.t) best = {t, i};
  }
  return best;
}

std::vector<Ray> random_rays(int n, std::uint64_t seed, float tmax = kInf) {
  test::TestRng rng{seed};
  std::vector<Ray> rays;
  for (int i = 0; i < n; ++i) {
    Vec3f d = rng.point(-1, 1);
    if (dot(d, d) < 1e-4f) d = {0, 0, 1};
    // Some rays along the axes, to exercise zero direction components in the slab test.
    if (i % 10 == 0) d = Vec3f{0, 0, 0}, (&d.x)[i % 3] = (i % 20 == 0) ? 1.0f : -1.0f;
    rays.push_back(make_ray(rng.point(-0.95f, 0.95f), normalize(d), tmax));
  }
  return rays;
}

TEST(Traversal, ClosestHitsEqualBruteForce) {
  const std::vector<Triangle> tris = test::soup_in_box(400, 7);
  for (std::uint32_t leaf : {1u, 4u}) {
    const Bvh bvh = test::median_tree(tris, leaf);
    ASSERT_TRUE(validate(bvh, tris).empty());
    const Traverser tree(bvh, tris);
    int hits = 0;
    for (const Ray& r : random_rays(3000, 11)) {
      RayCounts c;
      const Hit got = tree.intersect(r, c), want = brute_force(tris, r);
      ASSERT_EQ(got.t, want.t);
      hits += got.hit();
      EXPECT_LE(c.tris, tris.size());
    }
    EXPECT_EQ(hits, 3000);  // every ray starts inside the closed box
  }
}

TEST(Traversal, AnyHitAgreesWithBruteForceOnOcclusion) {
  const std::vector<Triangle> tris = test::soup_in_box(400, 8);
  const Traverser tree(test::median_tree(tris), tris);
  int occluded = 0;
  for (const Ray& r : random_rays(3000, 12, 0.3f)) {
    RayCounts c;
    const Hit got = tree.occluded(r, c);
    ASSERT_EQ(got.hit(), brute_force(tris, r).hit());
    if (got.hit()) {
      EXPECT_LE(got.t, r.tmax);
    }
    occluded += got.hit();
  }
  EXPECT_GT(occluded, 300);
  EXPECT_LT(occluded, 2700);
}

TEST(Traversal, ClosedMeshDoesNotLeakThroughEdgesOrBoxRounding) {
  // Rays from inside a closed box aimed exactly at its edges and corners (where two or three
  // triangles and the leaf boxes' faces meet) must hit it; a leak would be a miss.
  std::vector<Triangle> tris = test::closed_box({-1, -1, -1}, {1, 1, 1});
  const Traverser tree(test::median_tree(tris, 1), tris);
  test::TestRng rng{3};
  int n = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3f o = rng.point(-0.9f, 0.9f);
    // A random point on a random edge or diagonal of a face.
    Vec3f p = {rng.uniform() < 0.5f ? -1.0f : 1.0f, rng.uniform() < 0.5f ? -1.0f : 1.0f,
               rng.uniform(-1, 1)};
    if (i % 3 == 1) p = {p.x, p.z, p.y};
    if (i % 3 == 2) p = {p.z, p.x, p.y};
    if (i % 7 == 0) p = {p.x, p.y, p.x * p.y};  // a face corner
    RayCounts c;
    n += tree.intersect(make_ray(o, p - o), c).hit();
  }
  EXPECT_EQ(n, 2000);
}

TEST(Traversal, DegenerateTrianglesAreNeverHit) {
  // Two identical corners or a point: the projected area is exactly zero in every frame.
  const std::vector<Triangle> tris = {{{0, 0, 0}, {0, 0, 0}, {1, 1, 0}},
                                      {{0.5f, 0.5f, 0}, {0.5f, 0.5f, 0}, {0.5f, 0.5f, 0}},
                                      {{0, 1, 0}, {1, 0, 0}, {1, 0, 0}}};
  const Traverser tree(test::median_tree(tris), tris);
  for (float s : {0.0f, 0.25f, 0.5f, 0.75f, 1.0f}) {
    RayCounts c;
    EXPECT_FALSE(tree.intersect(make_ray({s, s, -1}, {0, 0, 1}), c).hit()) << s;
    EXPECT_FALSE(tree.intersect(make_ray({s, 1 - s, -1}, {0, 0, 1}), c).hit()) << s;
    EXPECT_FALSE(tree.intersect(make_ray({s, s, 0}, {1, 1, 0}), c).hit()) << s;
  }
}

TEST(Traversal, RejectsATreeForAnotherScene) {
  const std::vector<Triangle> tris = test::soup_in_box(20, 1);
  const Bvh bvh = test::median_tree(tris);
  const std::vector<Triangle> fewer(tris.begin(), tris.begin() + 5);
  EXPECT_THROW(Traverser(bvh, fewer), InputError);
}

TEST(Traversal, CountsAreIdenticalWithOneAndTwoThreads) {
  const std::vector<Triangle> tris = test::soup_in_box(2000, 5);
  const Bvh bvh = test::median_tree(tris);
  RayOptions ro;
  ro.seed = 9;
  const std::vector<RaySet> sets =
      generate_rays(tris, parse_ray_spec("diffuse:20000,ao:5000,primary:64x48"), ro);
  TraceOptions o;
  o.check_embree = false;
  o.threads = 1;
  const TraceReport one = measure_traversal(bvh, tris, sets, o);
  o.threads = 2;
  const TraceReport two = measure_traversal(bvh, tris, sets, o);
  ASSERT_EQ(one.counts.size(), 3u);
  for (std::size_t s = 0; s < 3; ++s) {
    EXPECT_EQ(one.counts[s].counts, two.counts[s].counts);
    EXPECT_EQ(one.counts[s].t, two.counts[s].t);
    EXPECT_EQ(one.sets[s].mean_cost, two.sets[s].mean_cost);
    EXPECT_EQ(one.sets[s].stddev_cost, two.sets[s].stddev_cost);
    EXPECT_EQ(one.sets[s].lcv, two.sets[s].lcv);
  }
}

}  // namespace
}  // namespace epobvh
