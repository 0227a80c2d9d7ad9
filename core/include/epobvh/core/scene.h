#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "epobvh/core/triangle.h"

namespace epobvh {

// What loading found, for the scene summary and for warnings.
struct LoadReport {
  std::uint64_t triangles_read = 0;   // after triangulation, before any is dropped
  std::uint64_t zero_area = 0;        // exactly zero area (double-precision cross product)
  std::uint64_t non_finite = 0;       // a NaN or infinite coordinate
  std::uint64_t dropped = 0;          // removed from `triangles`
  std::vector<std::string> warnings;  // for people: what was dropped, naming file and line
};

struct Scene {
  std::string name;  // the spec it was made from: a path or "builtin:room?tris=..."
  std::vector<Triangle> triangles;
  LoadReport report;
};

struct SceneSummary {
  std::uint64_t triangles = 0;
  std::uint64_t zero_area = 0;  // among `triangles` (non-zero only when kept)
  Boxf bounds;
  double surface_area = 0;  // A_P: the sum of the triangle areas
};

SceneSummary summarize(const Scene& scene);

// Total triangle area A_P, summed in a fixed order so that it is the same bits everywhere.
double total_area(const std::vector<Triangle>& triangles);

// A 64-bit fingerprint of the triangle positions; a .bvh file stores it so that a tree is never
// measured against a scene it was not built for.
std::uint64_t fingerprint(const std::vector<Triangle>& triangles);

}  // namespace epobvh
