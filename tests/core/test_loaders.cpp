// Scene loaders: every format and variant written here by hand, with the expected world positions
// derived by hand; every malformed input must give an InputError naming the file and the line or
// byte offset.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "epobvh/core/builtin_scenes.h"
#include "epobvh/core/coordinate_range.h"
#include "epobvh/core/error.h"
#include "epobvh/core/scene_io.h"
#include "sample_files.h"
#include "test_support.h"

namespace epobvh {
namespace {

using samples::base64;
using samples::Bytes;
using samples::glb;
using samples::gltf_buffer;
using samples::gltf_json;
using test::TempDir;

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  ASSERT_TRUE(out.good()) << path;
}

std::string gzip(const std::string& bytes) {
  z_stream z{};
  EXPECT_EQ(deflateInit2(&z, 9, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY), Z_OK);
  std::string out(deflateBound(&z, uLong(bytes.size())) + 64, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  z.avail_in = uInt(bytes.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = uInt(out.size());
  EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

Triangle tri(Vec3f a, Vec3f b, Vec3f c) { return Triangle{a, b, c}; }

void expect_triangles(const std::vector<Triangle>& got, const std::vector<Triangle>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(got[i][k].x, want[i][k].x) << "triangle " << i << " corner " << k;
      EXPECT_EQ(got[i][k].y, want[i][k].y) << "triangle " << i << " corner " << k;
      EXPECT_EQ(got[i][k].z, want[i][k].z) << "triangle " << i << " corner " << k;
    }
}

// The InputError message of loading `spec`, or a test failure if something else happens.
std::string error_of(const std::string& spec, const LoadOptions& options = {}) {
  try {
    load_scene(spec, options);
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << spec << ": not an InputError: " << e.what();
    return {};
  }
  ADD_FAILURE() << spec << ": loaded without an error";
  return {};
}

// Writes `content` to `name` in `dir` and checks that loading fails with a message that names the
// file and contains `where` (e.g. "line 3") and `why`.
void expect_error(const TempDir& dir, const std::string& name, const std::string& content,
                  const std::string& where, const std::string& why) {
  const std::string path = dir.file(name);
  write_file(path, content);
  const std::string msg = error_of(path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find(where), std::string::npos) << "want '" << where << "' in: " << msg;
  EXPECT_NE(msg.find(why), std::string::npos) << "want '" << why << "' in: " << msg;
}

// ---------------------------------------------------------------------------------------------
// OBJ

const Vec3f P0{0, 0, 0}, P1{1, 0, 0}, P2{1, 1, 0}, P3{0, 1, 0}, P4{0.5f, 0.5f, 2.5f};

TEST(ObjLoader, CornerFormsPolygonsNegativeAndForwardIndices) {
  TempDir dir;
  const std::string path = dir.file("corners.obj");
  write_file(path,
             "# comment\r\n"
             "mtllib x.mtl\n"
             "o thing\n"
             "v 0 0 0\n"
             "v 1.0 0 0 1.0\n"  // w ignored
             "v +1 1e0 0\n"
             "vt 0 0\nvt 1 0\nvn 0 0 1\n"
             "v 0 1 0   # trailing comment\r\n"
             "g group\nusemtl m\ns off\n"
             "f 1 2 3\n"
             "f 1/1 2/2 3/1\n"
             "f 1//1 3//1 4//1\n"
             "f 1/1/1 2/2/1 3/1/1 4/2/1\n"  // quad: fan (1,2,3) (1,3,4)
             "f -4 -3 -1\n"                 // relative: 1 2 4
             "f 1 2 5\n"                    // vertex 5 is defined below
             "l 1 2\np 1\n"
             "v 0.5 0.5 2.5\n");
  const Scene s = load_scene(path);
  expect_triangles(s.triangles, {tri(P0, P1, P2), tri(P0, P1, P2), tri(P0, P2, P3), tri(P0, P1, P2),
                                 tri(P0, P2, P3), tri(P0, P1, P3), tri(P0, P1, P4)});
  EXPECT_EQ(s.report.triangles_read, 7u);
  EXPECT_EQ(s.report.dropped, 0u);
  EXPECT_TRUE(s.report.warnings.empty());
  EXPECT_EQ(s.name, path);
}

// A written scene reads back to the same triangles, bit for bit and in order, in both formats:
// the readers are the independent check of the writers. Zero-area triangles are kept on both
// sides, and a slivers scene has coordinates of every magnitude.
TEST(SceneWriter, PlyAndObjReadBackToTheSameTriangles) {
  TempDir dir;
  std::vector<Triangle> t = make_builtin({"slivers", 300, 4});
  t.push_back(tri(P0, P1, P0));  // zero area
  t.push_back(tri(Vec3f(1e-30f, -3.4e12f / 4, 0.1f), P1, P2));
  LoadOptions keep;
  keep.keep_degenerate = true;
  for (const char* name : {"s.ply", "s.obj"}) {
    write_scene(dir.file(name), t);
    const Scene back = load_scene(dir.file(name), keep);
    ASSERT_EQ(back.triangles.size(), t.size()) << name;
    for (std::size_t i = 0; i < t.size(); ++i) {
      EXPECT_EQ(back.triangles[i].v0, t[i].v0) << name << " " << i;
      EXPECT_EQ(back.triangles[i].v1, t[i].v1) << name << " " << i;
      EXPECT_EQ(back.triangles[i].v2, t[i].v2) << name << " " << i;
    }
  }
  EXPECT_THROW(write_scene(dir.file("s.stl"), t), InputError);
}

// A byte order mark before the first vertex: the vertex is read, and the face is the triangle.
TEST(ObjLoader, ByteOrderMarkIsSkipped) {
  TempDir dir;
  const std::string path = dir.file("bom.obj");
  write_file(path, "\xEF\xBB\xBFv 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n");
  const Scene s = load_scene(path);
  expect_triangles(s.triangles, {tri(P0, P1, P2)});
}

TEST(ObjLoader, PentagonIsFanTriangulated) {
  TempDir dir;
  const std::string path = dir.file("pentagon.obj");
  write_file(path, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 2.5\nf 1 2 3 4 5\n");
  expect_triangles(load_scene(path).triangles, {tri(P0, P1, P2), tri(P0, P2, P3), tri(P0, P3, P4)});
}

TEST(ObjLoader, BadInputNamesFileAndLine) {
  TempDir dir;
  const std::string v3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  expect_error(dir, "num.obj", "v 0 0 0\nv 1 x 0\n", "line 2", "bad number 'x'");
  expect_error(dir, "junk.obj", "v 0 0 0\nv 1 0.5.5 0\n", "line 2", "bad number");
  expect_error(dir, "short.obj", "v 0 0 0\n\nv 1 0\n", "line 3", "three coordinates");
  expect_error(dir, "range.obj", v3 + "f 1 2 3\nf 1 2 4\n", "line 5", "vertex index 4");
  expect_error(dir, "zero.obj", v3 + "f 0 1 2\n", "line 4", "index 0");
  expect_error(dir, "rel.obj", v3 + "f -1 -2 -4\n", "line 4", "relative vertex index -4");
  expect_error(dir, "corner.obj", v3 + "f 1/a 2 3\n", "line 4", "bad face corner '1/a'");
  expect_error(dir, "corner2.obj", v3 + "f 1 2/1/ 3\n", "line 4", "bad face corner '2/1/'");
  expect_error(dir, "two.obj", v3 + "f 1 2\n", "line 4", "at least 3 corners");
  expect_error(dir, "huge.obj", "v 1e39 0 0\nv 0 1 0\n", "line 1",
               "number '1e39' in 'v' is out of float range");
  expect_error(dir, "huge2.obj", "v -1e4000 0 0\nv 0 1 0\n", "line 1", "out of float range");
}

// A number below the float range is valid and rounds to (signed) zero; one of the smallest
// subnormals stays what from_chars makes of it.
TEST(ObjLoader, TinyNumbersRoundToZero) {
  TempDir dir;
  const std::string path = dir.file("tiny.obj");
  write_file(
      path,
      "v 0 0 0\nv 1 1e-50 -1e-400\nv 0 1 0.00000000000000000000000000000000000000000000000001e3\n"
      "v 1.4e-45 1 0\nf 1 2 3\nf 1 4 3\n");
  const Scene s = load_scene(path);
  ASSERT_EQ(s.triangles.size(), 2u);
  EXPECT_EQ(s.triangles[0].v1.y, 0.0f);
  EXPECT_EQ(s.triangles[0].v1.z, 0.0f);
  EXPECT_TRUE(std::signbit(s.triangles[0].v1.z));
  EXPECT_EQ(s.triangles[0].v2.z, 0.0f);
  EXPECT_EQ(s.triangles[1].v1.x, std::numeric_limits<float>::denorm_min());
}

// One rule for corners: a, a/b, a//c, a/b/c with integers; a '/' with nothing after it is bad
// wherever it is, and a fourth field too.
TEST(ObjLoader, FaceCornersFollowOneRule) {
  TempDir dir;
  const std::string v3 = "v 0 0 0\nv 1 0 0\nv 1 1 0\n";
  for (const char* corner : {"1/", "1//", "1/2/", "1///", "/1", "1/2/3/4", "1//a", "+"})
    expect_error(dir, "c.obj", v3 + "f " + corner + " 2 3\n", "line 4",
                 std::string("bad face corner '") + corner + "'");
  for (const char* corner : {"1", "1/7", "1//7", "1/7/8", "-3", "-3/-1/-1"}) {
    const std::string path = dir.file("ok.obj");
    write_file(path, v3 + "f " + corner + " 2 3\n");
    expect_triangles(load_scene(path).triangles, {tri(P0, P1, P2)});
  }
}

// Scenes are held to the coordinate range of docs/formats.md: the limit itself loads, the next
// float beyond it is an error naming the line and the vertex.
TEST(ObjLoader, CoordinatesBeyondTheRangeAreRejected) {
  TempDir dir;
  const float limit = float(kMaxSceneCoordinate);
  const float limit_below =
      std::nextafter(limit, 0.0f);  // the float nearest the limit may be above it
  const float edge = double(limit) <= kMaxSceneCoordinate ? limit : limit_below;
  const std::string ok = dir.file("edge.obj");
  write_file(ok, fmt::format("v {} 0 0\nv 0 1 0\nv 0 0 {}\nf 1 2 3\n", edge, -edge));
  ASSERT_EQ(load_scene(ok).triangles.size(), 1u);
  const float beyond = std::nextafter(edge, INFINITY);
  expect_error(dir, "far.obj", fmt::format("v 0 0 0\nv 0 1 0\nv 0 0 {:.9g}\nf 1 2 3\n", -beyond),
               "line 4", "outside the coordinate range");
  expect_error(dir, "far2.obj", "v 1e20 0 0\nv 1e20 1 0\nv 1e20 1 1\nf 1 2 3\n", "line 4",
               "vertex (1e+20, 0, 0)");
}

TEST(ObjLoader, EmptyAndTriangleFreeFilesAreErrors) {
  TempDir dir;
  expect_error(dir, "empty.obj", "", "", "empty file");
  expect_error(dir, "points.obj", "v 0 0 0\nv 1 0 0\n", "", "no triangles");
}

// ---------------------------------------------------------------------------------------------
// Degenerate triangles

TEST(Degenerate, ZeroAreaAndNonFiniteAreCountedAndDropped) {
  TempDir dir;
  const std::string path = dir.file("degenerate.obj");
  // Lines 9 and 13: collinear, the double cross product is exactly 0. Lines 8 and 10: area 5e-31,
  // which is not zero and must be kept. Lines 11 and 12: a NaN and an infinite corner.
  write_file(path,
             "v 0 0 0\nv 1 1 1\nv 2 2 2\nv 1 0 0\nv 0 1e-30 0\nv nan 0 0\nv 0 inf 0\n"
             "f 1 4 5\n"
             "f 1 2 3\n"
             "f 1 4 5\n"
             "f 1 4 6\n"
             "f 7 4 5\n"
             "f 3 2 1\n");
  const Vec3f a{0, 0, 0}, b{1, 0, 0}, c{0, 1e-30f, 0};
  const Scene s = load_scene(path);
  expect_triangles(s.triangles, {tri(a, b, c), tri(a, b, c)});
  EXPECT_EQ(s.report.triangles_read, 6u);
  EXPECT_EQ(s.report.zero_area, 2u);
  EXPECT_EQ(s.report.non_finite, 2u);
  EXPECT_EQ(s.report.dropped, 4u);
  ASSERT_EQ(s.report.warnings.size(), 2u);
  EXPECT_NE(s.report.warnings[0].find(path), std::string::npos);
  EXPECT_NE(s.report.warnings[0].find("first: line 11"), std::string::npos) << s.report.warnings[0];
  EXPECT_NE(s.report.warnings[1].find("first: line 9"), std::string::npos) << s.report.warnings[1];
  EXPECT_NE(s.report.warnings[1].find("dropped"), std::string::npos);

  LoadOptions keep;
  keep.keep_degenerate = true;
  const Scene k = load_scene(path, keep);
  const Vec3f d1{1, 1, 1}, d2{2, 2, 2};
  expect_triangles(k.triangles, {tri(a, b, c), tri(a, d1, d2), tri(a, b, c), tri(d2, d1, a)});
  EXPECT_EQ(k.report.zero_area, 2u);
  EXPECT_EQ(k.report.non_finite, 2u);
  EXPECT_EQ(k.report.dropped, 2u);
  ASSERT_EQ(k.report.warnings.size(), 2u);
  EXPECT_NE(k.report.warnings[1].find("kept"), std::string::npos);
}

TEST(Degenerate, NoUsableTriangleIsAnError) {
  TempDir dir;
  const std::string path = dir.file("flat.obj");
  write_file(path, "v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\n");
  const std::string msg = error_of(path);
  EXPECT_NE(msg.find(path), std::string::npos);
  EXPECT_NE(msg.find("no usable triangles"), std::string::npos) << msg;
  LoadOptions keep;
  keep.keep_degenerate = true;
  EXPECT_EQ(load_scene(path, keep).triangles.size(), 1u);
}

// ---------------------------------------------------------------------------------------------
// PLY: one scene written in all three encodings. Its vertex element has the positions as double
// x, float z and double y, between other properties; a 'material' element comes first and must be
// skipped; faces carry extra properties around the index list; a strip restarts with -1.

const double kX[5] = {0.1, 1.0, 1.2, 0.0, 0.5};
const double kY[5] = {0.0, 0.3, 1.1, 1.0, 0.5};
const float kZ[5] = {0.0f, 0.0f, 0.5f, 0.25f, 2.0f};

Vec3f ply_vertex(int i) { return {float(kX[i]), float(kY[i]), kZ[i]}; }

std::vector<Triangle> ply_expected() {
  auto t = [](int a, int b, int c) { return tri(ply_vertex(a), ply_vertex(b), ply_vertex(c)); };
  // Quad 0 1 2 3 fanned, triangle 4 3 2, strip 0 1 2 3 | 2 3 4 with alternating winding.
  return {t(0, 1, 2), t(0, 2, 3), t(4, 3, 2), t(0, 1, 2), t(2, 1, 3), t(2, 3, 4)};
}

std::string ply_header(const std::string& format) {
  return "ply\n"
         "format " +
         format +
         " 1.0\n"
         "comment written by test_loaders\n"
         "element material 2\n"
         "property uchar r\n"
         "property list uchar float weights\n"
         "element vertex 5\n"
         "property short id\n"
         "property double x\n"
         "property float z\n"
         "property list ushort uint dummy\n"
         "property double y\n"
         "element face 2\n"
         "property uchar flags\n"
         "property list uchar int vertex_indices\n"
         "property float quality\n"
         "element tristrips 1\n"
         "property list int int vertex_indices\n"
         "end_header\n";
}

std::string ply_binary(bool big_endian) {
  Bytes b(big_endian);
  b.s = ply_header(big_endian ? "binary_big_endian" : "binary_little_endian");
  b.put<std::uint8_t>(7).put<std::uint8_t>(2).put(0.5f).put(0.25f);
  b.put<std::uint8_t>(9).put<std::uint8_t>(0);
  for (int i = 0; i < 5; ++i) {
    b.put<std::int16_t>(std::int16_t(-i)).put(kX[i]).put(kZ[i]);
    b.put<std::uint16_t>(std::uint16_t(i % 2));
    if (i % 2) b.put<std::uint32_t>(77);
    b.put(kY[i]);
  }
  b.put<std::uint8_t>(1).put<std::uint8_t>(4);
  for (int v : {0, 1, 2, 3}) b.put<std::int32_t>(v);
  b.put(1.5f);
  b.put<std::uint8_t>(2).put<std::uint8_t>(3);
  for (int v : {4, 3, 2}) b.put<std::int32_t>(v);
  b.put(2.5f);
  b.put<std::int32_t>(8);
  for (int v : {0, 1, 2, 3, -1, 2, 3, 4}) b.put<std::int32_t>(v);
  return b.s;
}

std::string ply_ascii() {
  std::string s = ply_header("ascii");
  s += "7 2 0.5 0.25\n9 0\n";
  char line[200];
  for (int i = 0; i < 5; ++i) {
    std::snprintf(line, sizeof line, "%d %.17g %.9g %s %.17g\n", -i, kX[i], double(kZ[i]),
                  i % 2 ? "1 77" : "0", kY[i]);
    s += line;
  }
  s += "1 4 0 1 2 3 1.5\n2 3 4 3 2 2.5\n8 0 1 2 3 -1 2 3 4\n";
  return s;
}

TEST(PlyLoader, AsciiBinaryLittleAndBigEndianGiveTheSameTriangles) {
  TempDir dir;
  const std::pair<std::string, std::string> files[] = {
      {"le.ply", ply_binary(false)}, {"be.ply", ply_binary(true)}, {"ascii.ply", ply_ascii()}};
  for (const auto& [name, bytes] : files) {
    SCOPED_TRACE(name);
    write_file(dir.file(name), bytes);
    const Scene s = load_scene(dir.file(name));
    expect_triangles(s.triangles, ply_expected());
    EXPECT_TRUE(s.report.warnings.empty());
  }
}

TEST(PlyLoader, FacesBeforeVerticesAndVertexIndexName) {
  TempDir dir;
  const std::string path = dir.file("order.ply");
  write_file(path,
             "ply\r\nformat ascii 1.0\r\n"
             "element face 1\r\nproperty list uint8 uint32 vertex_index\r\n"
             "element vertex 4\r\nproperty float32 x\r\nproperty float32 y\r\n"
             "property float32 z\r\nend_header\r\n"
             "4 3 2 1 0\r\n0 0 0\r\n1 0 0\r\n1 1 0\r\n0 1 0\r\n");
  expect_triangles(load_scene(path).triangles, {tri(P3, P2, P1), tri(P3, P1, P0)});
}

TEST(PlyLoader, UnsignedStripRestartIsAllOnes) {
  TempDir dir;
  Bytes b(false);
  b.s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
      "property float y\nproperty float z\nelement tristrips 1\n"
      "property list int uint vertex_indices\nend_header\n";
  for (const Vec3f& p : {P0, P1, P2, P3}) b.put(p.x).put(p.y).put(p.z);
  b.put<std::int32_t>(7);
  for (std::uint32_t v : {0u, 1u, 2u, 0xffffffffu, 3u, 0u, 2u}) b.put(v);
  write_file(dir.file("strip.ply"), b.s);
  expect_triangles(load_scene(dir.file("strip.ply")).triangles, {tri(P0, P1, P2), tri(P3, P0, P2)});
}

TEST(PlyLoader, TrailingBytesAreAWarning) {
  TempDir dir;
  const std::string path = dir.file("trailing.ply");
  const std::string good = ply_binary(false);
  write_file(path, good + "xyz");
  const Scene s = load_scene(path);
  expect_triangles(s.triangles, ply_expected());
  ASSERT_EQ(s.report.warnings.size(), 1u);
  EXPECT_NE(s.report.warnings[0].find("3 bytes"), std::string::npos) << s.report.warnings[0];
  EXPECT_NE(s.report.warnings[0].find("byte " + std::to_string(good.size())), std::string::npos)
      << s.report.warnings[0];
}

TEST(PlyLoader, HeaderErrorsNameTheLine) {
  TempDir dir;
  const std::string v = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string f = "element face 1\nproperty list uchar int vertex_indices\n";
  expect_error(dir, "magic.ply", "plx\nformat ascii 1.0\nend_header\n", "line 1", "not a PLY");
  expect_error(dir, "fmt.ply", "ply\nformat binary_middle_endian 1.0\n", "line 2",
               "unknown format");
  expect_error(dir, "ver.ply", "ply\nformat ascii 2.0\n", "line 2", "version");
  expect_error(dir, "type.ply", "ply\nformat ascii 1.0\n" + v + "property quad w\n", "line 7",
               "unknown property type 'quad'");
  expect_error(dir, "orphan.ply", "ply\nformat ascii 1.0\nproperty float x\n", "line 3",
               "before any element");
  expect_error(dir, "count.ply", "ply\nformat ascii 1.0\nelement vertex many\n", "line 3",
               "element NAME COUNT");
  expect_error(dir, "stmt.ply", "ply\nformat ascii 1.0\nfoo bar\n", "line 3",
               "unknown header statement 'foo'");
  expect_error(dir, "noend.ply", "ply\nformat ascii 1.0\n" + v + f, "line 8", "end_header");
  expect_error(dir, "nofmt.ply", "ply\n" + v + f + "end_header\n", "line 8", "no 'format'");
  expect_error(dir, "noz.ply",
               "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n" + f +
                   "end_header\n",
               "line 3", "no scalar property 'z'");
  expect_error(dir, "nolist.ply",
               "ply\nformat ascii 1.0\n" + v + "element face 1\nproperty int vertex_indices\n" +
                   "end_header\n",
               "line 7", "no list property 'vertex_indices'");
  expect_error(dir, "floatidx.ply",
               "ply\nformat ascii 1.0\n" + v +
                   "element face 1\nproperty list uchar float vertex_indices\nend_header\n",
               "line 7", "integer type");
  expect_error(dir, "noface.ply", "ply\nformat ascii 1.0\n" + v + "end_header\n0 0 0\n", "line 7",
               "no 'face' or 'tristrips'");
}

TEST(PlyLoader, AsciiBodyErrorsNameTheLine) {
  TempDir dir;
  const std::string h =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  expect_error(dir, "num.ply", h + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", "line 11",
               "element 'vertex' record 1 property 'y': bad number 'zero'");
  expect_error(dir, "end.ply", h + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "line 13",
               "the file ends inside element 'face' record 0");
  expect_error(dir, "range.ply", h + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n3\n", "line 14",
               "vertex index 3 is out of range");
  expect_error(dir, "neg.ply", h + "0 0 0\n1 0 0\n0 1 0\n3 0 -2 1\n", "line 13",
               "vertex index -2 is out of range");
  expect_error(dir, "two.ply", h + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "line 13",
               "at least 3 vertices");
}

// The header of ply_binary(false) ends at byte `h`; the offsets below are counted by hand from
// the layout written there.
TEST(PlyLoader, BinaryErrorsNameTheByteOffset) {
  TempDir dir;
  const std::string good = ply_binary(false);
  const std::size_t h = ply_header("binary_little_endian").size();
  const std::size_t materials = 1 + 1 + 8 + 1 + 1;
  const std::size_t vertices = 5 * (2 + 8 + 4 + 2 + 8) + 2 * 4;
  const std::size_t face0_index2 = h + materials + vertices + 1 + 1 + 2 * 4;

  std::string bad = good;
  const std::int32_t five = 5;
  std::memcpy(bad.data() + face0_index2, &five, 4);
  expect_error(dir, "range.ply", bad, "byte " + std::to_string(face0_index2) + ":",
               "element 'face' record 0 property 'vertex_indices': vertex index 5 is out of "
               "range: the file has 5 vertices");

  const std::size_t face0_count = h + materials + vertices + 1;
  bad = good;
  bad[face0_count] = 2;
  expect_error(dir, "two.ply", bad, "byte " + std::to_string(face0_count) + ":",
               "at least 3 vertices");

  // Truncated in the middle of vertex 1's x (which starts after the id short).
  const std::size_t vertex1_x = h + materials + (2 + 8 + 4 + 2 + 8) + 2;
  expect_error(dir, "cut.ply", good.substr(0, vertex1_x + 3),
               "byte " + std::to_string(vertex1_x) + ":",
               "the data ends inside element 'vertex' record 1 property 'x': 8 more bytes "
               "needed, 3 left");

  // The same in a gzipped file: the offset is into the decompressed data, and the message says so.
  expect_error(
      dir, "range.ply.gz", gzip(good.substr(0, vertex1_x + 3)),
      "byte " + std::to_string(vertex1_x) + " of the decompressed data:", "the data ends inside");
}

// A header that claims far more records than the file can hold must fail at the end of the data,
// not try to allocate for the claim.
TEST(PlyLoader, HugeCountsInTheHeaderAreTruncationErrors) {
  TempDir dir;
  const std::string h =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
      "property float y\nproperty float z\nelement face 4000000000\n"
      "property list uchar int vertex_indices\nend_header\n";
  expect_error(dir, "huge.ply", h + std::string(24, '\0'),
               "byte " + std::to_string(h.size() + 24) + ":",
               "the data ends inside element 'vertex' record 2 property 'x'");
  expect_error(dir, "huger.ply",
               "ply\nformat ascii 1.0\nelement vertex 5000000000\nproperty float x\n"
               "property float y\nproperty float z\nelement face 1\n"
               "property list uchar int vertex_indices\nend_header\n",
               "line 3", "more than 2^32-1 vertices");
}

// Every prefix of a good binary file must be rejected with an InputError naming the file and a
// line (inside the header) or a byte offset no larger than the prefix; so must every prefix of its
// gzip. Overwriting any body byte with 0xff (little endian only, to keep the test short) must give
// a scene or an InputError, never a crash.
TEST(PlyLoader, TruncationAndCorruptionFuzz) {
  TempDir dir;
  for (const bool big : {false, true}) {
    const std::string good = ply_binary(big);
    const std::size_t h = ply_header(big ? "binary_big_endian" : "binary_little_endian").size();
    const std::string path = dir.file(big ? "be.ply" : "le.ply");
    for (std::size_t cut = 0; cut < good.size(); ++cut) {
      SCOPED_TRACE(cut);
      write_file(path, good.substr(0, cut));
      const std::string msg = error_of(path);
      EXPECT_EQ(msg.rfind(path, 0), 0u) << msg;
      if (cut == 0) {
        EXPECT_NE(msg.find("empty file"), std::string::npos) << msg;
      } else if (cut + 1 < h) {  // a header cut after "end_header" has an empty body
        EXPECT_NE(msg.find(": line "), std::string::npos) << msg;
      } else {
        const std::size_t at = msg.find(": byte ");
        ASSERT_NE(at, std::string::npos) << msg;
        EXPECT_LE(std::stoull(msg.substr(at + 7)), cut) << msg;
      }
    }
    const std::string zipped = gzip(good);
    for (std::size_t cut = 1; cut < zipped.size(); ++cut) {
      write_file(path, zipped.substr(0, cut));
      EXPECT_NE(error_of(path).find(path), std::string::npos);
    }
    for (std::size_t i = h; i < good.size() && !big; ++i) {
      std::string bad = good;
      bad[i] = char(0xff);
      write_file(path, bad);
      try {
        load_scene(path);
      } catch (const InputError&) {
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// gzip

TEST(Gzip, CompressedFilesLoadLikeThePlainOnes) {
  TempDir dir;
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  write_file(dir.file("quad.obj.gz"), gzip(obj));
  expect_triangles(load_scene(dir.file("quad.obj.gz")).triangles,
                   {tri(P0, P1, P2), tri(P0, P2, P3)});
  write_file(dir.file("scene.ply.gz"), gzip(ply_binary(true)));
  expect_triangles(load_scene(dir.file("scene.ply.gz")).triangles, ply_expected());
  // Detected by the magic bytes, not the name; two concatenated members are one stream.
  const std::string ascii = ply_ascii();
  write_file(dir.file("two_members.ply"), gzip(ascii.substr(0, 100)) + gzip(ascii.substr(100)));
  expect_triangles(load_scene(dir.file("two_members.ply")).triangles, ply_expected());
}

TEST(Gzip, CorruptAndTruncatedStreamsAreErrors) {
  TempDir dir;
  const std::string z = gzip(ply_ascii());
  expect_error(
      dir, "cut.ply.gz", z.substr(0, z.size() / 2), "",
      "truncated gzip data: the compressed stream ends at byte " + std::to_string(z.size() / 2));
  std::string bad = z;
  for (std::size_t i = 20; i < 40; ++i) bad[i] = char(0xff);
  expect_error(dir, "bad.ply.gz", bad, "compressed byte", "corrupt gzip data");
  expect_error(dir, "empty.obj.gz", gzip(""), "", "empty file");
}

// ---------------------------------------------------------------------------------------------
// glTF

// By hand: child: Rz(90) maps (x,y,z) to (-y,x,z), then + (10,0,0); instance: 2 * (x,y,z).
std::vector<Triangle> gltf_expected() {
  return {tri({10, 1, 0}, {8, 0, 0}, {10, 0, 3}), tri({2, 0, 0}, {0, 4, 0}, {0, 0, 6})};
}

bool before(const Triangle& a, const Triangle& b) {
  return std::tie(a.v0.x, a.v0.y, a.v0.z) < std::tie(b.v0.x, b.v0.y, b.v0.z);
}

// assimp may order sibling nodes its own way, so compare as sets.
void expect_same_set(std::vector<Triangle> got, std::vector<Triangle> want) {
  std::sort(got.begin(), got.end(), before);
  std::sort(want.begin(), want.end(), before);
  expect_triangles(got, want);
}

TEST(GltfLoader, NodeTransformsAndInstancesAreFlattened) {
  TempDir dir;
  const std::string path = dir.file("scene.gltf");
  write_file(path, gltf_json(R"({"byteLength": 44, "uri": "data:application/octet-stream;base64,)" +
                             base64(gltf_buffer()) + "\"}"));
  expect_same_set(load_scene(path).triangles, gltf_expected());
}

TEST(GltfLoader, BinaryGlbPlainAndGzipped) {
  TempDir dir;
  write_file(dir.file("scene.glb"), glb());
  expect_same_set(load_scene(dir.file("scene.glb")).triangles, gltf_expected());
  write_file(dir.file("scene.glb.gz"), gzip(glb()));
  expect_same_set(load_scene(dir.file("scene.glb.gz")).triangles, gltf_expected());
}

TEST(GltfLoader, MalformedFilesAreErrors) {
  TempDir dir;
  expect_error(dir, "broken.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [", "",
               "cannot read it as glTF");
  expect_error(dir, "short.glb", "glTF\x02", "byte 0", "a GLB file starts with a 12-byte header");
}

// The container's lengths are checked before assimp reads it (a fuzzer's find: a JSON chunk length
// of 620 MB in a 900-byte file made assimp allocate and clear it, which took seconds).
TEST(GltfLoader, GlbLengthsThatDoNotFitTheFileAreErrors) {
  TempDir dir;
  const std::string good = glb();
  const auto with_u32 = [&](std::size_t at, std::uint32_t v) {
    std::string b = good;
    std::memcpy(b.data() + at, &v, 4);
    return b;
  };
  expect_error(dir, "chunk.glb", with_u32(12, 0x2500033c), "byte 12",
               "GLB chunk of 620757820 bytes");
  expect_error(dir, "length.glb", with_u32(8, 1000000000), "byte 8",
               "gives a length of 1000000000 bytes, the file has " + std::to_string(good.size()));
  expect_error(dir, "type.glb", with_u32(16, 0x004E4942), "", "cannot read it as glTF");
  expect_error(dir, "tail.glb", with_u32(8, std::uint32_t(good.size() + 4)) + "abcd",
               "byte " + std::to_string(good.size()), "the file ends inside a GLB chunk header");
  write_file(dir.file("huge.glb.gz"), gzip(with_u32(12, 0x2500033c)));
  EXPECT_NE(error_of(dir.file("huge.glb.gz")).find("byte 12 of the decompressed data"),
            std::string::npos);
}

// Only assimp's glTF importers may read a .gltf or .glb: an OBJ so named was read by its OBJ
// importer, and this damaged one, read from memory (gzipped), crashed it (a fuzzer's find).
TEST(GltfLoader, OtherFormatsNamedGltfAreNotReadByAssimp) {
  TempDir dir;
  expect_error(dir, "obj.glb", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "",
               "cannot read it as glTF");
  expect_error(dir, "obj.gltf", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "",
               "cannot read it as glTF");
  const char crash[] = "g\0\x01\nmap_Pr \nmtllib x.mtl4:";
  expect_error(dir, "crash.glb.gz", gzip(std::string(crash, sizeof crash - 1)), "",
               "cannot read it as glTF");
}

// The GLB header's length and the chunk lengths must describe the file: a header that claims
// 10^9 bytes, or a chunk that runs past the end, is an error naming the byte.
TEST(GltfLoader, GlbLengthsMustMatchTheFile) {
  TempDir dir;
  const std::string good = glb();
  auto with_u32 = [&](std::size_t at, std::uint32_t v) {
    std::string b = good;
    for (int k = 0; k < 4; ++k) b[at + std::size_t(k)] = char((v >> (8 * k)) & 0xFF);
    return b;
  };
  expect_error(dir, "long.glb", with_u32(8, 1000000000), "byte 8",
               fmt::format("length of 1000000000 bytes, the file has {}", good.size()));
  expect_error(dir, "version.glb", with_u32(4, 1), "byte 4", "GLB version 1");
  expect_error(dir, "chunk.glb", with_u32(12, 1u << 30), "byte 12", "runs past the end");
  expect_error(dir, "cut.glb",
               with_u32(8, std::uint32_t(good.size() - 4)).substr(0, good.size() - 4), "byte",
               "GLB chunk");
}

// ---------------------------------------------------------------------------------------------
// Dispatch

TEST(LoadScene, MissingUnknownAndEmptyFilesAreErrors) {
  TempDir dir;
  const std::string missing = dir.file("nothere.ply");
  EXPECT_NE(error_of(missing).find(missing + ": no such file"), std::string::npos);
  EXPECT_NE(error_of(dir.file("")).find("is a directory"), std::string::npos);
  expect_error(dir, "scene.xyz", "v 0 0 0\n", "", "unknown scene format 'xyz'");
  expect_error(dir, "scene.ply", "", "", "empty file");
}

TEST(LoadScene, PlyContentIsRecognisedWhateverTheName) {
  TempDir dir;
  write_file(dir.file("scene.dat"), ply_binary(false));
  expect_triangles(load_scene(dir.file("scene.dat")).triangles, ply_expected());
}

TEST(LoadScene, BuiltinSpecsGoToTheGenerator) {
  const std::string spec = "builtin:room?tris=2000&seed=3";
  const std::vector<Triangle> generated = make_builtin(parse_builtin_spec(spec));
  std::vector<Triangle> usable;
  for (const Triangle& t : generated) {
    const Vec3d a(t.v0), b(t.v1), c(t.v2);
    if (t.finite() && cross(b - a, c - a) != Vec3d(0)) usable.push_back(t);
  }
  const Scene s = load_scene(spec);
  EXPECT_EQ(s.name, spec);
  EXPECT_EQ(s.report.triangles_read, generated.size());
  expect_triangles(s.triangles, usable);
  EXPECT_THROW(load_scene("builtin:nosuchkind"), InputError);
}

// ---------------------------------------------------------------------------------------------
// The shared scenes: counts and zero-area counts from ../shared/scenes/README.md, with every
// triangle kept, and the bounding boxes to the digits printed there.

struct SharedScene {
  const char* file;
  std::uint64_t triangles, zero_area;
  Vec3f lo, hi;
};

// A stable, readable test name (the default would print the bytes, the file pointer included).
void PrintTo(const SharedScene& s, std::ostream* os) { *os << s.file; }

class SharedScenes : public ::testing::TestWithParam<SharedScene> {};

TEST_P(SharedScenes, CountsAndBoundsMatchTheReadme) {
  const SharedScene& want = GetParam();
  EPOBVH_REQUIRE_SHARED_SCENE(path, want.file);
  LoadOptions keep;
  keep.keep_degenerate = true;
  const Scene s = load_scene(path, keep);
  EXPECT_EQ(s.triangles.size(), want.triangles);
  EXPECT_EQ(s.report.zero_area, want.zero_area);
  EXPECT_EQ(s.report.dropped, 0u);
  Boxf box;
  for (const Triangle& t : s.triangles) box.extend(t.bounds());
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(box.lo[k], want.lo[k], 1e-4 * std::max(1.0f, std::abs(want.lo[k]))) << k;
    EXPECT_NEAR(box.hi[k], want.hi[k], 1e-4 * std::max(1.0f, std::abs(want.hi[k]))) << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Readme, SharedScenes,
                         ::testing::Values(SharedScene{"bunny.ply.gz",
                                                       69451,
                                                       0,
                                                       {-0.09469f, 0.032987f, -0.061874f},
                                                       {0.061009f, 0.187321f, 0.0588f}},
                                           SharedScene{"sibenik.ply.gz",
                                                       75284,
                                                       9,
                                                       {-20.1411f, -15.3123f, -8.4968f},
                                                       {20.1411f, 15.3f, 8.4968f}},
                                           SharedScene{"conference.ply.gz",
                                                       331179,
                                                       53627,
                                                       {-1020.13f, -2.7924f, -1055.66f},
                                                       {1685.81f, 650.293f, 668.489f}},
                                           SharedScene{"sponza_dabrovic.ply.gz",
                                                       66454,
                                                       1,
                                                       {-17.4028f, -0.906689f, -7.79851f},
                                                       {17.4172f, 15.6533f, 7.80149f}}),
                         [](const auto& info) {
                           std::string n = info.param.file;
                           return n.substr(0, n.find('.'));
                         });

// Too slow for the suite; run by hand with --gtest_also_run_disabled_tests to time the loader.
TEST(SharedScenesByHand, DISABLED_SanMiguelPartial) {
  EPOBVH_REQUIRE_SHARED_SCENE(path, "sanmiguel_partial.ply.gz");
  LoadOptions keep;
  keep.keep_degenerate = true;
  const auto t0 = std::chrono::steady_clock::now();
  const Scene s = load_scene(path, keep);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("loaded %s in %.2f s\n", path.c_str(), seconds);
  EXPECT_EQ(s.triangles.size(), 7698464u);
  EXPECT_EQ(s.report.zero_area, 1559u);
}

}  // namespace
}  // namespace epobvh
