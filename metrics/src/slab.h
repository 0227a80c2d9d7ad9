#pragma once
// The robust slab test of the counting kernels (traversal.h, wide_traversal.h): Ize, "Robust BVH
// Ray Traversal", JCGT 2013.

#include <cstdint>
#include <limits>

#include "epobvh/core/box.h"
#include "epobvh/core/wide_bvh.h"
#include "epobvh/metrics/rays.h"

namespace epobvh::detail {

// gamma(n) = n u / (1 - n u) with u = 2^-24 (Pharr, Jakob and Humphreys, PBR 3.9): the bound on
// the relative rounding error of the slab distances.
constexpr float kGamma3 = 3.0f * 0x1p-24f / (1.0f - 3.0f * 0x1p-24f);
constexpr float kExitScale = 1.0f + 2.0f * kGamma3;

// What the slab test needs per ray; hand-written because it runs for every node visit of every
// ray: the inverse direction and, per axis, the offset (0 or 3) of the near plane in the box's
// {lo, hi} float array, so that no per-axis min/max or swap is needed.
struct SlabRay {
  Vec3f org, inv;
  int near[3], far[3];
  // The same planes in a WideNode, whose lo[3][W] and hi[3][W] arrays lie back to back.
  std::uint32_t wide_near[3], wide_far[3];

  explicit SlabRay(const Ray& r) : org(r.org) {
    inv = {1.0f / r.dir.x, 1.0f / r.dir.y, 1.0f / r.dir.z};
    for (int k = 0; k < 3; ++k) {
      near[k] = (&inv.x)[k] >= 0 ? k : k + 3;
      far[k] = (&inv.x)[k] >= 0 ? k + 3 : k;
      wide_near[k] = (near[k] >= 3 ? 3 * kMaxWidth : 0) + k * kMaxWidth;
      wide_far[k] = (far[k] >= 3 ? 3 * kMaxWidth : 0) + k * kMaxWidth;
    }
  }

  // Entry distance into `b` if the segment [tmin, tmax] overlaps it, else +inf. An axis whose
  // direction is zero gives 0 * inf = NaN when the origin lies on a slab plane; the comparisons
  // below are written so that NaN never narrows the interval (the conservative choice).
  float enter(const Boxf& b, float tmin, float tmax) const {
    return interval(&b.lo.x, near, far, tmin, tmax);
  }
  // The same for slot s of a wide node: the same arithmetic, so that a wide and a binary node
  // over one box give the same distance.
  float enter(const WideNode& n, std::uint32_t s, float tmin, float tmax) const {
    return interval(&n.lo[0][0] + s, wide_near, wide_far, tmin, tmax);
  }

 private:
  template <typename Offset>
  float interval(const float* f, const Offset* nr, const Offset* fr, float tmin, float tmax) const {
    float tn = tmin, tf = tmax;
    for (int k = 0; k < 3; ++k) {
      const float o = (&org.x)[k], i = (&inv.x)[k];
      const float t0 = (f[nr[k]] - o) * i;
      const float t1 = (f[fr[k]] - o) * i * kExitScale;
      tn = t0 > tn ? t0 : tn;
      tf = t1 < tf ? t1 : tf;
    }
    return tn <= tf ? tn : std::numeric_limits<float>::infinity();
  }
};

}  // namespace epobvh::detail
