#pragma once
// The counting traversal kernel on our binary BVH: closest-hit and any-hit, ordered (the child
// with the nearer entry distance first), a robust slab test (Ize, "Robust BVH Ray Traversal",
// JCGT 2013: the exit distance is enlarged by 1 + 2 gamma(3) so that box rounding never culls a
// triangle the watertight test would hit) and the watertight triangle test of watertight.h.
//
// Counts per ray (docs/traversal.md): a node is visited when traversal reaches it with the ray
// segment overlapping its box; `inner` counts visited inner nodes (each one is one pair of
// child-box tests, the c_t of the SAH), `leaves` visited leaves, `tris` triangle tests.

#include <cstdint>
#include <limits>
#include <vector>

#include "epobvh/core/bvh.h"
#include "epobvh/core/cost.h"
#include "epobvh/core/triangle.h"
#include "epobvh/metrics/rays.h"

namespace epobvh {

struct RayCounts {
  std::uint32_t inner = 0, leaves = 0, tris = 0;

  // The measured cost m = c_t * inner + c_i * tris.
  double cost(const CostConstants& c) const { return c.c_t * inner + c.c_i * tris; }
  bool operator==(const RayCounts&) const = default;
};

struct Hit {
  float t = std::numeric_limits<float>::infinity();
  std::uint32_t triangle = UINT32_MAX;  // index into the scene's triangles
  bool hit() const { return triangle != UINT32_MAX; }
};

// A node waiting on the traversal stack with the distance at which the ray enters its box.
struct TraversalStackEntry {
  std::uint32_t node;
  float t;
};

// A tree prepared for tracing: its nodes, and the scene's triangles copied in reference order so
// that a leaf reads contiguous memory.
class Traverser {
 public:
  // Throws InputError when the tree refers to a triangle or node that does not exist.
  Traverser(const Bvh& bvh, const std::vector<Triangle>& triangles);

  // The nearest hit in [ray.tmin, ray.tmax].
  Hit intersect(const Ray& ray, RayCounts& counts) const;
  // Any hit in [ray.tmin, ray.tmax]; traversal stops at the first one found.
  Hit occluded(const Ray& ray, RayCounts& counts) const;

  std::uint32_t depth() const { return depth_; }

 private:
  template <bool AnyHit>
  Hit trace(const Ray& ray, RayCounts& counts) const;
  template <bool AnyHit>
  Hit trace_with_stack(const Ray& ray, RayCounts& counts, TraversalStackEntry* stack) const;

  // First, so that the tree is checked before its references are read.
  std::uint32_t depth_ = 0;  // inner nodes on the longest root-leaf path
  std::vector<BvhNode> nodes_;
  std::vector<Triangle> tris_;      // tris_[k] = triangles[bvh.refs[k]]
  std::vector<std::uint32_t> ids_;  // bvh.refs
};

}  // namespace epobvh
