#pragma once
// The timing kernel: the counting kernel's traversal (traversal.h) without its counters, over a
// layout made for speed. Aila et al. fitted their predictor to measured trace time, and counts
// weigh a box test and a triangle test by fixed constants; this kernel measures what they cost.
//
// Each inner node holds both children's boxes (one 64-byte line per visit instead of two nodes),
// and both boxes are tested at once with SSE. The kernel visits the same nodes in the same order
// and computes the same floats as the counting kernel, so its hits are the counting kernel's bit
// for bit (a test checks this); only the time differs.

#include <cstdint>
#include <vector>

#include "epobvh/core/bvh.h"
#include "epobvh/core/triangle.h"
#include "epobvh/metrics/rays.h"
#include "epobvh/metrics/traversal.h"

namespace epobvh {

class FastTraverser {
 public:
  // Throws InputError when the tree refers to a triangle or node that does not exist.
  FastTraverser(const Bvh& bvh, const std::vector<Triangle>& triangles);

  // The nearest hit in [ray.tmin, ray.tmax].
  Hit intersect(const Ray& ray) const;
  // Any hit in [ray.tmin, ray.tmax]; traversal stops at the first one found.
  Hit occluded(const Ray& ray) const;

  // A child of an inner node, or the root: an inner node of nodes_ (count == 0) or a leaf's
  // triangles tris_[index .. index + count).
  // No member initialisers: the traversal stack of these must cost nothing to create.
  struct Child {
    std::uint32_t index, count;
  };

 private:
  // box[axis] = {lo of child 0, lo of child 1, hi of child 0, hi of child 1}: the layout one
  // SSE register per axis tests both children with.
  struct alignas(64) Node {
    float box[3][4];
    Child child[2];
  };
  struct StackEntry {
    Child child;
    float t;
  };

  Child convert(const Bvh& bvh, std::uint32_t node);
  template <bool AnyHit>
  Hit trace(const Ray& ray) const;
  template <bool AnyHit>
  Hit trace_with_stack(const Ray& ray, StackEntry* stack) const;

  // First, so that the tree is checked before anything else is read.
  std::uint32_t depth_ = 0;  // inner nodes on the longest root-leaf path
  std::vector<Node> nodes_;
  Boxf root_bounds_;
  Child root_{0, 0};
  std::vector<Triangle> tris_;      // tris_[k] = triangles[bvh.refs[k]]
  std::vector<std::uint32_t> ids_;  // bvh.refs
};

}  // namespace epobvh
