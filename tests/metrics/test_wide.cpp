// The wide metrics and kernel (wide_metrics.h, wide_traversal.h): hand-traced counts on a
// hand-built BVH4, SAH and EPO against the definitions evaluated here, closest hits equal to the
// binary kernel's and a brute-force search, the same counts for any thread count.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "epobvh/builder/collapse.h"
#include "epobvh/core/clip.h"
#include "epobvh/core/error.h"
#include "epobvh/core/parallel.h"
#include "epobvh/core/wide_bvh.h"
#include "epobvh/metrics/epo.h"
#include "epobvh/metrics/trace.h"
#include "epobvh/metrics/watertight.h"
#include "epobvh/metrics/wide_metrics.h"
#include "epobvh/metrics/wide_traversal.h"
#include "test_traversal_support.h"

namespace epobvh {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// A root of three leaves stacked in z: [0,1] with the planes z = 0, 1; [3,4] with z = 3, 4;
// [6,7] with z = 6, 7; all the triangle (0,0) (1,0) (0,1) in x, y.
class ThreeLeafRoot : public ::testing::Test {
 protected:
  void SetUp() override {
    for (float z : {0.0f, 1.0f, 3.0f, 4.0f, 6.0f, 7.0f})
      tris.push_back({{0, 0, z}, {1, 0, z}, {0, 1, z}});
    wide.width = 4;
    wide.triangle_count = 6;
    wide.refs = {0, 1, 2, 3, 4, 5};
    wide.bounds = Boxf({0, 0, 0}, {1, 1, 7});
    wide.nodes.resize(1);
    for (std::uint32_t s = 0; s < 3; ++s)
      wide.nodes[0].set(s, Boxf({0, 0, 3.0f * s}, {1, 1, 3.0f * s + 1}), 2 * s, 2);
    ASSERT_FALSE(wide_fault(wide).has_value());
  }
  void expect(const Ray& r, bool any, RayCounts want, std::uint32_t tri) {
    const WideTraverser tree(wide, tris);
    RayCounts got;
    const Hit h = any ? tree.occluded(r, got) : tree.intersect(r, got);
    EXPECT_EQ(got, want) << got.inner << " " << got.leaves << " " << got.tris;
    EXPECT_EQ(h.triangle, tri);
  }
  std::vector<Triangle> tris;
  WideBvh wide;
};

TEST_F(ThreeLeafRoot, NearestLeafFirstCullsTheOthers) {
  expect({{0.2f, 0.2f, -1}, 0, {0, 0, 1}, kInf}, false, {1, 1, 2}, 0);
  expect({{0.2f, 0.2f, 10}, 0, {0, 0, -1}, kInf}, false, {1, 1, 2}, 5);
}

TEST_F(ThreeLeafRoot, FromTheMiddleLeafOutwards) {
  // Entering [3,4] at t 0 hits z = 4 at 0.5; [6,7] starts at 2.5 and is culled.
  expect({{0.2f, 0.2f, 3.5f}, 0, {0, 0, 1}, kInf}, false, {1, 1, 2}, 3);
}

TEST_F(ThreeLeafRoot, MissingAllTrianglesVisitsEveryLeaf) {
  expect({{0.9f, 0.9f, -1}, 0, {0, 0, 1}, kInf}, false, {1, 3, 6}, UINT32_MAX);
}

TEST_F(ThreeLeafRoot, AnyHitStopsAtTheFirstTriangle) {
  expect({{0.2f, 0.2f, -1}, 0, {0, 0, 1}, kInf}, true, {1, 1, 1}, 0);
}

TEST_F(ThreeLeafRoot, MissingTheRootCountsNothing) {
  expect({{5, 5, -1}, 0, {0, 0, 1}, kInf}, false, {0, 0, 0}, UINT32_MAX);
}

TEST_F(ThreeLeafRoot, SahByHand) {
  // A(root) = 2 (1 + 7 + 7) = 30, each leaf 2 (1 + 1 + 1) = 6 with two references.
  EXPECT_NEAR(wide_sah(wide, {1.2, 1.0}), (1.2 * 30 + 3 * 2 * 6) / 30, 1e-12);
  const WideTreeStats st = wide_tree_stats(wide, {});
  EXPECT_EQ(st.leaves, 3u);
  EXPECT_EQ(st.max_depth, 1u);
  EXPECT_DOUBLE_EQ(st.mean_children, 3.0);
}

// EPO by its definition over the wide nodes: the root and every slot's child, Q(n) gathered as a
// set from the wide structure itself.
double brute_force_wide_epo(const WideBvh& w, const std::vector<Triangle>& tris,
                            const CostConstants& cost) {
  std::function<void(std::uint32_t, std::set<std::uint32_t>&)> gather =
      [&](std::uint32_t i, std::set<std::uint32_t>& q) {
        const WideNode& n = w.nodes[i];
        for (std::uint32_t s = 0; s < n.slots(); ++s) {
          if (!n.leaf(s)) {
            gather(n.child[s], q);
            continue;
          }
          for (std::uint32_t k = 0; k < n.count[s]; ++k) q.insert(w.refs[n.child[s] + k]);
        }
      };
  auto overlap = [&](const Boxf& box, const std::set<std::uint32_t>& q, double c_n) {
    double sum = 0;
    for (std::uint32_t t = 0; t < tris.size(); ++t)
      if (!q.count(t) && tris[t].area() > 0) sum += c_n * clipped_area(tris[t], Boxd(box));
    return sum;
  };
  double area = 0;
  for (const Triangle& t : tris) area += t.area();
  std::set<std::uint32_t> all;
  gather(0, all);
  double sum = overlap(w.bounds, all, cost.c_t);
  for (std::uint32_t i = 0; i < w.nodes.size(); ++i)
    for (std::uint32_t s = 0; s < w.nodes[i].slots(); ++s) {
      const WideNode& n = w.nodes[i];
      std::set<std::uint32_t> q;
      if (n.leaf(s))
        for (std::uint32_t k = 0; k < n.count[s]; ++k) q.insert(w.refs[n.child[s] + k]);
      else
        gather(n.child[s], q);
      sum += overlap(n.box(s), q, n.leaf(s) ? cost.c_i * n.count[s] : cost.c_t);
    }
  return sum / area;
}

TEST(WideMetrics, EpoEqualsTheDefinition) {
  const std::vector<Triangle> tris = test::soup_in_box(300, 5);
  const Bvh bvh = test::median_tree(tris, 2);
  const CostConstants cost{1.2, 1.0};
  for (std::uint32_t width : {4u, 8u})
    for (std::uint32_t max_leaf : {1u, 4u}) {
      const WideBvh w = collapse(bvh, {.width = width, .max_leaf = max_leaf, .cost = cost});
      const double want = brute_force_wide_epo(w, tris, cost);
      const WideEpoResult got = wide_epo(w, tris, cost);
      EXPECT_NEAR(got.epo, want, 1e-9 * want) << "BVH" << width << " max_leaf " << max_leaf;
      EXPECT_NEAR(got.inner + got.leaves, got.epo, 1e-12 * got.epo);
      EXPECT_GT(got.epo, 0);
    }
}

TEST(WideMetrics, EpoIsTheSameForAnyThreadCount) {
  const std::vector<Triangle> tris = test::soup_in_box(2000, 9);
  const WideBvh w = collapse(test::median_tree(tris, 2), {.width = 8});
  std::vector<double> v;
  for (int threads : {1, 2, 0}) {
    ThreadLimit limit(threads);
    v.push_back(wide_epo(w, tris, {}).epo);
  }
  EXPECT_EQ(v[0], v[1]);
  EXPECT_EQ(v[0], v[2]);
}

// A wide tree with one leaf at the root: its SAH is that leaf's cost plus the root's visit.
TEST(WideMetrics, SingleLeafRoot) {
  WideBvh w;
  w.triangle_count = 1;
  w.refs = {0};
  w.bounds = Boxf({0, 0, 0}, {1, 1, 1});
  w.nodes.resize(1);
  w.nodes[0].set(0, w.bounds, 0, 1);
  EXPECT_NEAR(wide_sah(w, {1.2, 1.0}), 2.2, 1e-12);
  const std::vector<Triangle> tris{{{0, 0, 0}, {1, 0, 0}, {0, 1, 1}}};
  EXPECT_EQ(wide_epo(w, tris, {}).epo, 0.0);
}

// The nearest hit over all triangles with the same triangle test.
Hit brute_force(const std::vector<Triangle>& tris, const Ray& r) {
  const WatertightRay wt(r);
  Hit best;
  for (std::uint32_t i = 0; i < tris.size(); ++i) {
    const float t = watertight_hit(wt, tris[i], r.tmin, r.tmax);
    if (t < best.t) best = {t, i};
  }
  return best;
}

std::vector<Ray> random_rays(int n, std::uint64_t seed) {
  test::TestRng rng{seed};
  std::vector<Ray> rays;
  for (int i = 0; i < n; ++i) {
    Vec3f d = rng.point(-1, 1);
    if (dot(d, d) < 1e-4f) d = {0, 0, 1};
    // Some rays along the axes, to exercise zero direction components in the slab test.
    if (i % 10 == 0) d = Vec3f{0, 0, 0}, (&d.x)[i % 3] = (i % 20 == 0) ? 1.0f : -1.0f;
    rays.push_back({rng.point(-0.95f, 0.95f), 0.0f, normalize(d), kInf});
  }
  return rays;
}

TEST(WideTraversal, ClosestHitsEqualTheBinaryKernelAndBruteForce) {
  const std::vector<Triangle> tris = test::soup_in_box(400, 7);
  const Bvh bvh = test::median_tree(tris, 2);
  const Traverser binary(bvh, tris);
  for (std::uint32_t width : {4u, 8u}) {
    const WideTraverser wide(collapse(bvh, {.width = width}), tris);
    std::uint64_t wide_inner = 0, binary_inner = 0;
    for (const Ray& r : random_rays(3000, 11)) {
      RayCounts cw, cb;
      const Hit w = wide.intersect(r, cw), b = binary.intersect(r, cb), f = brute_force(tris, r);
      ASSERT_EQ(w.t, f.t);
      ASSERT_EQ(w.t, b.t);
      wide_inner += cw.inner;
      binary_inner += cb.inner;
      RayCounts co;
      EXPECT_EQ(wide.occluded(r, co).hit(), f.hit());
    }
    // A wide node stands for up to W - 1 binary inner nodes: far fewer visits.
    EXPECT_LT(wide_inner, binary_inner);
  }
}

TEST(WideTraversal, CountsAreIdenticalForAnyThreadCount) {
  const std::vector<Triangle> tris = test::soup_in_box(2000, 3);
  const WideTraverser tree(collapse(test::median_tree(tris, 4), {.width = 8}), tris);
  RaySet set;
  set.kind = RayKind::diffuse;
  set.rays = random_rays(20000, 5);
  std::vector<TraceCounts> runs;
  for (int threads : {1, 2}) {
    ThreadLimit limit(threads);
    runs.push_back(trace(tree, set));
  }
  EXPECT_EQ(runs[0].counts, runs[1].counts);
  EXPECT_EQ(runs[0].t, runs[1].t);
}

TEST(WideTraversal, RejectsABrokenTreeOrAnotherScene) {
  const std::vector<Triangle> tris = test::soup_in_box(50, 3);
  WideBvh w = collapse(test::median_tree(tris, 2), {.width = 4});
  EXPECT_THROW(WideTraverser(w, std::vector<Triangle>(tris.begin(), tris.begin() + 5)), InputError);
  w.nodes[0].child[1] = 0;
  w.nodes[0].count[1] = 0;
  EXPECT_THROW(WideTraverser(w, tris), InputError);
}

}  // namespace
}  // namespace epobvh
