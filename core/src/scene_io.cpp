#include "epobvh/core/scene_io.h"

#include <fmt/format.h>

#include "epobvh/core/builtin_scenes.h"
#include "epobvh/core/error.h"
#include "loaders.h"

namespace epobvh {
namespace {

using detail::SourceFile;

bool starts_with(const std::string& bytes, std::string_view magic) {
  return bytes.compare(0, magic.size(), magic) == 0;
}

// The content decides where it can (a PLY header, a GLB magic); otherwise the extension.
void load_file(const SourceFile& src, detail::TriangleCollector& out) {
  const std::string ext = detail::format_extension(src.path);
  if (starts_with(src.bytes, "ply\n") || starts_with(src.bytes, "ply\r\n") || ext == "ply")
    return detail::load_ply(src, out);
  if (starts_with(src.bytes, "glTF") || ext == "gltf" || ext == "glb")
    return detail::load_gltf(src, out);
  if (ext == "obj") return detail::load_obj(src, out);
  src.fail(
      fmt::format("unknown scene format '{}': no PLY or glTF header, and the extension is not "
                  ".obj, .ply, .gltf or .glb (each optionally .gz)",
                  ext));
}

}  // namespace

Scene make_scene(const std::string& name, const std::vector<Triangle>& triangles,
                 const LoadOptions& options) {
  Scene scene;
  scene.name = name;
  detail::TriangleCollector out(options, scene);
  out.reserve(triangles.size());
  for (std::size_t i = 0; i < triangles.size(); ++i)
    out.add(triangles[i], [&] { return fmt::format("triangle {}", i); });
  out.finish(name);
  return scene;
}

Scene load_scene(const std::string& spec, const LoadOptions& options) {
  if (spec.starts_with("builtin:"))
    return make_scene(spec, make_builtin(parse_builtin_spec(spec)), options);
  Scene scene;
  scene.name = spec;
  detail::TriangleCollector out(options, scene);
  load_file(detail::read_source(spec), out);
  out.finish(spec);
  return scene;
}

}  // namespace epobvh
