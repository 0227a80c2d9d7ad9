// EPO sampled at the rays' hit points: a hand-derived tree, and on a real tree with end points
// drawn uniformly by area its mean is the exact EPO (clipping, metrics/epo.h) to Monte Carlo
// precision.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "epobvh/builder/build.h"
#include "epobvh/core/parallel.h"
#include "epobvh/core/validate.h"
#include "epobvh/metrics/epo.h"
#include "epobvh/metrics/sampled_epo.h"
#include "test_traversal_support.h"

namespace epobvh {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// T0 lies flat at z = 0 in leaf A; T1, the plane z = -1 + 2x + 2y over x + y <= 1, is leaf B,
// whose box [0,1]^2 x [-1,1] holds the part of T0 near the origin. A ray from below at
// (0.9, 0.05) hits T0 (t = 5) before T1 (z = 0.9): its end point lies in B, which does not hold
// T0, so it meets C_B = c_i * 1. One at (1.5, 0.2) hits T0 outside B: 0. A miss: 0.
TEST(SampledEpo, HandDerivedTree) {
  const std::vector<Triangle> tris = {{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}},
                                      {{0, 0, -1}, {1, 0, 1}, {0, 1, 1}}};
  Bvh bvh;
  bvh.triangle_count = 2;
  bvh.refs = {0, 1};
  bvh.nodes = {{Boxf({0, 0, -1}, {2, 2, 1}), 1, 0},
               {Boxf({0, 0, 0}, {2, 2, 0}), 0, 1},
               {Boxf({0, 0, -1}, {1, 1, 1}), 1, 1}};
  ASSERT_TRUE(validate(bvh, tris).empty());
  RaySet set;
  set.kind = RayKind::diffuse;
  for (const Vec3f o : {Vec3f{0.9f, 0.05f, -5}, Vec3f{1.5f, 0.2f, -5}, Vec3f{5, 5, -5}})
    set.rays.push_back({o, 0.0f, {0, 0, 1}, kInf});
  const TraceCounts counts = trace(Traverser(bvh, tris), set);
  ASSERT_EQ(counts.triangle[0], 0u);
  ASSERT_EQ(counts.t[0], 5.0f);
  ASSERT_EQ(counts.triangle[1], 0u);
  ASSERT_FALSE(std::isfinite(counts.t[2]));
  EXPECT_DOUBLE_EQ(EpoSampler(bvh).mean(set, counts, CostConstants{1.2, 1.0}), 1.0 / 3);
  EXPECT_DOUBLE_EQ(EpoSampler(bvh).mean(set, counts, CostConstants{1.2, 2.0}), 2.0 / 3);
}

// End points drawn uniformly by area make the sampled EPO a Monte Carlo estimate of EPO itself:
// EPO = (1/A_P) sum_n C_n Area((S \ Q(n)) ∩ B_n) = E_p[sum_n C_n 1(p in B_n, tri(p) not in Q(n))].
TEST(SampledEpo, UniformEndPointsGiveTheExactEpo) {
  std::vector<Triangle> tris = test::soup_in_box(1500, 9);
  tris.erase(tris.begin(), tris.begin() + 12);  // no box walls: no surface on box faces
  const CostConstants cost{1.2, 1.0};
  // sbvh references some triangles from several leaves: a triangle is under a node if any is.
  for (const char* builder : {"sah", "median", "sbvh"}) {
    BuildOptions o;
    const Bvh bvh = build(tris, builder, o);
    if (std::string(builder) == "sbvh") ASSERT_GT(bvh.refs.size(), tris.size());
    std::vector<double> cdf;
    double area = 0;
    for (const Triangle& t : tris) cdf.push_back(area += t.area());
    test::TestRng rng{31};
    RaySet set;
    set.kind = RayKind::diffuse;
    TraceCounts counts;
    const int samples = 200000;
    for (int i = 0; i < samples; ++i) {
      const double u = rng.uniform(0, 1) * area;
      const std::uint32_t k = std::uint32_t(std::min<std::size_t>(
          std::lower_bound(cdf.begin(), cdf.end(), u) - cdf.begin(), tris.size() - 1));
      float a = rng.uniform(), b = rng.uniform();
      if (a + b > 1) a = 1 - a, b = 1 - b;
      const Triangle& t = tris[k];
      const Vec3f p = t.v0 + (t.v1 - t.v0) * a + (t.v2 - t.v0) * b;
      const Vec3f d{0.36f, 0.48f, 0.8f};
      set.rays.push_back({p - d, 0.0f, d, kInf});
      counts.t.push_back(1.0f);
      counts.triangle.push_back(k);
    }
    EpoOptions eo;
    eo.cost = cost;
    const double exact = epo(bvh, tris, eo).epo;
    const EpoSampler sampler(bvh);
    const double sampled = sampler.mean(set, counts, cost);
    EXPECT_NEAR(sampled / exact, 1, 0.03)
        << builder << ": sampled " << sampled << ", exact " << exact;
    ThreadLimit one(1);
    EXPECT_EQ(sampler.mean(set, counts, cost), sampled) << "thread count";
  }
}

}  // namespace
}  // namespace epobvh
