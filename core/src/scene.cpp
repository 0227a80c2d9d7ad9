#include "epobvh/core/scene.h"

#include "epobvh/core/hash.h"
#include "epobvh/core/parallel.h"

namespace epobvh {

double total_area(const std::vector<Triangle>& triangles) {
  return deterministic_sum<double>(triangles.size(), 16384, [&](std::size_t b, std::size_t e) {
    double s = 0;
    for (std::size_t i = b; i < e; ++i) s += triangles[i].area();
    return s;
  });
}

SceneSummary summarize(const Scene& scene) {
  SceneSummary s;
  s.triangles = scene.triangles.size();
  for (const Triangle& t : scene.triangles) {
    s.bounds.extend(t.bounds());
    if (t.area() == 0.0) ++s.zero_area;
  }
  s.surface_area = total_area(scene.triangles);
  return s;
}

std::uint64_t fingerprint(const std::vector<Triangle>& triangles) {
  // docs/bvh-format.md fixes this hash: the count, then each 65,536-triangle chunk's own hash.
  Fnv1a whole;
  whole.value(std::uint64_t(triangles.size()));
  const auto chunk_hash = [&](std::size_t b, std::size_t e) {
    Fnv1a h;
    h.bytes(triangles.data() + b, (e - b) * sizeof(Triangle));
    return h.h;
  };
  return parallel_reduce(triangles.size(), 1 << 16, whole, chunk_hash,
                         [](Fnv1a& acc, std::uint64_t&& part) { acc.value(part); })
      .h;
}

}  // namespace epobvh
