// The triangle-box clipped area of core/clip.h against CGAL with exact rational arithmetic:
// CGAL::intersection(Triangle_3, Iso_cuboid_3) gives the exact polygon, whose area is exact up to
// the final square root. The only translation unit that includes CGAL (it compiles slowly).

#include <CGAL/Exact_rational.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/intersections.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "epobvh/core/clip.h"
#include "test_epo_util.h"

namespace epobvh {
namespace {

using K = CGAL::Simple_cartesian<CGAL::Exact_rational>;

K::Point_3 exact(const Vec3f& p) { return {p.x, p.y, p.z}; }

// Half the length of the sum of the fan's cross products, all exact but the square root.
double exact_area(const std::vector<K::Point_3>& poly) {
  K::Vector_3 sum(0, 0, 0);
  for (std::size_t i = 1; i + 1 < poly.size(); ++i)
    sum = sum + CGAL::cross_product(poly[i] - poly[0], poly[i + 1] - poly[0]);
  return 0.5 * std::sqrt(CGAL::to_double(sum.squared_length()));
}

double cgal_clipped_area(const Triangle& t, const Boxf& b) {
  const K::Triangle_3 tri(exact(t.v0), exact(t.v1), exact(t.v2));
  const K::Iso_cuboid_3 cube(exact(b.lo), exact(b.hi));
  const auto result = CGAL::intersection(tri, cube);
  if (!result) return 0.0;
  if (const auto* p = boost::get<std::vector<K::Point_3>>(&*result)) return exact_area(*p);
  if (const auto* s = boost::get<K::Triangle_3>(&*result))
    return exact_area({s->vertex(0), s->vertex(1), s->vertex(2)});
  return 0.0;  // a point or a segment
}

// 1e-6 relative to the exact area; a piece of exact area zero may come out as rounding noise
// far below the triangle's own area.
void expect_matches(const Triangle& t, const Boxf& b) {
  const double expected = cgal_clipped_area(t, b);
  const double got = clipped_area(t, Boxd(b));
  const double tolerance = expected > 0 ? 1e-6 * expected : 1e-12 * t.area();
  EXPECT_NEAR(got, expected, tolerance)
      << "triangle (" << t.v0.x << " " << t.v0.y << " " << t.v0.z << ") (" << t.v1.x << " "
      << t.v1.y << " " << t.v1.z << ") (" << t.v2.x << " " << t.v2.y << " " << t.v2.z << ") box ("
      << b.lo.x << " " << b.lo.y << " " << b.lo.z << ") (" << b.hi.x << " " << b.hi.y << " "
      << b.hi.z << ")";
}

Boxf random_box(test::Rng& rng) {
  Boxf b;
  b.extend(rng.point(-1, 1)).extend(rng.point(-1, 1));
  return b;
}

TEST(ClipCgal, RandomTrianglesAndBoxes) {
  test::Rng rng(21);
  int overlapping = 0;
  for (int i = 0; i < 3000; ++i) {
    const Triangle t{rng.point(-1, 1), rng.point(-1, 1), rng.point(-1, 1)};
    const Boxf b = random_box(rng);
    expect_matches(t, b);
    overlapping += cgal_clipped_area(t, b) > 0;
  }
  EXPECT_GT(overlapping, 1000);  // the cases do exercise clipping
}

TEST(ClipCgal, TriangleInABoxFacePlane) {
  const Boxf b{{0, 0, 0}, {1, 1, 1}};
  test::Rng rng(22);
  for (int i = 0; i < 200; ++i) {
    Triangle t{rng.point(-1, 2), rng.point(-1, 2), rng.point(-1, 2)};
    const float face = (i % 2) ? 0.0f : 1.0f;
    t.v0.z = t.v1.z = t.v2.z = face;  // on the bottom or top face
    expect_matches(t, b);
    Triangle u = t;
    std::swap(u.v0.x, u.v0.z);  // on an x face
    std::swap(u.v1.x, u.v1.z);
    std::swap(u.v2.x, u.v2.z);
    expect_matches(u, b);
  }
  const Triangle whole_face{{0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
  EXPECT_NEAR(clipped_area(whole_face, Boxd(b)), 0.5, 1e-15);
}

TEST(ClipCgal, VertexOnABoxEdge) {
  const Boxf b{{0, 0, 0}, {1, 1, 1}};
  test::Rng rng(23);
  for (int i = 0; i < 300; ++i) {
    const float s = rng.range(0, 1);
    const Vec3f on_edge =
        (i % 3 == 0) ? Vec3f(s, 0, 0) : (i % 3 == 1 ? Vec3f(1, s, 1) : Vec3f(0, 1, s));
    expect_matches({on_edge, rng.point(-1, 2), rng.point(-1, 2)}, b);
    expect_matches({on_edge, rng.point(0, 1), rng.point(0, 1)}, b);  // inside, touching
  }
}

TEST(ClipCgal, AxisAlignedAndSliverTriangles) {
  test::Rng rng(24);
  for (int i = 0; i < 300; ++i) {
    const Boxf b = random_box(rng);
    Triangle axis_aligned{rng.point(-1, 1), rng.point(-1, 1), rng.point(-1, 1)};
    axis_aligned.v1.y = axis_aligned.v2.y = axis_aligned.v0.y;
    axis_aligned.v2.x = axis_aligned.v0.x;  // a right triangle in y = const
    expect_matches(axis_aligned, b);
    const Vec3f a = rng.point(-1.5, 1.5), c = rng.point(-1.5, 1.5);
    const Triangle sliver{a, c, c + Vec3f(1e-5f, -2e-5f, 1e-5f) * float(1 + i % 4)};
    expect_matches(sliver, b);
  }
}

TEST(ClipCgal, BoxInsideTheTriangle) {
  test::Rng rng(25);
  for (int i = 0; i < 300; ++i) {
    const Boxf b{{-0.1f, -0.1f, -0.1f}, {0.1f, 0.1f, 0.1f}};
    // A large triangle through the box at a random tilt.
    const Vec3f n = rng.point(-1, 1);
    const Vec3f u = normalize(cross(n, Vec3f(0.3f, 1, 0.2f))), v = normalize(cross(n, u));
    const Vec3f o = rng.point(-0.05, 0.05);
    expect_matches({o + u * 50.0f, o - u * 25.0f + v * 40.0f, o - u * 25.0f - v * 40.0f}, b);
  }
}

TEST(ClipCgal, FlatBoxesAndDisjointCases) {
  test::Rng rng(26);
  for (int i = 0; i < 200; ++i) {
    Boxf flat = random_box(rng);
    flat.hi[i % 3] = flat.lo[i % 3];  // a leaf box around planar geometry
    expect_matches({rng.point(-1, 1), rng.point(-1, 1), rng.point(-1, 1)}, flat);
  }
  const Triangle t{{2, 2, 2}, {3, 2, 2}, {2, 3, 2}};
  EXPECT_EQ(clipped_area(t, Boxd(Boxf{{0, 0, 0}, {1, 1, 1}})), 0.0);
  EXPECT_EQ(cgal_clipped_area(t, Boxf{{0, 0, 0}, {1, 1, 1}}), 0.0);
}

}  // namespace
}  // namespace epobvh
