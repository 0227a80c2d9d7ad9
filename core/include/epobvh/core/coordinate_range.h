#pragma once
// The coordinates the program handles, decided once (docs/formats.md, "Coordinate range").
//
// Embree's cross-check is what bounds them: its triangle test loses hits from scene coordinates of
// about 2e13 (measured: Embree agrees on every ray of a scene scaled to 8.8e12, on 3/4 of them at
// 3.5e13; tests/metrics/test_large_coordinates.cpp), and it asserts, ending the process, on a ray
// component beyond 1.844e18 (its FLT_LARGE). Rays and cameras are held to kMaxRayCoordinate, and
// scenes to a tenth of it, so that what is derived from a scene (the default camera, at most about
// 4.1 times the largest coordinate from the origin, and ray origins lifted off the surface) stays
// within the ray range.

#include <cmath>
#include <string>

#include "epobvh/core/vec3.h"

namespace epobvh {

// Ray origins and direction components, camera eye and target: |x| <= 1e13.
inline constexpr double kMaxRayCoordinate = 1e13;
// A ray direction's largest |component|: at least the inverse of the ray range, so that its
// squared length and the distances along it across the ray range stay normal floats.
inline constexpr double kMinRayDirection = 1 / kMaxRayCoordinate;
// Scene vertices: |x| <= 1e12.
inline constexpr double kMaxSceneCoordinate = kMaxRayCoordinate / 10;

// The largest |component| of v (NaN compares false everywhere: is_finite() first).
inline double max_abs(const Vec3f& v) {
  return std::fmax(std::fabs(double(v.x)),
                   std::fmax(std::fabs(double(v.y)), std::fabs(double(v.z))));
}

// Finite, and every component within +-limit.
inline bool within(const Vec3f& v, double limit) { return is_finite(v) && max_abs(v) <= limit; }

// The distance from |x| to the next float: the resolution of coordinates near x.
inline double float_spacing(double x) {
  const float f = float(std::fabs(x));
  return double(std::nextafter(f, INFINITY)) - double(f);
}

// "(1e+20, 0, 0)": a point in messages.
std::string point_text(const Vec3f& v);

}  // namespace epobvh
