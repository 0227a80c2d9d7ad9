#pragma once
// Ambient occlusion: per sample a jittered camera ray (closest hit) and, where it hits, one ray
// into the cosine-weighted hemisphere of the surface (any hit within a distance). Every pixel's
// random numbers come from (seed, pixel) alone, so the image is the same for any thread count.

#include <epobvh/metrics/camera.h>

#include <cstdint>
#include <vector>

#include "traverse.h"

namespace renderer {

struct Settings {
  std::uint32_t width = 256, height = 192;
  std::uint32_t spp = 4;  // samples per pixel, each one camera ray and one occlusion ray
  std::uint64_t seed = 1;
  unsigned threads = 0;      // 0: every hardware thread
  float ao_distance = 0.1f;  // of the scene diagonal, as epobvh's own ao rays
  float offset = 1e-4f;      // occlusion rays start this far off the surface, of the diagonal
};

struct GrayImage {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // row-major, row 0 at the top
};

struct RenderStats {
  std::uint64_t rays = 0;  // camera and occlusion rays traced
  double seconds = 0;      // wall clock
  double cpu_seconds = 0;  // of all threads: what a shared machine does not inflate as much
};

// `diagonal` is the length of the scene bounds' diagonal: it scales the occlusion distance and
// the offset.
GrayImage render(const Scene& scene, const epobvh::CameraFrame& camera, float diagonal,
                 const Settings& settings, RenderStats& stats);

// Writes an 8-bit grayscale PNG; false when the file cannot be written.
bool write_png(const char* path, const GrayImage& image);

}  // namespace renderer
