// The built-in scenes: reproducible, of the requested size, free of degenerate triangles, and each
// with the geometric property it exists for.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "epobvh/builder/build.h"
#include "epobvh/core/builtin_scenes.h"
#include "epobvh/core/error.h"
#include "epobvh/core/scene.h"
#include "epobvh/metrics/sah.h"
#include "test_support.h"

namespace epobvh {
namespace {

std::vector<Triangle> make(const std::string& kind, std::size_t tris, std::uint64_t seed = 1) {
  return make_builtin({kind, tris, seed});
}

bool same_bits(const std::vector<Triangle>& a, const std::vector<Triangle>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Triangle)) == 0;
}

double longest_edge(const Triangle& t) {
  const Vec3d a(t.v0), b(t.v1), c(t.v2);
  return std::max({length(b - a), length(c - b), length(a - c)});
}

// Whether the triangle's normal is a coordinate axis: exactly two coordinates of the cross
// product vanish.
bool axis_aligned(const Triangle& t) {
  const Vec3d n = cross(Vec3d(t.v1) - Vec3d(t.v0), Vec3d(t.v2) - Vec3d(t.v0));
  return (n.x == 0) + (n.y == 0) + (n.z == 0) == 2;
}

Boxd bounds(const std::vector<Triangle>& tris) {
  Boxd b;
  for (const Triangle& t : tris) b.extend(Boxd(t.bounds()));
  return b;
}

TEST(Builtin, KindsAreTheDocumentedSix) {
  EXPECT_EQ(builtin_scene_kinds(),
            (std::vector<std::string>{"room", "spheres", "slivers", "soup", "foliage", "tilted"}));
}

TEST(Builtin, SameSpecGivesTheSameBits) {
  for (const std::string& kind : builtin_scene_kinds()) {
    const auto a = make(kind, 3000, 42), b = make(kind, 3000, 42);
    EXPECT_TRUE(same_bits(a, b)) << kind;
  }
}

TEST(Builtin, DifferentSeedsGiveDifferentScenes) {
  for (const std::string& kind : builtin_scene_kinds()) {
    const auto a = make(kind, 3000, 1), b = make(kind, 3000, 2);
    EXPECT_NE(fingerprint(a), fingerprint(b)) << kind;
    // Not merely a permutation or a few moved triangles: most positions differ.
    std::size_t same = 0;
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
      same += std::memcmp(&a[i], &b[i], sizeof(Triangle)) == 0;
    EXPECT_LT(same, a.size() / 2) << kind;
  }
}

TEST(Builtin, CountIsCloseToTheTarget) {
  for (const std::string& kind : builtin_scene_kinds())
    for (std::size_t n : {1000u, 4321u, 20000u, 100000u}) {
      const double got = double(make(kind, n).size());
      EXPECT_NEAR(got, double(n), 0.02 * double(n)) << kind << " tris=" << n;
    }
}

TEST(Builtin, SmallestSizesStayWithinADozenTriangles) {
  // The spheres come in multiples of 12 triangles; every other kind is closer.
  for (const std::string& kind : builtin_scene_kinds())
    for (std::size_t n : {kBuiltinMinTris, std::size_t(137), std::size_t(555)}) {
      const double got = double(make(kind, n).size());
      EXPECT_NEAR(got, double(n), 12.0) << kind << " tris=" << n;
    }
}

TEST(Builtin, ZeroMeansTheDefaultSize) {
  for (const char* kind : {"room", "soup"}) {
    const std::size_t want = builtin_default_tris(kind);
    EXPECT_GE(want, 10000u);
    EXPECT_NEAR(double(make(kind, 0).size()), double(want), 0.02 * double(want)) << kind;
  }
}

TEST(Builtin, NoDegenerateOrNonFiniteTriangles) {
  for (const std::string& kind : builtin_scene_kinds())
    for (std::size_t n : {100u, 20000u}) {
      const auto tris = make(kind, n, 7);
      std::size_t bad = 0;
      for (const Triangle& t : tris) bad += !t.finite() || !(t.area() > 0);
      EXPECT_EQ(bad, 0u) << kind << " tris=" << n;
    }
}

TEST(Builtin, TiltedIsTheRoomTurnedOffEveryAxis) {
  for (std::uint64_t seed : {1u, 5u}) {
    const auto room = make("room", 20000, seed), tilted = make("tilted", 20000, seed);
    ASSERT_EQ(room.size(), tilted.size());
    const double a = total_area(room), b = total_area(tilted);
    EXPECT_NEAR(b, a, 1e-5 * a);
    // Every triangle of the room lies in a coordinate plane, none of the tilted one does.
    EXPECT_EQ(std::count_if(room.begin(), room.end(), axis_aligned), std::ptrdiff_t(room.size()));
    EXPECT_EQ(std::count_if(tilted.begin(), tilted.end(), axis_aligned), 0);
    // A rotation keeps every triangle's shape.
    for (std::size_t i = 0; i < room.size(); i += 97)
      EXPECT_NEAR(tilted[i].area(), room[i].area(), 2e-3 * room[i].area()) << i;
    const Boxd rb = bounds(room), tb = bounds(tilted);
    EXPECT_GT(length(tb.extent() - rb.extent()), 0.1 * length(rb.extent()));
  }
}

TEST(Builtin, RoomMixesHugeAndTinyTriangles) {
  for (std::size_t n : {1000u, 50000u}) {
    const auto tris = make("room", n);
    double lo = INFINITY, hi = 0;
    for (const Triangle& t : tris) {
      lo = std::min(lo, t.area());
      hi = std::max(hi, t.area());
    }
    EXPECT_GT(hi, 1000 * lo) << n;
    // An interior: most of the surface is in large triangles (within 100x of the largest), while
    // two in five triangles or more are smaller than that.
    std::size_t small = 0;
    double large_area = 0;
    for (const Triangle& t : tris) {
      small += t.area() < 0.01 * hi;
      if (t.area() >= 0.01 * hi) large_area += t.area();
    }
    EXPECT_GT(small, tris.size() * 2 / 5) << n;
    EXPECT_GT(large_area, 0.5 * total_area(tris)) << n;
  }
}

TEST(Builtin, SliversAreLongThinAndDiagonal) {
  const auto tris = make("slivers", 5000, 3);
  for (const Triangle& t : tris) {
    const double e = longest_edge(t);
    // longest edge / height over it = e^2 / (2 area)
    ASSERT_GT(e * e / (2 * t.area()), 50.0);
    // The box is fat in every axis: at least a quarter of the longest edge.
    const Vec3f ext = t.bounds().extent();
    ASSERT_GT(std::min({ext.x, ext.y, ext.z}), 0.25 * e);
  }
}

// What the slivers are for: Embree's spatial-split builder must split many of them, and gain by
// it, where it leaves the well-shaped sphere triangles alone.
TEST(Builtin, SliversMakeTheSpatialSplitBuilderSplit) {
  BuildOptions options;
  options.threads = 1;
  const auto slivers = make("slivers", 600, 5);
  const Bvh medium = build(slivers, "embree-medium", options);
  const Bvh high = build(slivers, "embree-high", options);
  EXPECT_EQ(medium.refs.size(), slivers.size());
  EXPECT_GT(high.refs.size(), slivers.size() * 13 / 10);
  EXPECT_LT(sah(high, options.cost), 0.95 * sah(medium, options.cost));
  const auto spheres = make("spheres", 600, 5);
  EXPECT_LT(build(spheres, "embree-high", options).refs.size(), spheres.size() * 105 / 100);
}

TEST(Builtin, SpheresHaveUniformWellShapedTriangles) {
  const auto tris = make("spheres", 20000, 4);
  double lo = INFINITY, hi = 0;
  for (const Triangle& t : tris) {
    lo = std::min(lo, t.area());
    hi = std::max(hi, t.area());
    const double e = longest_edge(t);
    ASSERT_LT(e * e / (2 * t.area()), 4.0);
  }
  EXPECT_LT(hi, 10 * lo);
}

// Boxes that overlap the box of a triangle, averaged over a sample: brute force.
double mean_overlaps(const std::vector<Triangle>& tris, std::size_t step) {
  std::size_t hits = 0, samples = 0;
  for (std::size_t i = 0; i < tris.size(); i += step, ++samples) {
    const Boxf b = tris[i].bounds();
    for (std::size_t j = 0; j < tris.size(); ++j) hits += j != i && b.overlaps(tris[j].bounds());
  }
  return double(hits) / double(samples);
}

TEST(Builtin, SoupOverlapsFarMoreThanSpheres) {
  EXPECT_GT(mean_overlaps(make("soup", 4000), 40), 50.0);
  EXPECT_LT(mean_overlaps(make("spheres", 4000), 40), 20.0);
}

TEST(Builtin, FoliageIsLeavesInCrownsOverAGround) {
  const auto tris = make("foliage", 20000, 9);
  const Boxd b = bounds(tris);
  EXPECT_EQ(b.lo.y, 0.0);
  std::size_t ground = 0, high_leaves = 0;
  for (const Triangle& t : tris) {
    const Boxf tb = t.bounds();
    if (tb.lo.y == 0 && tb.hi.y == 0) ++ground;
    if (tb.lo.y > 1.0 && longest_edge(t) < 0.2) ++high_leaves;
  }
  EXPECT_GT(ground, 0u);
  EXPECT_LT(ground, tris.size() / 20);
  EXPECT_GT(high_leaves, tris.size() * 9 / 10);
  // Leaves come in quads: triangles 2k and 2k + 1 of a leaf share a diagonal.
  const std::size_t first_leaf = tris.size() - 2;
  EXPECT_EQ(tris[first_leaf].v0, tris[first_leaf + 1].v0);
  EXPECT_EQ(tris[first_leaf].v2, tris[first_leaf + 1].v1);
}

TEST(Builtin, ParsesSpecs) {
  const BuiltinSpec a = parse_builtin_spec("builtin:room");
  EXPECT_EQ(a.kind, "room");
  EXPECT_EQ(a.tris, 0u);
  EXPECT_EQ(a.seed, 1u);
  const BuiltinSpec b = parse_builtin_spec("builtin:soup?tris=5000&seed=18446744073709551615");
  EXPECT_EQ(b.kind, "soup");
  EXPECT_EQ(b.tris, 5000u);
  EXPECT_EQ(b.seed, 18446744073709551615ull);
  const BuiltinSpec c = parse_builtin_spec("builtin:tilted?seed=7&tris=200");
  EXPECT_EQ(c.tris, 200u);
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(builtin_spec_string(a), "builtin:room?tris=100000&seed=1");
  EXPECT_EQ(builtin_spec_string(c), "builtin:tilted?tris=200&seed=7");
  const BuiltinSpec d = parse_builtin_spec(builtin_spec_string(b));
  EXPECT_EQ(d.kind, b.kind);
  EXPECT_EQ(d.tris, b.tris);
  EXPECT_EQ(d.seed, b.seed);
}

// The message of the InputError that `f` throws ("" when it throws nothing).
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Builtin, BadSpecsNameTheProblem) {
  struct Case {
    std::string spec;
    std::vector<std::string> words;
  };
  const std::string kinds = "room, spheres, slivers, soup, foliage, tilted";
  const std::vector<Case> cases = {
      {"room?tris=100", {"builtin:"}},
      {"builtin:castle", {"'castle'", kinds}},
      {"builtin:", {"unknown kind ''", kinds}},
      {"builtin:Room", {"'Room'", kinds}},
      {"builtin:room?size=5", {"unknown parameter 'size'", "tris, seed"}},
      {"builtin:room?tris", {"'tris'", "NAME=VALUE", "tris, seed"}},
      {"builtin:room?tris=1000&", {"''", "NAME=VALUE"}},
      {"builtin:room?", {"''", "NAME=VALUE"}},
      {"builtin:room?tris=abc", {"tris = 'abc'"}},
      {"builtin:room?tris=", {"tris = ''"}},
      {"builtin:room?tris=-5", {"tris = '-5'"}},
      {"builtin:room?tris=12x", {"tris = '12x'"}},
      {"builtin:room?tris= 12", {"tris = ' 12'"}},
      {"builtin:room?seed=18446744073709551616", {"seed = '18446744073709551616'"}},
      {"builtin:room?tris=99", {"tris = 99", "out of range"}},
      {"builtin:room?tris=50000001", {"tris = 50000001", "out of range"}},
      {"builtin:room?tris=99999999999999999999", {"tris = '99999999999999999999'"}},
      {"builtin:room?tris=1000&tris=2000", {"'tris' given twice"}},
  };
  for (const Case& c : cases) {
    const std::string msg = error_of([&] { parse_builtin_spec(c.spec); });
    ASSERT_FALSE(msg.empty()) << c.spec << " was accepted";
    EXPECT_NE(msg.find(c.spec), std::string::npos) << msg;
    for (const std::string& w : c.words) EXPECT_NE(msg.find(w), std::string::npos) << msg;
  }
}

TEST(Builtin, BadSpecObjectsAreRejectedToo) {
  EXPECT_NE(error_of([] {
              make_builtin({"castle", 1000, 1});
            }).find("'castle'"),
            std::string::npos);
  EXPECT_NE(error_of([] { make_builtin({"room", 10, 1}); }).find("tris = 10"), std::string::npos);
  EXPECT_NE(error_of([] { builtin_default_tris("castle"); }).find("'castle'"), std::string::npos);
}

}  // namespace
}  // namespace epobvh
