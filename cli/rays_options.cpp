#include "rays_options.h"

#include <fmt/format.h>

#include <algorithm>

#include "common.h"
#include "epobvh/core/error.h"
#include "epobvh/metrics/camera.h"

namespace epobvh::cli {

void add_ray_options(CLI::App& cmd, RayArgs& a) {
  cmd.add_option("--rays", a.spec, "ray sets, e.g. diffuse:1000000,primary:1024x768,ao:1000000")
      ->check([](const std::string& v) { return v.empty() ? std::string("empty ray spec") : ""; });
  cmd.add_option("--camera", a.camera,
                 "primary camera: \"eye=X,Y,Z target=X,Y,Z up=X,Y,Z fov=DEG\", or \"outside\" "
                 "(default: the scene's sidecar SCENE.camera, else outside the bounds)");
  input_path(cmd, cmd.add_option("--camera-file", a.camera_file,
                                 "a file with the camera in the same syntax")
                      ->check(CLI::ExistingFile));
  input_path(cmd, cmd.add_option("--ray-file", a.ray_file, "trace the ray sets saved in this file")
                      ->check(CLI::ExistingFile));
  output_path(
      cmd, cmd.add_option("--save-rays", a.save_rays, "save the generated ray sets to this file"));
  cmd.add_flag("--no-embree-check", a.no_embree, "skip the cross-check with Embree's intersector");
  cmd.add_option("--timed", a.timed,
                 "also time the sets with the timing kernel: the median of this many runs, on one "
                 "thread and on all (docs/traversal.md)")
      ->check(CLI::Range(1, 1000));
}

bool wants_rays(const RayArgs& a) {
  const bool rays = !a.spec.empty() || !a.ray_file.empty();
  // A camera or a file to save to without rays would be ignored without a word.
  if (!rays && (!a.camera.empty() || !a.camera_file.empty() || !a.save_rays.empty()))
    throw InputError("--camera, --camera-file and --save-rays need --rays");
  return rays;
}

std::vector<RaySet> ray_sets(const Scene& scene, RayArgs& a, std::uint64_t seed) {
  if (!a.ray_file.empty()) {
    if (!a.spec.empty()) throw InputError("give --rays or --ray-file, not both");
    RayFile f = staged("reading " + a.ray_file, [&] { return read_rays(a.ray_file); });
    if (f.scene_fingerprint != fingerprint(scene.triangles))
      throw InputError(fmt::format("{}: the rays were generated for another scene than {}",
                                   a.ray_file, scene.name));
    return std::move(f.sets);
  }
  a.options.seed = seed;
  const auto specs = parse_ray_spec(a.spec);
  const bool primary = std::any_of(specs.begin(), specs.end(),
                                   [](const RaySetSpec& s) { return s.kind == RayKind::primary; });
  // Without primary rays only an explicit camera is read, to report its errors; a broken sidecar
  // must not stop a diffuse-only trace.
  if (primary || !a.camera.empty() || !a.camera_file.empty()) {
    const Boxf bounds = summarize(scene).bounds;
    a.options.camera = choose_camera({a.camera, "--camera", a.camera_file}, scene.name, bounds);
    // The outside view stays unset, so that messages call it the default camera.
    a.options.has_camera = !(a.options.camera == default_camera(bounds));
  }
  auto sets = staged("generating rays " + a.spec,
                     [&] { return generate_rays(scene.triangles, specs, a.options); });
  if (!a.save_rays.empty()) write_rays(a.save_rays, {fingerprint(scene.triangles), sets});
  return sets;
}

}  // namespace epobvh::cli
