#pragma once

#include "epobvh/core/box.h"

namespace epobvh {

// A triangle with float32 corners: scenes are stored as triangle soups, which is what every
// builder, the EPO walk and the traversal kernel read.
struct Triangle {
  Vec3f v0, v1, v2;

  Boxf bounds() const { return Boxf{}.extend(v0).extend(v1).extend(v2); }
  Vec3f centroid() const { return (v0 + v1 + v2) * (1.0f / 3.0f); }
  // Area in double precision: A_P sums millions of these.
  double area() const {
    const Vec3d a(v0), b(v1), c(v2);
    return 0.5 * length(cross(b - a, c - a));
  }
  bool finite() const { return is_finite(v0) && is_finite(v1) && is_finite(v2); }
  const Vec3f& operator[](int i) const { return i == 0 ? v0 : (i == 1 ? v1 : v2); }
};

}  // namespace epobvh
