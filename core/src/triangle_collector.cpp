#include "triangle_collector.h"

#include <fmt/format.h>

#include "epobvh/core/error.h"

namespace epobvh::detail {

void TriangleCollector::out_of_range(const Triangle& t, const std::string& where) const {
  const Vec3f& worst = max_abs(t.v0) >= max_abs(t.v1) && max_abs(t.v0) >= max_abs(t.v2) ? t.v0
                       : max_abs(t.v1) >= max_abs(t.v2)                                 ? t.v1
                                                                                        : t.v2;
  throw InputError(fmt::format(
      "{}: {}: vertex {} is outside the coordinate range [-{:g}, {:g}] (docs/formats.md)",
      scene_.name, where, point_text(worst), kMaxSceneCoordinate, kMaxSceneCoordinate));
}

void TriangleCollector::finish(const std::string& source) {
  LoadReport& r = scene_.report;
  if (r.non_finite > 0)
    r.warnings.push_back(
        fmt::format("{}: {} triangle(s) with a NaN or infinite coordinate dropped (first: {})",
                    source, r.non_finite, first_non_finite_));
  if (r.zero_area > 0)
    r.warnings.push_back(fmt::format("{}: {} zero-area triangle(s) {} (first: {})", source,
                                     r.zero_area, options_.keep_degenerate ? "kept" : "dropped",
                                     first_zero_area_));
  if (r.triangles_read == 0) throw InputError(source + ": the scene has no triangles");
  if (scene_.triangles.empty())
    throw InputError(
        fmt::format("{}: no usable triangles: all {} are degenerate ({} zero-area, {} non-finite)",
                    source, r.triangles_read, r.zero_area, r.non_finite));
}

}  // namespace epobvh::detail
