#pragma once
// Reading and writing trees in the versioned little-endian .bvh format of docs/bvh-format.md.

#include <cstdint>
#include <optional>
#include <string>

#include "epobvh/core/bvh.h"
#include "epobvh/core/scene.h"
#include "epobvh/core/wide_bvh.h"

namespace epobvh {

// A binary tree is written as version 1, a wide one (`wide` set) as version 2; both are read.
struct BvhFile {
  // The binary tree; for a wide file, the wide tree's binary expansion (expand_to_binary), so that
  // what reads binary trees only reads a valid tree over the same boxes and references.
  Bvh bvh;
  std::uint64_t scene_fingerprint = 0;         // fingerprint() of the scene's triangles
  std::string builder;                         // the builder's name and options, for people
  std::optional<WideBvh> wide = std::nullopt;  // a wide tree: written and read as version 2
};

void write_bvh(const std::string& path, const BvhFile& file);
// Throws InputError naming the file and the byte offset on a malformed or truncated file.
BvhFile read_bvh(const std::string& path);
// Throws InputError naming the file unless the tree in it (read from `path`) was built for
// `scene` (the same fingerprint) and passes the validator (validate.h): what a tree read to be
// measured on a scene must be.
void check_bvh_for(const BvhFile& file, const std::string& path, const Scene& scene);

}  // namespace epobvh
