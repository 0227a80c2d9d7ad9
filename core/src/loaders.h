#pragma once
// The file-format loaders behind load_scene(). Each reads a whole SourceFile and sends its
// triangles, in file order, to the collector; each throws InputError naming the file and the line
// or byte offset of the first problem.

#include "loader_source.h"
#include "triangle_collector.h"

namespace epobvh::detail {

void load_obj(const SourceFile& src, TriangleCollector& out);
void load_ply(const SourceFile& src, TriangleCollector& out);
// glTF 2.0 (.gltf, .glb) through assimp, node transforms and instances flattened to world space.
void load_gltf(const SourceFile& src, TriangleCollector& out);
// Throws InputError naming the byte when a GLB file's header or chunk lengths do not fit the file.
void check_glb_container(const SourceFile& src);

}  // namespace epobvh::detail
