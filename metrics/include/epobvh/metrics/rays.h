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

// The most rays one command holds, in all its sets together: 2^28 (16384 x 16384 primary rays).
// A ray takes 32 bytes and its results about as many again, so this is about 16 GiB; a request
// beyond it is refused before anything is allocated (docs/traversal.md).
inline constexpr std::uint64_t kMaxRays = std::uint64_t(1) << 28;
inline constexpr std::uint32_t kMaxImageSide = 16384;  // pixels on a side of a primary set

// Parses "diffuse:1000000,primary:1024x768,ao:1000000". Throws InputError naming the bad part,
// also for more than kMaxRays rays in all.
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

// Whether a ray can be traced (by our kernel and by Embree): finite, origin and direction within
// kMaxRayCoordinate (coordinate_range.h), a direction whose largest component is at least
// kMinRayDirection, 0 <= tmin <= tmax (tmax may be +inf).
bool valid_ray(const Ray& r);
// Throws InputError "WHAT: ray I: ..." for the first ray of the set that is not valid. Every set
// passes through it before it is traced.
void check_rays(const RaySet& set, std::string_view what);

// Generates one set over `triangles` (non-empty; the diffuse and ao kinds need a positive total
// area, and a scene small enough against its distance from the origin that floats can lift the
// origins off the surface: InputError otherwise). Runs in parallel, deterministic.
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
