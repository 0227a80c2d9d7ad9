#pragma once
// Reading and writing trees in the versioned little-endian .bvh format of docs/bvh-format.md.

#include <cstdint>
#include <string>

#include "epobvh/core/bvh.h"
#include "epobvh/core/scene.h"

namespace epobvh {

struct BvhFile {
  Bvh bvh;
  std::uint64_t scene_fingerprint = 0;  // fingerprint() of the scene's triangles
  std::string builder;                  // the builder's name and options, for people
};

void write_bvh(const std::string& path, const BvhFile& file);
// Throws InputError naming the file and the byte offset on a malformed or truncated file.
BvhFile read_bvh(const std::string& path);
// Throws InputError naming the file unless the tree in it (read from `path`) was built for
// `scene` (the same fingerprint) and passes the validator (validate.h): what a tree read to be
// measured on a scene must be.
void check_bvh_for(const BvhFile& file, const std::string& path, const Scene& scene);

}  // namespace epobvh
