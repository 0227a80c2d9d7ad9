// Our kernel against Embree's own intersector (rtcIntersect1 / rtcOccluded1) on the same rays:
// hit or miss and the distance (relative 1e-4) agree on at least 99.99% of rays, for every
// builder and scene here.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <type_traits>

#include "epobvh/builder/build.h"
#include "epobvh/builder/collapse.h"
#include "epobvh/core/builtin_scenes.h"
#include "epobvh/core/scene_io.h"
#include "epobvh/metrics/embree_reference.h"
#include "epobvh/metrics/ray_stats.h"
#include "test_support.h"
#include "test_traversal_support.h"

namespace epobvh {
namespace {

// The ray sets of a scene and Embree's answers for them, computed once for all its trees.
struct Reference {
  std::vector<RaySet> sets;
  std::vector<EmbreeReference::Result> embree;

  Reference(const std::vector<Triangle>& tris, const std::string& spec) {
    RayOptions ro;
    ro.seed = 21;
    sets = generate_rays(tris, parse_ray_spec(spec), ro);
    const EmbreeReference scene(tris);
    for (const RaySet& s : sets) embree.push_back(scene.trace(s));
  }

  // Layout: Bvh, traced by Traverser, or WideBvh, by WideTraverser.
  template <typename Layout>
  void expect_agreement(const Layout& bvh, const std::vector<Triangle>& tris,
                        const std::string& what) const {
    using Tree = std::conditional_t<std::is_same_v<Layout, WideBvh>, WideTraverser, Traverser>;
    const Tree tree(bvh, tris);
    for (std::size_t i = 0; i < sets.size(); ++i) {
      const TraceCounts ours = trace(tree, sets[i]);
      const double a = agreement(sets[i], ours, embree[i]);
      EXPECT_GE(a, 0.9999) << what << " " << to_string(sets[i].kind);
      std::size_t hits = 0;
      for (float t : ours.t) hits += std::isfinite(t);
      EXPECT_GT(hits, 0u) << what << " " << to_string(sets[i].kind);
      std::printf("%s %s: agreement %.6f (strict %.6f)\n", what.c_str(), to_string(sets[i].kind), a,
                  agreement(sets[i], ours, embree[i], true));
    }
  }
};

TEST(EmbreeAgreement, MedianTreeOnASoupInABox) {
  const std::vector<Triangle> tris = test::soup_in_box(3000, 4);
  Reference(tris, "diffuse:20000,primary:120x90,ao:20000")
      .expect_agreement(test::median_tree(tris), tris, "median-in-test soup");
}

TEST(EmbreeAgreement, DistancesAndTrianglesMatchRayByRay) {
  // Beyond the fraction: the distances themselves, and on a soup with few ties the triangle.
  const std::vector<Triangle> tris = test::soup_in_box(1000, 6);
  const RaySet set = generate_rays(tris, RaySetSpec{RayKind::diffuse, 5000, 0, 0}, RayOptions{});
  const Traverser tree(test::median_tree(tris), tris);
  const TraceCounts ours = trace(tree, set);
  const EmbreeReference::Result ref = EmbreeReference(tris).trace(set);
  std::size_t same_triangle = 0, hits = 0;
  for (std::size_t i = 0; i < set.rays.size(); ++i) {
    // Rays leaving the enclosing box outwards miss in both.
    ASSERT_EQ(std::isfinite(ours.t[i]), std::isfinite(ref.t[i]));
    if (std::isfinite(ref.t[i])) {
      EXPECT_NEAR(ours.t[i], ref.t[i], 1e-4 * std::max(ref.t[i], 1.0f));
    }
    RayCounts c;
    const Hit h = tree.intersect(set.rays[i], c);
    hits += h.hit();
    same_triangle += h.hit() && h.triangle == ref.triangle[i];
  }
  EXPECT_GT(hits, 2000u);
  EXPECT_GE(same_triangle, hits - 1);
}

TEST(EmbreeAgreement, NeitherHitsZeroAreaTriangles) {
  // A wall at z = 2 behind degenerate triangles at z = 1 (two identical corners, a point): both
  // kernels must see the wall.
  std::vector<Triangle> tris = {{{-5, -5, 2}, {5, -5, 2}, {0, 5, 2}}};
  test::TestRng rng{2};
  for (int i = 0; i < 200; ++i) {
    const Vec3f a = rng.point(-1, 1), b = rng.point(-1, 1);
    tris.push_back({{a.x, a.y, 1}, {a.x, a.y, 1}, {b.x, b.y, 1}});
    tris.push_back({{a.x, a.y, 1}, {a.x, a.y, 1}, {a.x, a.y, 1}});
  }
  RaySet set;
  set.kind = RayKind::primary;
  for (int i = 0; i < 4000; ++i) {
    // Aimed at the degenerate corners and along their edges.
    const Triangle& t = tris[1 + (i % 400)];
    const float s = rng.uniform();
    const Vec3f p = t.v0 * (1 - s) + t.v2 * s;
    set.rays.push_back({{p.x, p.y, 0}, 0, {0, 0, 1}, std::numeric_limits<float>::infinity()});
  }
  const TraceCounts ours = trace(Traverser(test::median_tree(tris), tris), set);
  const EmbreeReference::Result ref = EmbreeReference(tris).trace(set);
  for (std::size_t i = 0; i < set.rays.size(); ++i) {
    EXPECT_EQ(ours.t[i], 2.0f);
    EXPECT_EQ(ref.t[i], 2.0f);
  }
}

// Builders still being written throw std::logic_error("todo"): those are skipped, not failed.
bool try_build(const std::vector<Triangle>& tris, const std::string& name, Bvh& out) {
  try {
    out = build(tris, name, BuildOptions{});
    return true;
  } catch (const std::logic_error& e) {
    if (std::string(e.what()) == "todo") return false;
    throw;
  }
}

TEST(EmbreeAgreement, EveryBuilderOnBuiltinScenes) {
  int checked = 0;
  for (const char* spec : {"builtin:room?tris=2000", "builtin:slivers?tris=1500"}) {
    std::vector<Triangle> tris;
    try {
      tris = make_builtin(parse_builtin_spec(spec));
    } catch (const std::logic_error&) {
      continue;
    }
    const Reference ref(tris, "diffuse:10000,primary:100x75,ao:10000");
    for (const BuilderInfo& b : builders()) {
      Bvh bvh;
      if (!try_build(tris, b.name, bvh)) continue;
      ref.expect_agreement(bvh, tris, std::string(spec) + " " + b.name);
      ++checked;
    }
  }
  if (checked == 0) GTEST_SKIP() << "no builder or built-in scene is implemented yet";
}

// The wide kernel on BVH4 and BVH8 collapsed from the trees of three builders.
TEST(EmbreeAgreement, WideTreesOnBuiltinScenes) {
  for (const char* spec : {"builtin:room?tris=2000", "builtin:slivers?tris=1500"}) {
    const std::vector<Triangle> tris = make_builtin(parse_builtin_spec(spec));
    const Reference ref(tris, "diffuse:10000,primary:100x75,ao:10000");
    for (const char* builder : {"sah", "embree-high", "sbvh"}) {
      const Bvh bvh = build(tris, builder, {});
      for (std::uint32_t width : {4u, 8u})
        ref.expect_agreement(collapse(bvh, {.width = width}), tris,
                             fmt::format("{} {} BVH{}", spec, builder, width));
    }
  }
}

TEST(EmbreeAgreement, SponzaWithZeroAreaTrianglesKept) {
  EPOBVH_REQUIRE_SHARED_SCENE(path, "sponza_dabrovic.ply.gz");
  LoadOptions lo;
  lo.keep_degenerate = true;
  Scene scene;
  try {
    scene = load_scene(path, lo);
  } catch (const std::logic_error&) {
    GTEST_SKIP() << "the PLY loader is not implemented yet";
  }
  Bvh bvh;
  if (!try_build(scene.triangles, "embree-medium", bvh)) bvh = test::median_tree(scene.triangles);
  const Reference ref(scene.triangles, "diffuse:20000,primary:160x120,ao:20000");
  ref.expect_agreement(bvh, scene.triangles, path);
  // And its BVH8, on the same rays.
  ref.expect_agreement(collapse(bvh, {.width = 8}), scene.triangles, path + " BVH8");
}

}  // namespace
}  // namespace epobvh
