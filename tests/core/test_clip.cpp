// Triangle-box clipping and polygon splitting against cases worked out by hand.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "epobvh/core/clip.h"

namespace epobvh {
namespace {

Triangle tri(Vec3f a, Vec3f b, Vec3f c) { return {a, b, c}; }
Boxd box(Vec3d lo, Vec3d hi) { return {lo, hi}; }

// The right triangle (0,0,0), (4,0,0), (0,4,0) of area 8 in the plane z = 0; its hypotenuse is
// x + y = 4.
const Triangle kRight = tri({0, 0, 0}, {4, 0, 0}, {0, 4, 0});

TEST(Clip, TriangleInsideIsKeptWhole) {
  const Triangle t = tri({0.25f, 0.25f, 0.5f}, {0.75f, 0.25f, 0.5f}, {0.25f, 0.75f, 0.5f});
  const Polygon p = clip(t, box({0, 0, 0}, {1, 1, 1}));
  ASSERT_EQ(p.n, 3);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(p.v[i], Vec3d(t[i]));
  EXPECT_NEAR(p.area(), 0.125, 1e-12);  // legs 0.5 and 0.5
}

TEST(Clip, TriangleOutsideVanishes) {
  const Triangle t = tri({2, 0, 0}, {3, 0, 0}, {2, 1, 0});
  EXPECT_EQ(clip(t, box({0, 0, 0}, {1, 1, 1})).n, 0);
  EXPECT_EQ(clipped_area(t, box({0, 0, 0}, {1, 1, 1})), 0.0);
  // Outside although the boxes overlap: the box sits beyond the hypotenuse.
  EXPECT_EQ(clipped_area(kRight, box({3, 3, -1}, {4, 4, 1})), 0.0);
}

TEST(Clip, BoxCuttingOffACorner) {
  // x >= 1 keeps the triangle (1,0), (4,0), (1,3): legs 3 and 3, area 4.5.
  const Polygon p = clip(kRight, box({1, -1, -1}, {5, 5, 1}));
  EXPECT_EQ(p.n, 3);
  EXPECT_NEAR(p.area(), 4.5, 1e-12);
  // The square [1,3]^2 minus its corner beyond x + y = 4, the triangle (1,3), (3,1), (3,3) of
  // area 2: area 4 - 2 = 2.
  EXPECT_NEAR(clipped_area(kRight, box({1, 1, -1}, {3, 3, 1})), 2.0, 1e-12);
  // The square [0.5,2.5]^2 minus the corner (1.5,2.5), (2.5,1.5), (2.5,2.5) of area 0.5: a
  // pentagon of area 3.5.
  const Polygon q = clip(kRight, box({0.5, 0.5, -1}, {2.5, 2.5, 1}));
  EXPECT_EQ(q.n, 5);
  EXPECT_NEAR(q.area(), 3.5, 1e-12);
  const Boxd b = q.bounds();
  EXPECT_EQ(b.lo, Vec3d(0.5, 0.5, 0));
  EXPECT_EQ(b.hi, Vec3d(2.5, 2.5, 0));
}

TEST(Clip, TriangleInABoxFacePlaneIsKept) {
  // The box is closed: a triangle in its face z = 1 is inside.
  const Triangle t = tri({0, 0, 1}, {1, 0, 1}, {0, 1, 1});
  EXPECT_NEAR(clipped_area(t, box({0, 0, 0}, {1, 1, 1})), 0.5, 1e-12);
  // In the face plane but sticking out: only the unit square, which lies below x + y = 2.
  const Triangle big = tri({0, 0, 1}, {2, 0, 1}, {0, 2, 1});
  EXPECT_NEAR(clipped_area(big, box({0, 0, 0}, {1, 1, 1})), 1.0, 1e-12);
  // The same triangle in a flat box (lo.z == hi.z), as the box of a floor is.
  EXPECT_NEAR(clipped_area(big, box({0, 0, 1}, {1, 1, 1})), 1.0, 1e-12);
  // Just off the face plane: nothing.
  EXPECT_EQ(clipped_area(big, box({0, 0, 0}, {1, 1, 0.999})), 0.0);
}

TEST(Clip, VerticesOnBoxEdges) {
  // Two corners lie on box edges (x = 1, z = 0.5 with y = 0 and y = 1): nothing is cut and no
  // corner is duplicated.
  const Triangle t = tri({0, 0, 0.5f}, {1, 0, 0.5f}, {1, 1, 0.5f});
  const Polygon p = clip(t, box({0, 0, 0}, {1, 1, 1}));
  EXPECT_EQ(p.n, 3);
  EXPECT_NEAR(p.area(), 0.5, 1e-12);
  // Touching the box at a single corner on its edge x = 1, y = 1: area 0.
  const Triangle touch = tri({1, 1, 0.5f}, {2, 1, 0.5f}, {1, 2, 0.5f});
  const Polygon q = clip(touch, box({0, 0, 0}, {1, 1, 1}));
  EXPECT_EQ(q.area(), 0.0);
  for (int i = 0; i < q.n; ++i) EXPECT_EQ(q.v[i], Vec3d(1, 1, 0.5));
}

TEST(Clip, BoxInsideABigTriangleGivesTheCrossSection) {
  // Plane z = 0.5, hypotenuse x + y = 200: the cross-section of [0,2]x[0,3] is 2 * 3 = 6.
  const Triangle flat = tri({-100, -100, 0.5f}, {300, -100, 0.5f}, {-100, 300, 0.5f});
  EXPECT_NEAR(clipped_area(flat, box({0, 0, 0}, {2, 3, 1})), 6.0, 1e-12);
  // Plane z = x through the unit cube: a 1 x sqrt(2) rectangle (its projection on z = 0 is the
  // unit square, stretched by sqrt(1 + (dz/dx)^2)).
  const Triangle slope = tri({-100, -100, -100}, {300, -100, 300}, {-100, 300, -100});
  EXPECT_NEAR(clipped_area(slope, box({0, 0, 0}, {1, 1, 1})), std::sqrt(2.0), 1e-12);
}

TEST(Split, HalvesSumToTheWhole) {
  // x <= 1 of the right triangle: 8 - 4.5 = 3.5; x >= 1: 4.5 (the corner above).
  const PolygonSplit s = split(to_polygon(kRight), 0, 1.0);
  EXPECT_EQ(s.left.n, 4);
  EXPECT_EQ(s.right.n, 3);
  EXPECT_NEAR(s.left.area(), 3.5, 1e-12);
  EXPECT_NEAR(s.right.area(), 4.5, 1e-12);
  EXPECT_LE(s.left.bounds().hi.x, 1.0);
  EXPECT_GE(s.right.bounds().lo.x, 1.0);
  // y <= 3: everything but the corner triangle (0,3), (1,3), (0,4) of area 0.5.
  const PolygonSplit y = split(to_polygon(kRight), 1, 3.0);
  EXPECT_NEAR(y.left.area(), 7.5, 1e-12);
  EXPECT_NEAR(y.right.area(), 0.5, 1e-12);
}

TEST(Split, PlaneMissingOrThroughAVertex) {
  const PolygonSplit miss = split(to_polygon(kRight), 0, 10.0);
  EXPECT_NEAR(miss.left.area(), 8.0, 1e-12);
  EXPECT_EQ(miss.right.n, 0);
  // Through the corner (0,0) and the edge x = 0: the left part is that edge, of area 0.
  const PolygonSplit edge = split(to_polygon(kRight), 0, 0.0);
  EXPECT_EQ(edge.left.area(), 0.0);
  EXPECT_NEAR(edge.right.area(), 8.0, 1e-12);
  // A polygon lying in the plane belongs to both sides.
  const Triangle wall = tri({1, 0, 0}, {1, 2, 0}, {1, 0, 2});
  const PolygonSplit in = split(to_polygon(wall), 0, 1.0);
  EXPECT_NEAR(in.left.area(), 2.0, 1e-12);
  EXPECT_NEAR(in.right.area(), 2.0, 1e-12);
}

TEST(SplitReference, BoxesOfTheHalvesByHand) {
  const Boxf all({0, 0, -1}, {4, 4, 1});
  const BoxSplit s = split_reference(kRight, all, 0, 1.0f);
  // x <= 1: the trapezoid (0,0), (1,0), (1,3), (0,4); x >= 1: the triangle (1,0), (4,0), (1,3).
  EXPECT_EQ(s.left, Boxf({0, 0, 0}, {1, 4, 0}));
  EXPECT_EQ(s.right, Boxf({1, 0, 0}, {4, 3, 0}));
  // Within the box [0,2]^2 the triangle is the whole square: the halves are its halves.
  const BoxSplit q = split_reference(kRight, Boxf({0, 0, -1}, {2, 2, 1}), 0, 1.0f);
  EXPECT_EQ(q.left, Boxf({0, 0, 0}, {1, 2, 0}));
  EXPECT_EQ(q.right, Boxf({1, 0, 0}, {2, 2, 0}));
  // A plane beyond the piece leaves one side empty.
  const BoxSplit e = split_reference(kRight, Boxf({0, 0, -1}, {2, 2, 1}), 1, 3.0f);
  EXPECT_EQ(e.left, Boxf({0, 0, 0}, {2, 2, 0}));
  EXPECT_TRUE(e.right.empty());
}

// Random triangles, boxes and planes: the split areas add up to the clipped area, and the split
// boxes lie inside the given box, on their side of the plane, and contain their pieces.
TEST(SplitReference, RandomCasesKeepTheInvariants) {
  std::mt19937_64 gen(12345);
  std::uniform_real_distribution<float> u(-1.0f, 2.0f);
  for (int k = 0; k < 2000; ++k) {
    const Triangle t =
        tri({u(gen), u(gen), u(gen)}, {u(gen), u(gen), u(gen)}, {u(gen), u(gen), u(gen)});
    Boxf b;
    b.extend(Vec3f(u(gen), u(gen), u(gen))).extend(Vec3f(u(gen), u(gen), u(gen)));
    const int axis = k % 3;
    const float pos = b.lo[axis] + (b.hi[axis] - b.lo[axis]) * float(k % 7) / 6.0f;

    const Polygon piece = clip(t, Boxd(b));
    const PolygonSplit s = split(piece, axis, pos);
    ASSERT_NEAR(s.left.area() + s.right.area(), piece.area(), 1e-9 * (1 + t.area()));
    const BoxSplit r = split_reference(t, b, axis, pos);
    for (const Boxf* half : {&r.left, &r.right}) {
      if (half->empty()) continue;
      ASSERT_TRUE(b.contains(*half)) << k;
    }
    if (!r.left.empty()) {
      ASSERT_LE(r.left.hi[axis], pos);
    }
    if (!r.right.empty()) {
      ASSERT_GE(r.right.lo[axis], pos);
    }
    // The pieces' corners are interpolated in double and may stray from b by an ulp or so.
    for (const auto& [poly, half] : {std::pair{s.left, r.left}, std::pair{s.right, r.right}})
      for (int i = 0; i < poly.n; ++i) {
        Boxd grown(half);
        grown.lo = grown.lo - Vec3d(1e-6);
        grown.hi = grown.hi + Vec3d(1e-6);
        ASSERT_TRUE(grown.contains(poly.v[i])) << k;
      }
  }
}

// round_outward gives the smallest float box around a double box: each bound is the double
// rounded to float, stepped once outward (std::nextafter) where rounding went inward.
TEST(Clip, RoundOutwardIsTheSmallestFloatBoxAround) {
  auto reference_lo = [](double x) {
    const float f = float(x);
    return double(f) > x ? std::nextafter(f, -INFINITY) : f;
  };
  auto reference_hi = [](double x) {
    const float f = float(x);
    return double(f) < x ? std::nextafter(f, INFINITY) : f;
  };
  std::vector<double> xs = {0.0,          -0.0,          1e-46,  -1e-46,  1e-40,
                            -1e-40,       0.1,           -0.1,   1.0 / 3, -1.0 / 3,
                            3.4028235e38, -3.4028235e38, 3.5e38, -3.5e38, 1e300};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  for (int i = 0; i < 1000; ++i) xs.push_back(u(rng));
  for (double x : xs) {
    const Boxf b = round_outward(Boxd(Vec3d(x, x, x), Vec3d(x, x, x)));
    EXPECT_EQ(b.lo.x, reference_lo(x)) << x;
    EXPECT_EQ(b.hi.x, reference_hi(x)) << x;
    EXPECT_LE(double(b.lo.x), x);
    EXPECT_GE(double(b.hi.x), x);
  }
}

// split() gives both halves of clip_half, corner for corner.
TEST(Clip, SplitIsBothHalvesOfClipHalf) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 2000; ++i) {
    Polygon p = to_polygon(Triangle{Vec3f(float(u(rng)), float(u(rng)), float(u(rng))),
                                    Vec3f(float(u(rng)), float(u(rng)), float(u(rng))),
                                    Vec3f(float(u(rng)), 0.0f, float(u(rng)))});
    const int axis = i % 3;
    const double pos = i % 7 == 0 ? 0.0 : u(rng);  // 0 on y: the third corner lies in the plane
    Polygon left, right;
    split(p, axis, pos, left, right);
    const Polygon l = clip_half(p, axis, pos, -1.0), r = clip_half(p, axis, pos, +1.0);
    ASSERT_EQ(left.n, l.n);
    ASSERT_EQ(right.n, r.n);
    for (int k = 0; k < l.n; ++k) EXPECT_TRUE(left.v[k] == l.v[k]);
    for (int k = 0; k < r.n; ++k) EXPECT_TRUE(right.v[k] == r.v[k]);
  }
}

}  // namespace
}  // namespace epobvh
