// The scene writers. Hand-written: a triangle soup in either format is a header and one loop, less
// code than building an assimp scene for its exporter, and the readers that check them are ours.

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <memory>

#include "epobvh/core/error.h"
#include "epobvh/core/scene_io.h"

namespace epobvh {

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void write_ply(std::ofstream& out, const std::vector<Triangle>& triangles) {
  static_assert(std::endian::native == std::endian::little, "the PLY is written little endian");
  out << "ply\nformat binary_little_endian 1.0\ncomment written by epobvh\n"
      << "element vertex " << 3 * triangles.size()
      << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "element face " << triangles.size() << "\nproperty list uchar int vertex_indices\n"
      << "end_header\n";
  for (const Triangle& t : triangles)
    for (const Vec3f& v : {t.v0, t.v1, t.v2}) out.write(reinterpret_cast<const char*>(&v), 12);
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const char n = 3;
    const std::int32_t idx[3] = {std::int32_t(3 * i), std::int32_t(3 * i + 1),
                                 std::int32_t(3 * i + 2)};
    out.write(&n, 1);
    out.write(reinterpret_cast<const char*>(idx), sizeof idx);
  }
}

void write_obj(std::ofstream& out, const std::vector<Triangle>& triangles) {
  out << "# written by epobvh\n";
  for (const Triangle& t : triangles)
    for (const Vec3f& v : {t.v0, t.v1, t.v2})
      out << fmt::format("v {:.9g} {:.9g} {:.9g}\n", v.x, v.y, v.z);
  for (std::size_t i = 0; i < triangles.size(); ++i)
    out << fmt::format("f {} {} {}\n", 3 * i + 1, 3 * i + 2, 3 * i + 3);
}

}  // namespace

void write_scene(const std::string& path, const std::vector<Triangle>& triangles) {
  const bool ply = ends_with(path, ".ply"), obj = ends_with(path, ".obj");
  if (!ply && !obj) throw InputError(fmt::format("{}: a scene is written as .ply or .obj", path));
  if (ply && 3 * triangles.size() > std::size_t(INT32_MAX))
    throw InputError(fmt::format("{}: too many triangles for 32-bit PLY indices", path));
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(fmt::format("{}: cannot open for writing", path));
  if (ply)
    write_ply(out, triangles);
  else
    write_obj(out, triangles);
  out.flush();
  if (!out) throw InputError(fmt::format("{}: write failed", path));
}

}  // namespace epobvh
