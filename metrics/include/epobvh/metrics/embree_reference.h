#pragma once
// The cross-check of our kernel: the same rays traced with Embree's own scene API (its 8-wide
// BVH and intersectors, rtcIntersect1 / rtcOccluded1), and the per-ray agreement of the two.

#include <memory>
#include <vector>

#include "epobvh/core/triangle.h"
#include "epobvh/metrics/rays.h"
#include "epobvh/metrics/trace.h"

namespace epobvh {

class EmbreeReference {
 public:
  // Builds an Embree scene over the triangles (robust mode, high build quality).
  explicit EmbreeReference(const std::vector<Triangle>& triangles);
  ~EmbreeReference();
  EmbreeReference(const EmbreeReference&) = delete;
  EmbreeReference& operator=(const EmbreeReference&) = delete;

  struct Result {
    // Per ray: the hit distance (rtcIntersect1) or, for ao, 0 when occluded (rtcOccluded1
    // reports no distance); +inf for a miss.
    std::vector<float> t;
    std::vector<std::uint32_t> triangle;  // rtcIntersect1's primID, UINT32_MAX for ao and misses
    double seconds = 0;                   // wall time of the traversal alone
  };
  // In parallel with the threads the caller allows (ThreadLimit), like trace().
  Result trace(const RaySet& rays) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Does a ray agree? Both miss, or both hit and (closest-hit kinds) they hit the same triangle or
// the distances agree to relative 1e-4: |t - t'| <= 1e-4 * max(t, t', s). For ao only occluded
// or not is compared. s is a floor at float resolution: 0.01 * the largest coordinate magnitude of
// the origin and the hit point, i.e. |t - t'| <= 1e-6 of the coordinates (about 17 float ulps).
// Why both (docs/traversal.md): on the same triangle the two kernels differ only in arithmetic,
// and Embree's float distance is off by up to 1e-4 relative on grazing hits of slivers where ours
// (double-precision plane equation) is exact; and for hits a few thousandths of the scene away
// from the origin the t digits that 1e-4 asks for are below float resolution in both kernels.
// `strict` is the bare test: hit or miss equal and |t - t'| <= 1e-4 * max(t, t').
struct RayAnswer {
  float t;
  std::uint32_t triangle;  // UINT32_MAX when unknown or a miss
};
bool agrees(RayKind kind, const Ray& ray, RayAnswer ours, RayAnswer embree, bool strict = false);
// The fraction of rays that agree.
double agreement(const RaySet& rays, const TraceCounts& ours, const EmbreeReference::Result& embree,
                 bool strict = false);

}  // namespace epobvh
