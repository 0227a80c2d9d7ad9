#pragma once
// Loading scenes: OBJ, PLY (ascii, binary little and big endian; face lists and triangle strips),
// glTF 2.0 / GLB (through assimp, node transforms and instances flattened), each also gzipped
// (.obj.gz, .ply.gz), and the procedural built-in scenes ("builtin:room?tris=200000&seed=1").

#include <string>

#include "epobvh/core/scene.h"

namespace epobvh {

struct LoadOptions {
  // Zero-area triangles are dropped unless this is set. Non-finite triangles are always dropped
  // (they cannot be bounded); both are counted in the LoadReport.
  bool keep_degenerate = false;
  // Large files (more than a million triangles) are cached as a raw triangle soup next to the
  // system temp dir, keyed by path, size and mtime; see docs/formats.md.
  bool use_cache = true;
};

// Loads a scene from a file path or a "builtin:" spec. Throws InputError naming the file and the
// line (text formats) or byte offset (binary formats) of the first problem.
Scene load_scene(const std::string& spec, const LoadOptions& options = {});

}  // namespace epobvh
