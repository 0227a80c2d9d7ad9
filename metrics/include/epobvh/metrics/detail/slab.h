#pragma once
// The robust slab test both traversal kernels share, so that they compute the same entry
// distances bit for bit (Ize, "Robust BVH Ray Traversal", JCGT 2013).

#include <limits>

#include "epobvh/core/box.h"
#include "epobvh/metrics/rays.h"

namespace epobvh::detail {

// gamma(n) = n u / (1 - n u) with u = 2^-24 (Pharr, Jakob and Humphreys, PBR 3.9): the bound on
// the relative rounding error of the slab distances. The exit distance is enlarged by
// 1 + 2 gamma(3) so that box rounding never culls a triangle the watertight test would hit.
inline constexpr float kGamma3 = 3.0f * 0x1p-24f / (1.0f - 3.0f * 0x1p-24f);
inline constexpr float kExitScale = 1.0f + 2.0f * kGamma3;

// What the slab test needs per ray; hand-written because it runs for every node visit of every
// ray: the inverse direction and, per axis, the offset (0 or 3) of the near plane in the box's
// {lo, hi} float array, so that no per-axis min/max or swap is needed.
struct SlabRay {
  Vec3f org, inv;
  int near[3], far[3];

  explicit SlabRay(const Ray& r) : org(r.org) {
    inv = {1.0f / r.dir.x, 1.0f / r.dir.y, 1.0f / r.dir.z};
    for (int k = 0; k < 3; ++k) {
      near[k] = (&inv.x)[k] >= 0 ? k : k + 3;
      far[k] = (&inv.x)[k] >= 0 ? k + 3 : k;
    }
  }

  // Entry distance into `b` if the segment [tmin, tmax] overlaps it, else +inf. An axis whose
  // direction is zero gives 0 * inf = NaN when the origin lies on a slab plane; the comparisons
  // below are written so that NaN never narrows the interval (the conservative choice).
  float enter(const Boxf& b, float tmin, float tmax) const {
    const float* f = &b.lo.x;
    float tn = tmin, tf = tmax;
    for (int k = 0; k < 3; ++k) {
      const float o = (&org.x)[k], i = (&inv.x)[k];
      const float t0 = (f[near[k]] - o) * i;
      const float t1 = (f[far[k]] - o) * i * kExitScale;
      tn = t0 > tn ? t0 : tn;
      tf = t1 < tf ? t1 : tf;
    }
    return tn <= tf ? tn : std::numeric_limits<float>::infinity();
  }
};

}  // namespace epobvh::detail
