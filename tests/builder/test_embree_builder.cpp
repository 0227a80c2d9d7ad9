// The Embree baselines: every quality gives a valid tree in our layout that respects the leaf
// limits, is the same for 1 and 2 threads, and HIGH really makes spatial splits. On the shared
// scenes the SAH lands on the figures measured independently in REFERENCES.md.

#include <gtest/gtest.h>

#include <cmath>

#include "epobvh/builder/build.h"
#include "epobvh/builder/embree_builder.h"
#include "epobvh/core/builtin_scenes.h"
#include "epobvh/core/scene_io.h"
#include "epobvh/core/validate.h"
#include "epobvh/metrics/sah.h"
#include "test_support.h"

namespace epobvh {
namespace {

const EmbreeQuality kQualities[] = {EmbreeQuality::low, EmbreeQuality::medium, EmbreeQuality::high};

const char* name(EmbreeQuality q) {
  return q == EmbreeQuality::low ? "embree-low"
                                 : (q == EmbreeQuality::medium ? "embree-medium" : "embree-high");
}

// Axis-aligned unit squares on an integer grid (flat boxes, bounds of exactly 0, some of them
// written as -0) plus zero-area triangles, which the builders must accept.
std::vector<Triangle> grid() {
  std::vector<Triangle> t;
  for (int i = -8; i < 8; ++i)
    for (int j = -8; j < 8; ++j) {
      const float x = float(i), y = float(j), z = (i + j) % 2 ? 0.0f : -0.0f;
      t.push_back({{x, y, z}, {x + 1, y, z}, {x + 1, y + 1, z}});
      t.push_back({{x, y, z}, {x + 1, y + 1, z}, {x, y + 1, z}});
      t.push_back({{z, x, y}, {z, x + 1, y}, {z, x + 1, y + 1}});
    }
  t.push_back({{0.5f, 0.5f, 3}, {0.5f, 0.5f, 3}, {0.5f, 0.5f, 3}});  // a point
  t.push_back({{-2, -2, 1}, {2, 2, 1}, {0, 0, 1}});                  // a segment
  return t;
}

struct NamedScene {
  std::string name;
  std::vector<Triangle> triangles;
};

NamedScene builtin(const std::string& spec) {
  return {spec, make_builtin(parse_builtin_spec(spec))};
}

// Small enough that HIGH, whose exact splitter runs about a hundred times per triangle, stays
// fast. slivers is first, room second, grid last.
const std::vector<NamedScene>& scenes() {
  static const std::vector<NamedScene> s = {
      builtin("builtin:slivers?tris=800"),  builtin("builtin:room?tris=1000"),
      builtin("builtin:tilted?tris=1000"),  builtin("builtin:soup?tris=1000"),
      builtin("builtin:foliage?tris=1000"), {"grid", grid()}};
  return s;
}

const std::vector<Triangle>& slivers() { return scenes().front().triangles; }
const std::vector<Triangle>& room() { return scenes()[1].triangles; }

Bvh build_with(const std::vector<Triangle>& t, EmbreeQuality q, int threads, int max_leaf = 4,
               int min_leaf = 1) {
  BuildOptions o;
  o.threads = threads;
  o.max_leaf = max_leaf;
  o.min_leaf = min_leaf;
  return build(t, name(q), o);
}

TEST(EmbreeBuilder, EveryQualityGivesAValidTree) {
  for (const NamedScene& s : scenes())
    for (EmbreeQuality q : kQualities) {
      SCOPED_TRACE(s.name + " " + name(q));
      const Bvh bvh = build_with(s.triangles, q, 2);
      EXPECT_EQ(validate(bvh, s.triangles), std::vector<std::string>{});
      // The root box is the scene's box, computed here from the triangles.
      Boxf scene;
      for (const Triangle& t : s.triangles) scene.extend(t.bounds());
      EXPECT_EQ(bvh.root().bounds, scene);
      if (q != EmbreeQuality::high) {
        EXPECT_EQ(bvh.refs.size(), s.triangles.size());
      }
    }
}

// Embree takes a spatial split only where it beats the best object split in the SAH, so HIGH
// should not lose to MEDIUM where long triangles overlap (greedy, so not a theorem, but it holds
// on every scene we measured).
TEST(EmbreeBuilder, HighSplitsAndDoesNotLoseToMedium) {
  for (const std::vector<Triangle>* t : {&slivers(), &room()}) {
    const Bvh medium = build_with(*t, EmbreeQuality::medium, 2);
    const Bvh high = build_with(*t, EmbreeQuality::high, 2);
    EXPECT_GT(high.refs.size(), t->size());
    EXPECT_LE(sah(high, {}), sah(medium, {}));
  }
}

TEST(EmbreeBuilder, LeavesRespectMaxLeaf) {
  const std::vector<Triangle>& t = room();
  for (int max_leaf : {1, 3, 8})
    for (EmbreeQuality q : kQualities) {
      SCOPED_TRACE(std::string(name(q)) + " max_leaf " + std::to_string(max_leaf));
      const Bvh bvh = build_with(t, q, 2, max_leaf);
      std::uint32_t largest = 0;
      for (const BvhNode& n : bvh.nodes) largest = std::max(largest, n.count);
      EXPECT_LE(largest, std::uint32_t(max_leaf));
      EXPECT_EQ(validate(bvh, t), std::vector<std::string>{});
      if (q != EmbreeQuality::low) continue;
      // The Morton builder makes a leaf exactly when a node holds at most minLeafSize
      // primitives, so an inner node must hold more than max_leaf: with minLeafSize 1 passed
      // through, every leaf would hold one triangle and this would fail for max_leaf > 1.
      const std::vector<std::uint32_t> under = subtree_sizes(bvh);
      for (std::size_t i = 0; i < bvh.nodes.size(); ++i)
        if (!bvh.nodes[i].is_leaf()) {
          ASSERT_GT(under[i], std::uint32_t(max_leaf)) << "node " << i;
        }
    }
}

TEST(EmbreeBuilder, MinLeafMakesSmallNodesLeaves) {
  const std::vector<Triangle>& t = room();
  for (EmbreeQuality q : {EmbreeQuality::medium, EmbreeQuality::high}) {
    const Bvh bvh = build_with(t, q, 2, 8, 6);
    const std::vector<std::uint32_t> under = subtree_sizes(bvh);
    for (std::size_t i = 0; i < bvh.nodes.size(); ++i)
      if (!bvh.nodes[i].is_leaf()) {
        ASSERT_GT(under[i], 6u) << name(q) << " node " << i;
      }
  }
}

TEST(EmbreeBuilder, SameTreeForOneAndTwoThreads) {
  for (const NamedScene& s : scenes())
    for (EmbreeQuality q : kQualities) {
      SCOPED_TRACE(s.name + " " + name(q));
      const Bvh one = build_with(s.triangles, q, 1);
      EXPECT_TRUE(one == build_with(s.triangles, q, 2));
    }
}

// Embree merges boxes in a schedule-dependent order and min(-0, +0) may return either: the
// conversion must hand out +0 so that trees are the same bits for every thread count.
TEST(EmbreeBuilder, NoNegativeZeroBounds) {
  const std::vector<Triangle>& t = scenes().back().triangles;
  for (EmbreeQuality q : kQualities)
    for (const BvhNode& n : build_with(t, q, 2).nodes)
      for (int a = 0; a < 3; ++a) {
        ASSERT_FALSE(n.bounds.lo[a] == 0 && std::signbit(n.bounds.lo[a])) << name(q);
        ASSERT_FALSE(n.bounds.hi[a] == 0 && std::signbit(n.bounds.hi[a])) << name(q);
      }
}

TEST(EmbreeBuilder, OneTriangle) {
  const std::vector<Triangle> t = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}};
  for (EmbreeQuality q : kQualities) {
    const Bvh bvh = build_with(t, q, 1);
    ASSERT_EQ(bvh.nodes.size(), 1u) << name(q);
    EXPECT_EQ(bvh.refs, std::vector<std::uint32_t>{0});
    EXPECT_EQ(bvh.root().bounds, t[0].bounds());
  }
}

// Figures from REFERENCES.md ("Figures measured on the shared scenes"): Embree's trees with the
// same settings, c_t = 1.2, c_i = 1, max leaf 4, HIGH with an exact clipping splitter and
// capacity 2N, zero-area triangles kept.
struct Reference {
  const char* file;
  double medium_sah, high_sah;
  std::size_t high_refs;
};

void expect_reference(const Reference& r, bool with_high) {
  const Scene scene = load_scene(r.file, LoadOptions{.keep_degenerate = true});
  const Bvh medium = build_with(scene.triangles, EmbreeQuality::medium, 0);
  EXPECT_NEAR(sah(medium, {}), r.medium_sah, 0.01 * r.medium_sah);
  if (!with_high) return;
  const Bvh high = build_with(scene.triangles, EmbreeQuality::high, 0);
  EXPECT_NEAR(sah(high, {}), r.high_sah, 0.01 * r.high_sah);
  EXPECT_NEAR(double(high.refs.size()), double(r.high_refs), 0.01 * double(r.high_refs));
}

// HIGH takes about 1.5 s per scene on 2 cores (the exact clipping splitter is called tens of
// millions of times), so only sponza_dabrovic, where spatial splits matter most, checks HIGH.
TEST(EmbreeBuilderShared, Bunny) {
  EPOBVH_REQUIRE_SHARED_SCENE(path, "bunny.ply.gz");
  expect_reference({path.c_str(), 36.87, 36.86, 69558}, false);
}

TEST(EmbreeBuilderShared, Sibenik) {
  EPOBVH_REQUIRE_SHARED_SCENE(path, "sibenik.ply.gz");
  expect_reference({path.c_str(), 54.76, 50.23, 95662}, false);
}

TEST(EmbreeBuilderShared, SponzaDabrovic) {
  EPOBVH_REQUIRE_SHARED_SCENE(path, "sponza_dabrovic.ply.gz");
  expect_reference({path.c_str(), 78.12, 64.76, 88010}, true);
}

}  // namespace
}  // namespace epobvh
