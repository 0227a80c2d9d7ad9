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
  // Hash chunks in parallel, then hash the chunk hashes in order.
  const std::size_t chunk = 1 << 16;
  std::vector<std::uint64_t> part((triangles.size() + chunk - 1) / chunk);
  parallel_chunks(triangles.size(), chunk, [&](std::size_t b, std::size_t e) {
    Fnv1a h;
    h.bytes(triangles.data() + b, (e - b) * sizeof(Triangle));
    part[b / chunk] = h.h;
  });
  Fnv1a h;
  h.value(std::uint64_t(triangles.size()));
  for (std::uint64_t p : part) h.value(p);
  return h.h;
}

}  // namespace epobvh
