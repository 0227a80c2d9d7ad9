// Ray sets: the spec parser, determinism, the area-uniform origin sampler (chi-square), the cosine
// direction distribution, the camera and the ray file.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <numbers>

#include "epobvh/core/coordinate_range.h"
#include "epobvh/core/error.h"
#include "epobvh/core/parallel.h"
#include "epobvh/metrics/ray_stats.h"
#include "epobvh/metrics/rays.h"
#include "test_support.h"

namespace epobvh {
namespace {

std::string error_of(auto&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RaySpec, ParsesTheIssueExample) {
  const auto s = parse_ray_spec("diffuse:1000000,primary:1024x768,ao:1000000");
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].kind, RayKind::diffuse);
  EXPECT_EQ(s[0].count, 1000000u);
  EXPECT_EQ(s[1].kind, RayKind::primary);
  EXPECT_EQ(s[1].width, 1024u);
  EXPECT_EQ(s[1].height, 768u);
  EXPECT_EQ(s[1].count, 1024u * 768u);
  EXPECT_EQ(s[2].kind, RayKind::ao);
}

TEST(RaySpec, ErrorsNameTheBadPart) {
  for (const char* bad :
       {"diffuse:0", "primary:10x", "primary:x5", "foo:3", "diffuse", "diffuse:12a", "ao:-4"}) {
    const std::string spec = std::string("ao:5,") + bad;
    const std::string msg = error_of([&] { parse_ray_spec(spec); });
    EXPECT_NE(msg.find(std::string("'") + bad + "'"), std::string::npos) << msg;
  }
  EXPECT_NE(error_of([] { parse_ray_spec("ao:5,,diffuse:4"); }).find("empty"), std::string::npos);
  EXPECT_NE(error_of([] { parse_ray_spec("ao:5,ao:4"); }).find("repeats"), std::string::npos);
}

// Triangle 0 of area 1/2 in z = 0, triangle 1 of area 3/2 (ratio 1 : 3) in z = 10.
std::vector<Triangle> two_triangles() {
  return {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, 10}, {3, 0, 10}, {0, 1, 10}}};
}

RaySet diffuse(const std::vector<Triangle>& t, std::uint64_t n, std::uint64_t seed = 1) {
  RayOptions o;
  o.seed = seed;
  return generate_rays(t, RaySetSpec{RayKind::diffuse, n, 0, 0}, o);
}

TEST(DiffuseRays, OriginsAreAreaUniformChiSquare) {
  const RaySet s = diffuse(two_triangles(), 40000);
  // Cells: triangle 0, and triangle 1 cut into its four midpoint sub-triangles (3/8 each).
  double count[5] = {};
  for (const Ray& r : s.rays) {
    if (r.org.z < 5) {
      ++count[0];
      continue;
    }
    const double x = r.org.x / 3.0, y = r.org.y;  // the unit right triangle's coordinates
    const int cell = x > 0.5 ? 1 : (y > 0.5 ? 2 : (x + y < 0.5 ? 3 : 4));
    ++count[cell];
  }
  const double expected[5] = {0.25, 0.1875, 0.1875, 0.1875, 0.1875};
  double chi2 = 0;
  for (int i = 0; i < 5; ++i) {
    const double e = expected[i] * double(s.rays.size());
    chi2 += (count[i] - e) * (count[i] - e) / e;
  }
  EXPECT_LT(chi2, 18.47);  // 4 degrees of freedom, p = 0.001
}

TEST(DiffuseRays, DirectionsAreCosineDistributedOnBothSides) {
  const std::vector<Triangle> t = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}};
  const RaySet s = diffuse(t, 40000, 3);
  // For a cosine distribution cos^2(theta) is uniform on [0, 1]: 10 equal bins.
  double bins[10] = {}, up = 0;
  const double diag = std::sqrt(2.0), offset = 1e-5 * diag;
  for (const Ray& r : s.rays) {
    EXPECT_NEAR(length(Vec3d(r.dir)), 1.0, 1e-6);
    const double c = r.dir.z;
    ++bins[std::min(9, int(c * c * 10))];
    up += c > 0;
    // Lifted off the surface on the side the ray leaves from.
    EXPECT_NEAR(r.org.z, c > 0 ? offset : -offset, 1e-9);
    EXPECT_EQ(r.tmax, std::numeric_limits<float>::infinity());
  }
  const double e = double(s.rays.size()) / 10;
  double chi2 = 0;
  for (double b : bins) chi2 += (b - e) * (b - e) / e;
  EXPECT_LT(chi2, 27.88);  // 9 degrees of freedom, p = 0.001
  EXPECT_NEAR(up / double(s.rays.size()), 0.5, 0.01);
}

TEST(DiffuseRays, ZeroAreaTrianglesAreNeverOrigins) {
  std::vector<Triangle> t = {{{0, 0, 5}, {1, 1, 5}, {2, 2, 5}},
                             {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
                             {{3, 3, 3}, {3, 3, 3}, {4, 4, 4}}};
  for (const Ray& r : diffuse(t, 5000).rays) EXPECT_LT(std::fabs(r.org.z), 1e-3);
}

TEST(AoRays, HaveTheMaximumDistance) {
  RayOptions o;
  o.ao_distance = 0.25;
  const RaySet s = generate_rays(two_triangles(), RaySetSpec{RayKind::ao, 100, 0, 0}, o);
  const double diag = std::sqrt(3.0 * 3.0 + 1.0 + 100.0);
  for (const Ray& r : s.rays) EXPECT_NEAR(r.tmax, 0.25 * diag, 1e-5);
}

TEST(RaySets, DeterministicForSeedAndThreads) {
  const std::vector<Triangle> t = two_triangles();
  const auto bytes = [](const RaySet& s) {
    return std::vector<char>(reinterpret_cast<const char*>(s.rays.data()),
                             reinterpret_cast<const char*>(s.rays.data() + s.rays.size()));
  };
  std::vector<char> one, two;
  {
    ThreadLimit l(1);
    one = bytes(diffuse(t, 20000, 5));
  }
  {
    ThreadLimit l(2);
    two = bytes(diffuse(t, 20000, 5));
  }
  EXPECT_EQ(one, two);
  EXPECT_NE(one, bytes(diffuse(t, 20000, 6)));
}

TEST(PrimaryRays, PassThroughPixelCentres) {
  RayOptions o;
  o.has_camera = true;
  o.camera = {{0, 0, 10}, {0, 0, 0}, {0, 1, 0}, 90};
  const RaySet s = generate_rays(two_triangles(), RaySetSpec{RayKind::primary, 15, 5, 3}, o);
  ASSERT_EQ(s.rays.size(), 15u);
  // The centre pixel looks at the target; the top-centre pixel centre sits at 1/3 of the
  // half-height tan(45 deg) = 1 above it (row 0 is the top); x grows to the right.
  EXPECT_NEAR(s.rays[7].dir.z, -1.0, 1e-6);
  EXPECT_NEAR(s.rays[2].dir.y / -s.rays[2].dir.z, 2.0 / 3.0, 1e-6);
  EXPECT_NEAR(s.rays[2].dir.x, 0.0, 1e-6);
  // The aspect ratio 5/3 widens the horizontal field: pixel 4 of row 1 sits at 4/5 * 5/3.
  EXPECT_NEAR(s.rays[9].dir.x / -s.rays[9].dir.z, 4.0 / 5.0 * 5.0 / 3.0, 1e-6);
  for (const Ray& r : s.rays) EXPECT_EQ(r.org, Vec3f(0, 0, 10));
}

TEST(Camera, ParsesEntriesAndNamesErrors) {
  const Camera c = parse_camera("eye=1,2,3 target=0,0,0;fov=45", "--camera", Camera{});
  EXPECT_EQ(c.eye, Vec3f(1, 2, 3));
  EXPECT_EQ(c.fov_y, 45.0f);
  EXPECT_EQ(c.up, Vec3f(0, 1, 0));
  EXPECT_NE(error_of([] { parse_camera("eye=1,2", "--camera", Camera{}); }).find("--camera"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              parse_camera("# view\neye=1,2,3\nzoom=2\n", "cam.txt", Camera{});
            }).find("cam.txt:3"),
            std::string::npos);
  EXPECT_THROW(parse_camera("eye=0,0,0 target=0,0,0", "x", Camera{}), InputError);
  EXPECT_THROW(parse_camera("up=0,0,-1", "x", Camera{}), InputError);  // parallel to the view
}

TEST(Camera, DefaultFramesTheBounds) {
  const Boxf b({-1, -1, -1}, {1, 1, 1});
  const Camera c = default_camera(b);
  EXPECT_EQ(c.target, Vec3f(0, 0, 0));
  // The bounding sphere (radius sqrt 3) fills the 60 degree field: distance 2 sqrt 3.
  EXPECT_NEAR(length(Vec3d(c.eye)), 2.0 * std::sqrt(3.0), 1e-5);
  EXPECT_FALSE(b.contains(c.eye));
}

TEST(RayFile, RoundTripsAndRejectsDamage) {
  test::TempDir dir;
  RayFile f;
  f.scene_fingerprint = 0x1234;
  f.sets.push_back(diffuse(two_triangles(), 100));
  RayOptions o;
  f.sets.push_back(generate_rays(two_triangles(), RaySetSpec{RayKind::primary, 12, 4, 3}, o));
  const std::string path = dir.file("rays.bin");
  write_rays(path, f);
  const RayFile g = read_rays(path);
  EXPECT_EQ(g.scene_fingerprint, 0x1234u);
  ASSERT_EQ(g.sets.size(), 2u);
  EXPECT_EQ(g.sets[1].width, 4u);
  EXPECT_EQ(g.sets[1].kind, RayKind::primary);
  ASSERT_EQ(g.sets[0].rays.size(), 100u);
  EXPECT_EQ(std::memcmp(g.sets[0].rays.data(), f.sets[0].rays.data(), 100 * sizeof(Ray)), 0);

  std::ifstream in(path, std::ios::binary);
  std::string bytes{std::istreambuf_iterator<char>(in), {}};
  const auto rewrite = [&](const std::string& b) {
    std::ofstream(dir.file("bad.bin"), std::ios::binary) << b;
    return error_of([&] { read_rays(dir.file("bad.bin")); });
  };
  EXPECT_NE(rewrite(bytes.substr(0, bytes.size() - 5)).find("truncated at byte"),
            std::string::npos);
  EXPECT_NE(rewrite("XX" + bytes.substr(2)).find("bad magic"), std::string::npos);
  // A NaN in the direction of ray 3 of the first set: header 24 + set header 32 + 3 * 32.
  std::string nan = bytes;
  const float q = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(nan.data() + 24 + 32 + 3 * 32 + 16, &q, 4);
  EXPECT_NE(rewrite(nan).find("byte 152"), std::string::npos) << rewrite(nan);
}

// A set header whose count claims far more rays than the file holds (a fuzzer's find: the reader
// allocated for the count first) is a truncation error at the rays, before any allocation.
TEST(RayFile, AHugeCountIsATruncationNotAnAllocation) {
  test::TempDir dir;
  RayFile f;
  f.sets.push_back(diffuse(two_triangles(), 1));
  const std::string path = dir.file("rays.bin");
  write_rays(path, f);
  std::ifstream in(path, std::ios::binary);
  std::string bytes{std::istreambuf_iterator<char>(in), {}};
  const std::uint64_t count = std::uint64_t(1) << 27;  // within the ray limit: 4 GiB of rays
  std::memcpy(bytes.data() + 24 + 24, &count, 8);
  std::ofstream(path, std::ios::binary) << bytes;
  const std::string msg = error_of([&] { read_rays(path); });
  EXPECT_NE(msg.find("truncated at byte 56: the rays needs 4294967296 bytes, 40 remain"),
            std::string::npos)
      << msg;
}

// An empty set reads back as empty (a fuzzer's find under UBSan: its zero-byte copy went to the
// null data() of the empty vector).
TEST(RayFile, AnEmptySetReadsBack) {
  test::TempDir dir;
  RayFile f;
  f.sets.emplace_back();
  f.sets.push_back(diffuse(two_triangles(), 2));
  const std::string path = dir.file("rays.bin");
  write_rays(path, f);
  const RayFile g = read_rays(path);
  ASSERT_EQ(g.sets.size(), 2u);
  EXPECT_TRUE(g.sets[0].rays.empty());
  EXPECT_EQ(g.sets[1].rays.size(), 2u);
}

// An edit that leaves every ray valid (ray 3's origin moved) is caught by the checksum, at the
// checksum's offset: the 24-byte header, two set headers and 100 + 12 rays.
TEST(RayFile, ChecksumCatchesAnEditThatKeepsTheRaysValid) {
  test::TempDir dir;
  RayFile f;
  f.sets.push_back(diffuse(two_triangles(), 100));
  f.sets.push_back(generate_rays(two_triangles(), RaySetSpec{RayKind::primary, 12, 4, 3}, {}));
  const std::string path = dir.file("rays.bin");
  write_rays(path, f);
  std::ifstream in(path, std::ios::binary);
  std::string bytes{std::istreambuf_iterator<char>(in), {}};
  const std::size_t sum_at = 24 + 2 * 32 + 112 * 32;
  ASSERT_EQ(bytes.size(), sum_at + 8);
  float x = 0;
  std::memcpy(&x, bytes.data() + 24 + 32 + 3 * 32, 4);
  x += 0.5f;
  std::memcpy(bytes.data() + 24 + 32 + 3 * 32, &x, 4);
  std::ofstream(path, std::ios::binary) << bytes;
  const std::string msg = error_of([&] { read_rays(path); });
  EXPECT_NE(msg.find(fmt::format("byte {}: checksum mismatch", sum_at)), std::string::npos) << msg;

  // A file of version 1 (no checksum) is refused with the reason, not read unchecked.
  const std::uint32_t one = 1;
  std::memcpy(bytes.data() + 8, &one, 4);
  std::ofstream(path, std::ios::binary) << bytes.substr(0, sum_at);
  EXPECT_NE(error_of([&] { read_rays(path); }).find("version 1 has no checksum"),
            std::string::npos);
}

}  // namespace
}  // namespace epobvh

namespace epobvh {
namespace {

// The limits of docs/traversal.md, checked when the spec is parsed: nothing is allocated.
TEST(RaySpec, SizesAreCheckedAgainstTheLimit) {
  EXPECT_EQ(parse_ray_spec("primary:16384x16384")[0].count, kMaxRays);
  EXPECT_NE(error_of([] { parse_ray_spec("primary:65536x65536"); }).find("16384 pixels"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_ray_spec("diffuse:268435457"); }).find("more than 268435456"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_ray_spec("primary:16384x16384,ao:1"); }).find("in all"),
            std::string::npos);
}

// Hand cases of a ray either side of every bound.
TEST(RayChecks, ValidRayHoldsEveryBound) {
  const float big = float(kMaxRayCoordinate);  // 1e13 rounds to a float below 1e13
  ASSERT_LE(double(big), kMaxRayCoordinate);
  const float beyond = std::nextafter(big, INFINITY);
  const float inf = INFINITY;
  EXPECT_TRUE(valid_ray({{big, -big, 0}, 0, {0, 0, 1}, inf}));
  EXPECT_FALSE(valid_ray({{beyond, 0, 0}, 0, {0, 0, 1}, inf}));
  EXPECT_TRUE(valid_ray({{0, 0, 0}, 0, {big, 0, 0}, 1}));
  EXPECT_FALSE(valid_ray({{0, 0, 0}, 0, {1e30f, 0, 0}, 1}));
  EXPECT_FALSE(valid_ray({{NAN, 0, 0}, 0, {0, 0, 1}, 1}));
  EXPECT_FALSE(valid_ray({{0, 0, 0}, 0, {0, 0, 0}, 1}));
  // The shortest direction: its squared length stays a normal float. 3.2e-36 (a fuzz finding)
  // squares to 0 in float.
  float shortest = float(kMinRayDirection);
  if (double(shortest) < kMinRayDirection) shortest = std::nextafter(shortest, INFINITY);
  EXPECT_TRUE(valid_ray({{0, 0, 0}, 0, {0, -shortest, 0}, 1}));
  EXPECT_GT(shortest * shortest, std::numeric_limits<float>::min());
  EXPECT_FALSE(valid_ray({{0, 0, 0}, 0, {0, std::nextafter(shortest, 0.0f), 0}, 1}));
  EXPECT_FALSE(valid_ray({{0, 0, 0}, 0, {3.2e-36f, 0, 0}, 1}));
  EXPECT_FALSE(valid_ray({{0, 0, 0}, 2, {0, 0, 1}, 1}));
  EXPECT_FALSE(valid_ray({{0, 0, 0}, 0, {0, 0, 1}, NAN}));
}

// A set Embree would assert on, or that holds NaN, is an InputError before tracing, with the
// Embree check and without it (where the rays would otherwise count as m = 0).
TEST(RayChecks, BadRaysNeverReachTheTraversal) {
  const std::vector<Triangle> tris = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}};
  Bvh bvh;
  bvh.nodes.push_back({tris[0].bounds(), 0, 1});
  bvh.refs = {0};
  bvh.triangle_count = 1;
  for (const Ray bad :
       {Ray{{1e19f, 0, 1}, 0, {0, 0, -1}, INFINITY}, Ray{{2e13f, 0, 1}, 0, {-1, 0, 0}, INFINITY},
        Ray{{0.2f, 0.2f, 1}, 0, {0, 0, -1e30f}, INFINITY},
        Ray{{NAN, 0, 1}, 0, {0, 0, -1}, INFINITY}})
    for (const bool embree : {true, false}) {
      RaySet set;
      set.kind = RayKind::primary;
      set.width = 2;
      set.height = 1;
      set.rays = {{{0.2f, 0.2f, 1}, 0, {0, 0, -1}, INFINITY}, bad};
      const std::string e = error_of([&] {
        measure_traversal(bvh, tris, {set}, TraceOptions{{}, 1, embree});
      });
      EXPECT_NE(e.find("the primary rays: ray 1"), std::string::npos) << e;
    }
}

// A ray file whose ray has a 1e30 direction is refused at that ray's byte.
TEST(RayChecks, RayFileWithAHugeDirectionNamesTheByte) {
  test::TempDir dir;
  RayFile f;
  RaySet set;
  set.kind = RayKind::diffuse;
  set.rays = {{{0, 0, 1}, 0, {0, 0, -1}, INFINITY}, {{0, 0, 1}, 0, {0, 1e30f, -1}, INFINITY}};
  f.sets.push_back(set);
  const std::string path = dir.file("huge.bin");
  write_rays(path, f);
  const std::string e = error_of([&] { read_rays(path); });
  // 24 bytes of file header, 32 of set header, then the second 32-byte ray.
  EXPECT_NE(e.find("byte 88"), std::string::npos) << e;
  EXPECT_NE(e.find("out-of-range"), std::string::npos) << e;
}

// A unit square in the plane x = X, diagonal sqrt 2: the origins are lifted by 1e-5 sqrt 2 =
// 1.414e-5. Floats in [64, 128) are 2^-17 = 7.6e-6 apart, in [128, 256) 2^-16 = 1.53e-5: the lift
// survives at X = 127 and is lost from X = 128, which must be an error, not a silent self-hit.
std::vector<Triangle> square_at(float x) {
  return {{{x, 0, 0}, {x, 1, 0}, {x, 1, 1}}, {{x, 0, 0}, {x, 1, 1}, {x, 0, 1}}};
}

TEST(FloatResolution, SurfaceRaysNeedTheLiftToSurvive) {
  for (const RayKind kind : {RayKind::diffuse, RayKind::ao}) {
    const RaySetSpec spec{kind, 100, 0, 0};
    EXPECT_EQ(generate_rays(square_at(127), spec, {}).rays.size(), 100u);
    const std::string e = error_of([&] { generate_rays(square_at(128), spec, {}); });
    EXPECT_NE(e.find("floats are 1.52588e-05 apart"), std::string::npos) << e;
    EXPECT_NE(error_of([&] { generate_rays(square_at(1e20f), spec, {}); }), "");
  }
}

// The default camera of a unit square at x = 1e9 (floats 64 apart) would sit in the square's
// plane and see nothing; near the origin it frames the square.
TEST(FloatResolution, TheDefaultCameraMustResolveItsView) {
  const RaySetSpec spec{RayKind::primary, 16, 4, 4};
  for (const Ray& r : generate_rays(square_at(1), spec, {}).rays) EXPECT_TRUE(valid_ray(r));
  const std::string e = error_of([&] { generate_rays(square_at(1e9f), spec, {}); });
  EXPECT_NE(e.find("the default camera"), std::string::npos) << e;
  EXPECT_NE(e.find("64 each"), std::string::npos) << e;
}

TEST(Camera, RangeAndRepeatedKeysAreErrors) {
  const std::string far = error_of([] { parse_camera("eye=1e19,0,1", "--camera", Camera{}); });
  EXPECT_NE(far.find("--camera: eye (1e+19, 0, 1) is outside the coordinate range"),
            std::string::npos)
      << far;
  EXPECT_NE(error_of([] { parse_camera("target=0,-2e18,0", "--camera", Camera{}); }), "");
  EXPECT_EQ(parse_camera("eye=1e13,0,1 target=0,0,0", "--camera", Camera{}).eye,
            Vec3f(1e13f, 0, 1));
  const std::string twice =
      error_of([] { parse_camera("eye=0,0,5 target=0,0,0 eye=1,1,5", "--camera", Camera{}); });
  EXPECT_NE(twice.find("key 'eye' given twice"), std::string::npos) << twice;
  EXPECT_NE(
      error_of([] { parse_camera("fov=30\nfov=40\n", "cam.txt", Camera{}); }).find("cam.txt:2"),
      std::string::npos);
}

}  // namespace
}  // namespace epobvh
