#pragma once
// Small scene files written byte by byte, shared by the loader tests and the fuzzers' seeds: a
// byte writer of either endianness, base64 for glTF data URIs, and one glTF scene (as .gltf JSON
// around a buffer, and as a GLB container). Free of gtest, so that the fuzz build can use it.

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>

namespace epobvh::samples {

// Appends values as raw bytes, reversed for a big-endian file.
class Bytes {
 public:
  explicit Bytes(bool big_endian = false) : big_(big_endian) {}
  template <typename T>
  Bytes& put(T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof b);
    if (big_) std::reverse(b, b + sizeof b);
    s.append(reinterpret_cast<const char*>(b), sizeof b);
    return *this;
  }
  std::string s;

 private:
  bool big_;
};

inline std::string base64(const std::string& bytes) {
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t n = std::uint32_t(std::uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) n |= std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) n |= std::uint8_t(bytes[i + 2]);
    out += abc[(n >> 18) & 63];
    out += abc[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? abc[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? abc[n & 63] : '=';
  }
  return out;
}

// One triangle (1,0,0) (0,2,0) (0,0,3), indexed with uint16, padded to 44 bytes.
inline std::string gltf_buffer() {
  Bytes b;
  for (float v : {1.f, 0.f, 0.f, 0.f, 2.f, 0.f, 0.f, 0.f, 3.f}) b.put(v);
  for (std::uint16_t i : {0, 1, 2, 0}) b.put(i);
  return b.s;
}

// Node 0 translates by (10,0,0) and has child node 1, which rotates by +90 degrees about z (an
// exact column-major matrix) and holds the mesh; node 2 instances the same mesh scaled by 2.
inline std::string gltf_json(const std::string& buffer_entry) {
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 2]}],
  "nodes": [{"name": "parent", "translation": [10, 0, 0], "children": [1]},
            {"name": "child", "mesh": 0,
             "matrix": [0, 1, 0, 0,  -1, 0, 0, 0,  0, 0, 1, 0,  0, 0, 0, 1]},
            {"name": "instance", "mesh": 0, "scale": [2, 2, 2]}],
  "meshes": [{"name": "tri", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                 "min": [0, 0, 0], "max": [1, 2, 3]},
                {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                  {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
  "buffers": [)" +
         buffer_entry + "]}";
}

// The same scene as GLB: header, the JSON chunk padded to 4 bytes, the BIN chunk.
inline std::string glb() {
  std::string json = gltf_json(R"({"byteLength": 44})");
  while (json.size() % 4) json += ' ';
  const std::string bin = gltf_buffer();
  Bytes b;
  b.s = "glTF";
  b.put<std::uint32_t>(2).put<std::uint32_t>(std::uint32_t(12 + 8 + json.size() + 8 + bin.size()));
  b.put<std::uint32_t>(std::uint32_t(json.size())).put<std::uint32_t>(0x4E4F534A);
  b.s += json;
  b.put<std::uint32_t>(std::uint32_t(bin.size())).put<std::uint32_t>(0x004E4942);
  return b.s + bin;
}

}  // namespace epobvh::samples
