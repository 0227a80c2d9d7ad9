#include "epobvh/metrics/traversal.h"

#include "epobvh/metrics/watertight.h"
#include "kernel_setup.h"
#include "slab.h"
#include "traversal_stack.h"

namespace epobvh {

Traverser::Traverser(const Bvh& bvh, const std::vector<Triangle>& triangles)
    : depth_(detail::leaf_depth(bvh)),
      nodes_(bvh.nodes),
      tris_(detail::triangles_in_reference_order(bvh.refs, triangles)),
      ids_(bvh.refs) {}

Hit Traverser::intersect(const Ray& ray, RayCounts& counts) const {
  return trace<false>(ray, counts);
}
Hit Traverser::occluded(const Ray& ray, RayCounts& counts) const {
  return trace<true>(ray, counts);
}

template <bool AnyHit>
Hit Traverser::trace(const Ray& ray, RayCounts& counts) const {
  // One entry per level at most is pushed.
  return detail::with_stack<TraversalStackEntry, 64>(depth_ + 1, [&](TraversalStackEntry* stack) {
    return trace_with_stack<AnyHit>(ray, counts, stack);
  });
}

template <bool AnyHit>
Hit Traverser::trace_with_stack(const Ray& ray, RayCounts& counts,
                                TraversalStackEntry* stack) const {
  const detail::SlabRay slab(ray);
  const WatertightRay wt(ray);
  Hit hit;
  float tmax = ray.tmax;
  const float tmin = ray.tmin;
  if (slab.enter(nodes_[0].bounds, tmin, tmax) == std::numeric_limits<float>::infinity())
    return hit;
  std::uint32_t sp = 0, node = 0;
  for (;;) {
    const BvhNode& n = nodes_[node];
    if (!n.is_leaf()) {
      ++counts.inner;
      const float tl = slab.enter(nodes_[n.left()].bounds, tmin, tmax);
      const float tr = slab.enter(nodes_[n.right()].bounds, tmin, tmax);
      const bool hl = tl != std::numeric_limits<float>::infinity();
      const bool hr = tr != std::numeric_limits<float>::infinity();
      if (hl && hr) {
        const bool left_first = tl <= tr;
        stack[sp++] = {left_first ? n.right() : n.left(), left_first ? tr : tl};
        node = left_first ? n.left() : n.right();
        continue;
      }
      if (hl || hr) {
        node = hl ? n.left() : n.right();
        continue;
      }
    } else {
      ++counts.leaves;
      for (std::uint32_t k = n.index, e = n.index + n.count; k < e; ++k) {
        ++counts.tris;
        const float t = watertight_hit(wt, tris_[k], tmin, tmax);
        if (t == std::numeric_limits<float>::infinity()) continue;
        hit = {t, ids_[k]};
        if constexpr (AnyHit) return hit;
        tmax = t;
      }
    }
    // Pop the next node the ray still reaches before the current hit.
    for (;;) {
      if (sp == 0) return hit;
      const TraversalStackEntry& e = stack[--sp];
      if (e.t <= tmax) {
        node = e.node;
        break;
      }
    }
  }
}

}  // namespace epobvh
