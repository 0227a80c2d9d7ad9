// Seeds of our own binary formats, written by the library's writers, and of the text parsers,
// after the tests' strings and the shipped configs.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "epobvh/builder/build.h"
#include "epobvh/builder/collapse.h"
#include "epobvh/core/bvh_io.h"
#include "epobvh/core/scene_io.h"
#include "epobvh/metrics/rays.h"
#include "seeds.h"

namespace epobvh::fuzz {
namespace {

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const char* kConfig = R"([experiment]
name = "tiny"
[costs]
ct = 2.0
ci = 0.5
[[scene]]
spec = "builtin:room?tris=500&seed=3"
camera = "eye=2,1.7,2 target=18,1.2,18 fov=70"
[[scene]]
name = "mesh"
spec = "meshes/thing.ply.gz"
keep_degenerate = true
[[rays]]
type = "diffuse"
count = 1000
seed = 9
[[rays]]
type = "primary"
width = 8
height = 4
[[builder]]
name = "sah"
max_leaf = [1, 4]
bins = [8, 16, 32]
[[builder]]
name = "epo"
alpha = [0.5, 1.0]
spatial_splits = true
[heatmap]
trees = ["sah max_leaf=4 bins=8"]
width = 64
height = 48
)";

}  // namespace

Corpus binary_seeds(const std::string& target) {
  const Scene scene = load_scene("builtin:room?tris=200&seed=1");
  const std::string tmp = (std::filesystem::temp_directory_path() / "epobvh_seed.bin").string();
  if (target == "bvh") {
    // A binary tree (version 1) and its BVH4 and BVH8 (version 2).
    const Bvh bvh = build(scene.triangles, "sah", {});
    Corpus c;
    for (std::uint32_t width : {2u, 4u, 8u}) {
      BvhFile f{bvh, fingerprint(scene.triangles), "sah"};
      if (width > 2) f.wide = collapse(bvh, {.width = width});
      write_bvh(tmp, f);
      c.emplace(fmt::format("{}{}", target, width > 2 ? fmt::format("_w{}", width) : ""),
                file_bytes(tmp));
    }
    std::filesystem::remove(tmp);
    return c;
  }
  const auto specs = parse_ray_spec("diffuse:20,primary:4x3,ao:10");
  write_rays(tmp, {fingerprint(scene.triangles), generate_rays(scene.triangles, specs, {})});
  Corpus c{{target, file_bytes(tmp)}};
  std::filesystem::remove(tmp);
  return c;
}

Corpus text_seeds(const std::string& target, const std::string& source_dir) {
  if (target == "config")
    return {{"tiny.toml", kConfig},
            {"demo.toml", file_bytes(source_dir + "/experiments/demo.toml")},
            {"paper.toml", file_bytes(source_dir + "/experiments/paper.toml")}};
  if (target == "ray_spec")
    return {{"all", "diffuse:1000000,primary:1024x768,ao:1000000"},
            {"one", "primary:8x6"},
            {"ao", "ao:10"}};
  if (target == "camera")
    return {{"full", "eye=1,2,3 target=0,0,0 up=0,1,0 fov=45"},
            {"lines", "eye=2,1.7,2\ntarget=18,1.2,18 # across the room\nfov=70;up=0,0,1"}};
  if (target == "builtin")
    return {{"room", "builtin:room?tris=200&seed=1"},
            {"foliage", "builtin:foliage?seed=7&tris=300"},
            {"kind", "builtin:slivers"}};
  return {};
}

}  // namespace epobvh::fuzz
