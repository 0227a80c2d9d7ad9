// The timing kernel against the counting kernel: the same hit, distance and triangle to the bit,
// on every ray of every ray type, on trees of every builder kind, on hand-made edge cases (a leaf
// root, a tree deeper than the fixed stack, rays along the axes and through slab planes); and the
// timing's medians and its disagreement check.

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>

#include "epobvh/builder/build.h"
#include "epobvh/core/builtin_scenes.h"
#include "epobvh/core/error.h"
#include "epobvh/core/parallel.h"
#include "epobvh/core/validate.h"
#include "epobvh/metrics/fast_traversal.h"
#include "epobvh/metrics/timed_trace.h"
#include "epobvh/metrics/trace.h"
#include "test_traversal_support.h"

namespace epobvh {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

void expect_same_hits(const Bvh& bvh, const std::vector<Triangle>& tris, const RaySet& set,
                      const std::string& what) {
  const Traverser counting(bvh, tris);
  const FastTraverser fast(bvh, tris);
  const bool any = any_hit(set.kind);
  std::size_t hits = 0;
  for (std::size_t i = 0; i < set.rays.size(); ++i) {
    RayCounts c;
    const Hit want = any ? counting.occluded(set.rays[i], c) : counting.intersect(set.rays[i], c);
    const Hit got = any ? fast.occluded(set.rays[i]) : fast.intersect(set.rays[i]);
    hits += want.hit();
    ASSERT_EQ(std::bit_cast<std::uint32_t>(got.t), std::bit_cast<std::uint32_t>(want.t))
        << what << " " << to_string(set.kind) << " ray " << i;
    ASSERT_EQ(got.triangle, want.triangle) << what << " " << to_string(set.kind) << " ray " << i;
  }
  EXPECT_GT(hits, set.rays.size() / 10) << what << " " << to_string(set.kind);
}

TEST(FastTraversal, SameHitsAsTheCountingKernelForEveryBuilderAndRayType) {
  for (const char* spec : {"builtin:room?tris=4000&seed=5", "builtin:tilted?tris=3000&seed=2"}) {
    const std::vector<Triangle> tris = make_builtin(parse_builtin_spec(spec));
    RayOptions ro;
    ro.seed = 9;
    const auto sets = generate_rays(tris, parse_ray_spec("diffuse:8000,primary:80x60,ao:8000"), ro);
    BuildOptions spatial;
    spatial.spatial_splits = true;
    const std::pair<const char*, BuildOptions> trees[] = {
        {"sah", {}}, {"median", {}}, {"sbvh", {}}, {"epo", spatial}, {"embree-high", {}}};
    for (const auto& [builder, options] : trees) {
      const Bvh bvh = build(tris, builder, options);
      for (const RaySet& set : sets)
        expect_same_hits(bvh, tris, set, std::string(spec) + " " + builder);
    }
  }
}

TEST(FastTraversal, AxisRaysAndOriginsOnSlabPlanes) {
  // Directions with zero components make 0 * inf = NaN on slab planes; both kernels must treat
  // them alike. Origins on the box grid's planes and directions along the axes hit that case.
  const std::vector<Triangle> tris = test::soup_in_box(600, 3);
  const Bvh bvh = test::median_tree(tris, 2);
  RaySet set;
  set.kind = RayKind::diffuse;
  test::TestRng rng{17};
  const Vec3f axes[] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0},
                        {0, 0, 1}, {0, 0, -1}, {1, 1, 0}, {0, -1, 1}};
  for (const BvhNode& n : bvh.nodes)
    for (const Vec3f& d : axes) {
      const Vec3f p = rng.point(-1, 1);
      set.rays.push_back({{n.bounds.lo.x, p.y, p.z}, 0.0f, d, kInf});
      set.rays.push_back({{p.x, n.bounds.hi.y, n.bounds.lo.z}, 0.0f, d, kInf});
    }
  expect_same_hits(bvh, tris, set, "axis rays");
  set.kind = RayKind::ao;
  expect_same_hits(bvh, tris, set, "axis rays");
}

TEST(FastTraversal, LeafRootAndATreeDeeperThanTheFixedStack) {
  // One leaf over everything; then a chain tree of 100 levels (each inner node has one triangle
  // as a leaf and the rest as its other child), which takes the heap stack.
  std::vector<Triangle> tris;
  for (int i = 0; i < 101; ++i) {
    const float z = float(i);
    tris.push_back({{0, 0, z}, {1, 0, z}, {0, 1, z}});
  }
  Bvh leaf;
  leaf.triangle_count = std::uint32_t(tris.size());
  for (std::uint32_t i = 0; i < tris.size(); ++i) leaf.refs.push_back(i);
  leaf.nodes.push_back({Boxf({0, 0, 0}, {1, 1, 100}), 0, std::uint32_t(tris.size())});
  ASSERT_TRUE(validate(leaf, tris).empty());

  Bvh chain;
  chain.triangle_count = leaf.triangle_count;
  chain.refs = leaf.refs;
  // Node 2k is the inner node over triangles k..100; its children are 2k+1 (the leaf of
  // triangle k) and 2k+2.
  for (std::uint32_t k = 0; k < 100; ++k) {
    chain.nodes.push_back({Boxf({0, 0, float(k)}, {1, 1, 100}), 2 * k + 1, 0});
    chain.nodes.push_back({Boxf({0, 0, float(k)}, {1, 1, float(k)}), k, 1});
  }
  chain.nodes.push_back({Boxf({0, 0, 100}, {1, 1, 100}), 100, 1});
  ASSERT_TRUE(validate(chain, tris).empty());

  RaySet set;
  set.kind = RayKind::diffuse;
  for (float x : {0.1f, 0.4f, 0.9f})
    for (float z : {-1.0f, 50.5f, 101.0f})
      for (float dz : {1.0f, -1.0f}) set.rays.push_back({{x, 0.2f, z}, 0.0f, {0, 0, dz}, kInf});
  for (const Bvh* bvh : {&leaf, &chain}) {
    expect_same_hits(*bvh, tris, set, bvh == &leaf ? "leaf root" : "chain");
    // The hand-derived hits: upwards from z = -1 the plane z = 0 at t = 1; downwards from 50.5
    // the plane z = 50 at t = 0.5; x = 0.9 is beyond every triangle's hypotenuse.
    const FastTraverser fast(*bvh, tris);
    EXPECT_EQ(fast.intersect({{0.1f, 0.2f, -1}, 0.0f, {0, 0, 1}, kInf}).triangle, 0u);
    EXPECT_EQ(fast.intersect({{0.1f, 0.2f, 50.5f}, 0.0f, {0, 0, -1}, kInf}).t, 0.5f);
    EXPECT_EQ(fast.intersect({{0.1f, 0.2f, 50.5f}, 0.0f, {0, 0, -1}, kInf}).triangle, 50u);
    EXPECT_FALSE(fast.intersect({{0.9f, 0.2f, -1}, 0.0f, {0, 0, 1}, kInf}).hit());
  }
}

TEST(FastTraversal, RejectsTreesThatDoNotFitTheScene) {
  const std::vector<Triangle> tris = test::soup_in_box(50, 1);
  Bvh bvh = test::median_tree(tris);
  EXPECT_THROW(FastTraverser(bvh, {tris.begin(), tris.begin() + 5}), InputError);
  EXPECT_THROW(FastTraverser(Bvh{}, tris), InputError);
  bvh.nodes[0].index = 0;  // the root its own child
  bvh.nodes[0].count = 0;
  EXPECT_THROW(FastTraverser(bvh, tris), InputError);
}

TEST(TimedTrace, HitsAgreeAndTheCheckFindsAChangedOne) {
  const std::vector<Triangle> tris = make_builtin(parse_builtin_spec("builtin:room?tris=3000"));
  const Bvh bvh = build(tris, "sah", BuildOptions{});
  RayOptions ro;
  for (const RaySet& set : generate_rays(tris, parse_ray_spec("diffuse:5000,ao:5000"), ro)) {
    const TraceCounts counted = trace(Traverser(bvh, tris), set);
    TraceTiming timed = time_trace(FastTraverser(bvh, tris), set, 3);
    EXPECT_EQ(timed.repeats, 3);
    EXPECT_GT(timed.ns_per_ray_1t, 0);
    EXPECT_GT(timed.ns_per_ray, 0);
    EXPECT_GE(timed.threads, 1);
    EXPECT_EQ(first_disagreement(timed, counted), set.rays.size());
    const std::size_t k = set.rays.size() / 2;
    ++timed.triangle[k];
    EXPECT_EQ(first_disagreement(timed, counted), k);
    --timed.triangle[k];
    std::size_t hit = 0;
    while (!std::isfinite(timed.t[hit])) ++hit;
    timed.t[hit] = std::nextafter(timed.t[hit], kInf);
    EXPECT_EQ(first_disagreement(timed, counted), hit);
  }
}

TEST(TimedTrace, SameHitsForOneAndTwoThreads) {
  const std::vector<Triangle> tris = make_builtin(parse_builtin_spec("builtin:room?tris=3000"));
  const Bvh bvh = build(tris, "sah", BuildOptions{});
  const RaySet set = generate_rays(tris, parse_ray_spec("diffuse:5000"), RayOptions{}).front();
  const FastTraverser fast(bvh, tris);
  TraceTiming one, two;
  {
    ThreadLimit limit(1);
    one = time_trace(fast, set, 1);
  }
  {
    ThreadLimit limit(2);
    two = time_trace(fast, set, 1);
  }
  EXPECT_EQ(one.t, two.t);
  EXPECT_EQ(one.triangle, two.triangle);
}

}  // namespace
}  // namespace epobvh
