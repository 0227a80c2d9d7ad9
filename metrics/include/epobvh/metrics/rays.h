#pragma once
// Ray sets for measuring traversal cost. Three kinds (docs/traversal.md):
//   primary  one ray per pixel of a pinhole camera (camera.h), through the pixel centre
//   diffuse  origins uniform by area over the triangles, directions cosine-distributed in the
//            hemisphere of a randomly chosen side: the rays EPO models (Aila et al. 2013)
//   ao       diffuse rays with a maximum distance, traced as any-hit
// Every ray is a pure function of (seed, kind, ray index), so a set is the same bits for any
// thread count, and every tree of a scene is measured with the same rays (or a saved file).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "epobvh/core/triangle.h"
#include "epobvh/metrics/camera.h"

namespace epobvh {

// 32 bytes: the segment org + t * dir for t in [tmin, tmax].
struct Ray {
  Vec3f org;
  float tmin = 0;
  Vec3f dir;
  float tmax = 0;
};
static_assert(sizeof(Ray) == 32);

enum class RayKind : std::uint32_t { primary = 0, diffuse = 1, ao = 2 };

const char* to_string(RayKind kind);
// Any-hit (occlusion) traversal is used for ao, closest-hit for the others.
inline bool any_hit(RayKind kind) { return kind == RayKind::ao; }

// One part of a spec string: "diffuse:N", "ao:N" or "primary:WxH".
struct RaySetSpec {
  RayKind kind = RayKind::diffuse;
  std::uint64_t count = 0;              // rays (width * height for primary)
  std::uint32_t width = 0, height = 0;  // primary only
};

// Parses "diffuse:1000000,primary:1024x768,ao:1000000". Throws InputError naming the bad part.
std::vector<RaySetSpec> parse_ray_spec(std::string_view spec);

struct RayOptions {
  std::uint64_t seed = 1;
  // Diffuse and ao origins are lifted off the surface by this fraction of the scene diagonal,
  // along the chosen side's normal, so that a ray does not hit its own triangle.
  double offset = 1e-5;
  // The ao rays' maximum distance, as a fraction of the scene diagonal.
  double ao_distance = 0.1;
  // The primary rays' camera; unset: default_camera() of the scene bounds.
  bool has_camera = false;
  Camera camera;
};

struct RaySet {
  RayKind kind = RayKind::diffuse;
  std::uint32_t width = 0, height = 0;  // primary: rays[y * width + x], row 0 at the top
  std::uint64_t seed = 0;               // what it was generated from, for people
  std::vector<Ray> rays;
};

// Generates one set over `triangles` (non-empty; the diffuse and ao kinds need a positive total
// area). Runs in parallel, deterministic.
RaySet generate_rays(const std::vector<Triangle>& triangles, const RaySetSpec& spec,
                     const RayOptions& options);
std::vector<RaySet> generate_rays(const std::vector<Triangle>& triangles,
                                  const std::vector<RaySetSpec>& specs, const RayOptions& options);

// A ray file: the sets and the fingerprint() of the scene they were generated for.
struct RayFile {
  std::uint64_t scene_fingerprint = 0;
  std::vector<RaySet> sets;
};

void write_rays(const std::string& path, const RayFile& file);
// Throws InputError naming the file and the byte offset of a malformed or truncated part.
RayFile read_rays(const std::string& path);

}  // namespace epobvh
