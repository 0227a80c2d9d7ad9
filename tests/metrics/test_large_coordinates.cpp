// Large coordinates: a scene scaled by a power of two up to the edge of the coordinate range
// (docs/formats.md) must give the same trees, SAH, EPO, predictor and traversal counts as the
// scene itself. Scaling by 2^k is exact in floating point (no rounding, no overflow in range), so
// the only correct answer is "the same numbers": an independent result that needs no
// reference values.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "epobvh/builder/build.h"
#include "epobvh/core/coordinate_range.h"
#include "epobvh/core/error.h"
#include "epobvh/core/scene_io.h"
#include "epobvh/metrics/epo.h"
#include "epobvh/metrics/predictor.h"
#include "epobvh/metrics/ray_stats.h"
#include "epobvh/metrics/sah.h"
#include "test_support.h"

namespace epobvh {
namespace {

const std::vector<Triangle>& room() {
  static const std::vector<Triangle> t = load_scene("builtin:room?tris=2000").triangles;
  return t;
}

double largest_coordinate(const std::vector<Triangle>& tris) {
  double far = 0;
  for (const Triangle& t : tris)
    for (int k = 0; k < 3; ++k) far = std::max(far, max_abs(t[k]));
  return far;
}

// The largest power of two that keeps every coordinate within the scene range.
float edge_scale(const std::vector<Triangle>& tris) {
  return std::ldexp(1.0f,
                    int(std::floor(std::log2(kMaxSceneCoordinate / largest_coordinate(tris)))));
}

// The scaled scene, written as an OBJ and loaded back, so that the loader accepts it too.
std::vector<Triangle> scaled_room(const test::TempDir& dir, float s) {
  const std::string path = dir.file("scaled.obj");
  std::ofstream out(path);
  out.precision(9);
  for (const Triangle& t : room())
    for (int k = 0; k < 3; ++k)
      out << "v " << t[k].x * s << ' ' << t[k].y * s << ' ' << t[k].z * s << '\n';
  for (std::size_t i = 0; i < room().size(); ++i)
    out << "f " << 3 * i + 1 << ' ' << 3 * i + 2 << ' ' << 3 * i + 3 << '\n';
  out.close();
  return load_scene(path).triangles;
}

TEST(LargeCoordinates, TheScaledSceneLoadsExactly) {
  test::TempDir dir;
  const float s = edge_scale(room());
  const std::vector<Triangle> big = scaled_room(dir, s);
  EXPECT_GT(largest_coordinate(big), kMaxSceneCoordinate / 2);
  ASSERT_EQ(big.size(), room().size());
  for (std::size_t i = 0; i < big.size(); ++i)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(big[i][k], room()[i][k] * s) << i;
  // Twice as large is beyond the range.
  EXPECT_THROW(scaled_room(dir, 2 * s), InputError);
}

TEST(LargeCoordinates, EveryBuilderAndMetricIsScaleInvariant) {
  test::TempDir dir;
  const std::vector<Triangle> big = scaled_room(dir, edge_scale(room()));
  const CostConstants cost;
  for (const char* builder : {"sah", "sweep", "median", "sbvh", "epo", "embree-high"}) {
    SCOPED_TRACE(builder);
    const Bvh a = build(room(), builder, {}), b = build(big, builder, {});
    ASSERT_EQ(a.nodes.size(), b.nodes.size());
    EXPECT_DOUBLE_EQ(sah(a, cost), sah(b, cost));
    const EpoResult ea = epo(a, room()), eb = epo(b, big);
    EXPECT_NEAR(ea.epo, eb.epo, 1e-9 * ea.epo);
    EXPECT_NEAR(predictor(sah(a, cost), ea.epo, 0.5), predictor(sah(b, cost), eb.epo, 0.5),
                1e-9 * ea.epo);
    EXPECT_TRUE(std::isfinite(eb.epo) && eb.epo > 0);
  }
}

TEST(LargeCoordinates, TraversalCountsAndEmbreeAgreeAtTheEdge) {
  test::TempDir dir;
  const std::vector<Triangle> big = scaled_room(dir, edge_scale(room()));
  const std::vector<RaySetSpec> specs = {{RayKind::primary, 64 * 48, 64, 48},
                                         {RayKind::diffuse, 4000, 0, 0},
                                         {RayKind::ao, 4000, 0, 0}};
  const Bvh a = build(room(), "sah", {}), b = build(big, "sah", {});
  const TraceReport ra = measure_traversal(a, room(), generate_rays(room(), specs, {}), {});
  const TraceReport rb = measure_traversal(b, big, generate_rays(big, specs, {}), {});
  ASSERT_EQ(rb.sets.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(to_string(ra.sets[i].kind));
    EXPECT_GT(rb.sets[i].hits, 0u);
    EXPECT_EQ(ra.sets[i].hits, rb.sets[i].hits);
    EXPECT_DOUBLE_EQ(ra.sets[i].mean_cost, rb.sets[i].mean_cost);
    EXPECT_DOUBLE_EQ(ra.sets[i].lcv, rb.sets[i].lcv);
    EXPECT_GE(rb.sets[i].embree_agreement, 0.999);
  }
}

}  // namespace
}  // namespace epobvh
