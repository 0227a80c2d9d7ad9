#pragma once
// The ray options of `trace` and `metrics`: which sets, the camera, saving and loading ray files.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "epobvh/core/scene.h"
#include "epobvh/metrics/rays.h"

namespace epobvh::cli {

struct RayArgs {
  std::string spec;    // --rays diffuse:N,primary:WxH,ao:N
  std::string camera;  // --camera "eye=.. target=.. up=.. fov=.."
  std::string camera_file;
  std::string ray_file;  // --ray-file: read the sets from here instead of generating them
  std::string save_rays;
  bool no_embree = false;
  int timed = 0;  // --timed R: median of R runs of the timing kernel; 0: not timed
  RayOptions options;
};

// --rays --camera --camera-file --ray-file --save-rays --no-embree-check --timed (the seed is
// --seed).
void add_ray_options(CLI::App& cmd, RayArgs& args);
bool wants_rays(const RayArgs& args);

// The ray sets to trace: read from --ray-file (checked against the scene), or generated.
std::vector<RaySet> ray_sets(const Scene& scene, RayArgs& args, std::uint64_t seed);

}  // namespace epobvh::cli
