#pragma once
// Loading scenes: OBJ, PLY (ascii, binary little and big endian; face lists and triangle strips),
// glTF 2.0 / GLB (through assimp, node transforms and instances flattened), each also gzipped
// (.obj.gz, .ply.gz), and the procedural built-in scenes ("builtin:room?tris=200000&seed=1").

#include <string>
#include <vector>

#include "epobvh/core/scene.h"

namespace epobvh {

struct LoadOptions {
  // Zero-area triangles are dropped unless this is set. Non-finite triangles are always dropped
  // (they cannot be bounded); both are counted in the LoadReport.
  bool keep_degenerate = false;
};

// Loads a scene from a file path or a "builtin:" spec. The format is recognised by content (a PLY
// header, the GLB or gzip magic) or else by extension; docs/formats.md lists what is accepted.
// Throws InputError naming the file and the line (text formats) or byte offset (binary formats;
// into the decompressed data for gzip) of the first problem. There is no cache: the 7.7M-triangle
// sanmiguel_partial.ply.gz loads in about 3 s of CPU time.
// Warnings (degenerate triangles dropped or kept, trailing data ignored) go to
// Scene::report.warnings, each naming the file and the first offending line, face or byte.
Scene load_scene(const std::string& spec, const LoadOptions& options = {});

// A scene of triangles held in memory, checked and reported as a loaded file's are (a corner
// outside the coordinate range is an error, degenerate triangles dropped or kept and counted,
// "triangle I" naming the first of each kind). Throws InputError naming `name`.
Scene make_scene(const std::string& name, const std::vector<Triangle>& triangles,
                 const LoadOptions& options = {});

// Writes the triangles, for other tools to read, by the path's extension: .ply (binary little
// endian, three vertices per triangle, the floats exactly) or .obj (text, every float in 9
// significant digits, which read back to the same float). load_scene reads either back to the
// same triangles in the same order. Throws InputError for another extension or a failed write.
void write_scene(const std::string& path, const std::vector<Triangle>& triangles);

}  // namespace epobvh
