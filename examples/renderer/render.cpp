#include "render.h"

#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <numbers>
#include <thread>

namespace renderer {

namespace {

using epobvh::Vec3f;

// splitmix64: small, and good enough that neighbouring pixel seeds give unrelated sequences.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  float uniform() { return float(next() >> 40) * 0x1p-24f; }  // [0, 1)

 private:
  std::uint64_t state_;
};

Random pixel_random(std::uint64_t seed, std::uint32_t x, std::uint32_t y) {
  Random mix(seed ^ (std::uint64_t(y) << 32 | x));
  return Random(mix.next());
}

Vec3f normalized(const Vec3f& v) { return v * (1.0f / epobvh::length(v)); }

// The camera ray through the image point (px, py), in pixels from the top left corner.
Ray camera_ray(const epobvh::CameraFrame& c, float px, float py) {
  const float u = 2 * px / c.width - 1, v = 1 - 2 * py / c.height;
  return {c.eye, normalized(c.forward + c.right * u + c.up * v)};
}

// The triangle's normal, turned to face the ray's origin.
Vec3f facing_normal(const epobvh::Triangle& tri, const Vec3f& dir) {
  const Vec3f n = normalized(epobvh::cross(tri.v1 - tri.v0, tri.v2 - tri.v0));
  return epobvh::dot(n, dir) > 0 ? -n : n;
}

// A direction of the hemisphere around n, with density cos(theta) / pi.
Vec3f cosine_direction(const Vec3f& n, Random& random) {
  const float r = std::sqrt(random.uniform()),
              phi = 2 * std::numbers::pi_v<float> * random.uniform();
  // An orthonormal basis around n (Duff et al. 2017).
  const float sign = std::copysign(1.0f, n.z), a = -1 / (sign + n.z), b = n.x * n.y * a;
  const Vec3f t(1 + sign * n.x * n.x * a, sign * b, -sign * n.x);
  const Vec3f s(b, sign + n.y * n.y * a, -n.y);
  const float h = std::sqrt(std::max(0.0f, 1 - r * r));
  return normalized(t * (r * std::cos(phi)) + s * (r * std::sin(phi)) + n * h);
}

struct PixelContext {
  const Scene& scene;
  const epobvh::CameraFrame& camera;
  float ao_distance, offset;  // in scene units
  std::uint32_t spp;
};

// The pixel's unoccluded fraction in [0, 1]; background (a camera ray that misses) is 0.
float shade(const PixelContext& c, std::uint32_t x, std::uint32_t y, Random random,
            std::uint64_t& rays) {
  float sum = 0;
  for (std::uint32_t s = 0; s < c.spp; ++s) {
    const Ray ray = camera_ray(c.camera, x + random.uniform(), y + random.uniform());
    const Hit hit = c.scene.closest_hit(ray);
    ++rays;
    if (!hit.found()) continue;
    const Vec3f n = facing_normal(c.scene.triangle(hit.triangle), ray.dir);
    const Vec3f p = ray.org + ray.dir * hit.t + n * c.offset;
    const Ray occlusion{p, cosine_direction(n, random), c.ao_distance};
    ++rays;
    if (!c.scene.any_hit(occlusion)) sum += 1;
  }
  return sum / float(c.spp);
}

std::uint8_t to_byte(float value) {  // gamma 2
  return std::uint8_t(std::lround(255 * std::sqrt(std::clamp(value, 0.0f, 1.0f))));
}

}  // namespace

GrayImage render(const Scene& scene, const epobvh::CameraFrame& camera, float diagonal,
                 const Settings& settings, RenderStats& stats) {
  GrayImage image{settings.width, settings.height,
                  std::vector<std::uint8_t>(std::size_t(settings.width) * settings.height)};
  const PixelContext context{scene, camera, settings.ao_distance * diagonal,
                             settings.offset * diagonal, settings.spp};
  std::atomic<std::uint32_t> next_row{0};
  std::atomic<std::uint64_t> rays{0};
  // Rows are handed out one at a time; a pixel's value does not depend on who renders it.
  auto work = [&] {
    std::uint64_t my_rays = 0;
    for (std::uint32_t y; (y = next_row++) < image.height;)
      for (std::uint32_t x = 0; x < image.width; ++x)
        image.pixels[std::size_t(y) * image.width + x] =
            to_byte(shade(context, x, y, pixel_random(settings.seed, x, y), my_rays));
    rays += my_rays;
  };
  const unsigned n =
      settings.threads ? settings.threads : std::max(1u, std::thread::hardware_concurrency());
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  std::vector<std::thread> workers;
  for (unsigned i = 0; i < n; ++i) workers.emplace_back(work);
  for (std::thread& w : workers) w.join();
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  stats.cpu_seconds = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  stats.rays = rays;
  return image;
}

bool write_png(const char* path, const GrayImage& image) {
  return stbi_write_png(path, int(image.width), int(image.height), 1, image.pixels.data(),
                        int(image.width)) != 0;
}

}  // namespace renderer
