#include "epobvh/metrics/traversal.h"

#include <fmt/format.h>

#include "epobvh/core/error.h"
#include "epobvh/core/walk.h"
#include "epobvh/metrics/watertight.h"
#include "slab.h"
#include "traversal_stack.h"

namespace epobvh {

Traverser::Traverser(const Bvh& bvh, const std::vector<Triangle>& triangles)
    : nodes_(bvh.nodes), ids_(bvh.refs) {
  if (nodes_.empty()) throw InputError("cannot trace an empty tree");
  // The deepest leaf sizes the traversal stack.
  walk_proper_tree(bvh, "cannot trace the tree", [&](const WalkNode& w) {
    if (nodes_[w.index].is_leaf()) depth_ = std::max(depth_, w.depth);
  });
  tris_.reserve(ids_.size());
  for (std::uint32_t id : ids_) {
    if (id >= triangles.size())
      throw InputError(
          fmt::format("tree refers to triangle {} of a scene of {}", id, triangles.size()));
    tris_.push_back(triangles[id]);
  }
}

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
