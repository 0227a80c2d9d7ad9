#pragma once
// The counting traversal kernel on a wide tree (core/wide_bvh.h), with the binary kernel's
// slab and triangle tests (traversal.h): all used slots of a node are tested, the children the
// ray enters are visited nearest entry distance first (ties in slot order).
//
// Counts per ray (docs/traversal.md): `inner` counts visited wide inner nodes, each one test of
// all its children's boxes (the c_t of the wide SAH); `leaves` the leaves visited, `tris` the
// triangle tests. A leaf, or an inner node, is visited when it is taken from the stack with an
// entry distance no farther than the current hit.

#include <vector>

#include "epobvh/core/triangle.h"
#include "epobvh/core/wide_bvh.h"
#include "epobvh/metrics/rays.h"
#include "epobvh/metrics/traversal.h"

namespace epobvh {

class WideTraverser {
 public:
  // Throws InputError when the tree is not a proper wide tree or refers to a triangle that does
  // not exist.
  WideTraverser(const WideBvh& wide, const std::vector<Triangle>& triangles);

  Hit intersect(const Ray& ray, RayCounts& counts) const;
  Hit occluded(const Ray& ray, RayCounts& counts) const;

  std::uint32_t depth() const { return depth_; }

  // A child waiting on the stack: a node (count 0) or a leaf's references, and its entry distance.
  struct Entry {
    std::uint32_t child, count;
    float t;
  };

 private:
  template <bool AnyHit>
  Hit trace(const Ray& ray, RayCounts& counts) const;
  template <bool AnyHit>
  Hit trace_with_stack(const Ray& ray, RayCounts& counts, Entry* stack) const;

  WideBvh wide_;
  std::vector<Triangle> tris_;  // tris_[k] = triangles[wide.refs[k]]
  std::uint32_t depth_ = 0;     // wide inner nodes on the longest root-leaf path
};

}  // namespace epobvh
