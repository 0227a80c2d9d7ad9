// Scene seeds, after tests/core/test_loaders.cpp; the glTF scene is the tests' own
// (tests/support/sample_files.h).
#include <algorithm>
#include <cstdint>
#include <cstring>

#include "sample_files.h"
#include "seeds.h"

namespace epobvh::fuzz {
namespace {

using samples::base64;
using samples::Bytes;
using samples::glb;
using samples::gltf_buffer;
using samples::gltf_json;

const char* kPlyHeader =
    "element vertex 4\nproperty float x\nproperty double y\nproperty float z\n"
    "property list uchar int extra\n"
    "element face 1\nproperty list uchar int vertex_indices\nproperty uchar flags\n"
    "element tristrips 1\nproperty list int int vertex_indices\nend_header\n";

std::string ply_binary(bool big) {
  Bytes b(big);
  b.s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
        " 1.0\n" + kPlyHeader;
  const float p[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0.5f}};
  for (const auto& v : p) b.put(v[0]).put(double(v[1])).put(v[2]).put<std::uint8_t>(1).put(7);
  b.put<std::uint8_t>(4).put(0).put(1).put(2).put(3).put<std::uint8_t>(9);
  b.put(7).put(0).put(1).put(2).put(-1).put(2).put(3).put(0);
  return b.s;
}

const char* kObj =
    "# comment\r\nmtllib x.mtl\no thing\nv 0 0 0\nv 1.0 0 0 1.0\nv +1 1e0 0\n"
    "vt 0 0\nvt 1 0\nvn 0 0 1\nv 0 1 0   # trailing comment\r\ng group\nusemtl m\ns off\n"
    "f 1 2 3\nf 1/1 2/2 3/1\nf 1//1 3//1 4//1\nf 1/1/1 2/2/1 3/1/1 4/2/1\nf -4 -3 -1\n"
    "f 1 2 5\nl 1 2\np 1\nv 0.5 0.5 2.5\n";

}  // namespace

Corpus obj_seeds() {
  return {{"corners.obj", kObj},
          {"bom.obj", "\xEF\xBB\xBFv 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n"},
          {"pentagon.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 2.5\nf 1 2 3 4 5\n"},
          {"degenerate.obj",
           "v 0 0 0\nv 1 1 1\nv 2 2 2\nv 1 0 0\nv 0 1e-30 0\nv nan 0 0\nv 0 inf 0\n"
           "f 1 4 5\nf 1 2 3\nf 1 4 6\nf 7 4 5\n"}};
}

Corpus ply_seeds() {
  const std::string ascii = std::string("ply\nformat ascii 1.0\ncomment c\n") + kPlyHeader +
                            "0 0 0 1 7\n1 0 0 0\n1 1 0 2 7 7\n0 1 0.5 0\n4 0 1 2 3 9\n"
                            "7 0 1 2 -1 2 3 0\n";
  return {
      {"ascii.ply", ascii},
      {"crlf.ply",
       "ply\r\nformat ascii 1.0\r\nelement face 1\r\nproperty list uint8 uint32 vertex_index\r\n"
       "element vertex 3\r\nproperty float32 x\r\nproperty float32 y\r\nproperty float32 z\r\n"
       "end_header\r\n3 2 1 0\r\n0 0 0\r\n1 0 0\r\n1 1 0\r\n"},
      {"le.ply", ply_binary(false)},
      {"be.ply", ply_binary(true)}};
}

Corpus gltf_seeds() {
  const std::string uri = "data:application/octet-stream;base64," + base64(gltf_buffer());
  return {{"embedded.gltf", gltf_json(R"({"byteLength": 44, "uri": ")" + uri + "\"}")},
          {"external.gltf", gltf_json(R"({"byteLength": 44, "uri": "missing.bin"})")},
          {"scene.glb", glb()}};
}

Corpus gzip_seeds() {
  // Mode byte: bits 0-1 raw / one member / two members / two members truncated, bits 2-3 the
  // extension (obj, ply, glb, gltf); then the cut byte.
  Corpus c;
  c["obj_one"] = std::string("\x01\x80", 2) + kObj;
  c["obj_two"] = std::string("\x02\x40", 2) + kObj;
  c["obj_cut"] = std::string("\x03\x40", 2) + kObj;
  c["ply_le"] = std::string("\x05\x80", 2) + ply_binary(false);
  c["ply_be_two"] = std::string("\x06\x20", 2) + ply_binary(true);
  c["glb"] = std::string("\x09\x80", 2) + glb();
  return c;
}

}  // namespace epobvh::fuzz
