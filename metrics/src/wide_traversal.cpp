#include "epobvh/metrics/wide_traversal.h"

#include <fmt/format.h>

#include "epobvh/core/error.h"
#include "epobvh/metrics/watertight.h"
#include "kernel_setup.h"
#include "slab.h"
#include "traversal_stack.h"

namespace epobvh {

WideTraverser::WideTraverser(const WideBvh& wide, const std::vector<Triangle>& triangles)
    : wide_(wide) {
  if (const std::optional<WideFault> f = wide_fault(wide))
    throw InputError(fmt::format("cannot trace the wide tree: node {}: {}", f->node, f->why));
  // Children after their parent: one forward pass gives every node its depth.
  std::vector<std::uint32_t> depth(wide.nodes.size(), 1);
  for (std::uint32_t i = 0; i < wide.nodes.size(); ++i) {
    const WideNode& n = wide.nodes[i];
    depth_ = std::max(depth_, depth[i]);
    for (std::uint32_t s = 0; s < n.slots(); ++s)
      if (!n.leaf(s)) depth[n.child[s]] = depth[i] + 1;
  }
  tris_ = detail::triangles_in_reference_order(wide.refs, triangles);
}

Hit WideTraverser::intersect(const Ray& ray, RayCounts& counts) const {
  return trace<false>(ray, counts);
}
Hit WideTraverser::occluded(const Ray& ray, RayCounts& counts) const {
  return trace<true>(ray, counts);
}

template <bool AnyHit>
Hit WideTraverser::trace(const Ray& ray, RayCounts& counts) const {
  // Each visited inner node leaves at most W - 1 children on the stack above those of its
  // ancestors: depth * (W - 1) + 1 entries suffice.
  const std::size_t need = std::size_t(depth_) * (wide_.width - 1) + 1;
  return detail::with_stack<Entry, 256>(
      need, [&](Entry* stack) { return trace_with_stack<AnyHit>(ray, counts, stack); });
}

template <bool AnyHit>
Hit WideTraverser::trace_with_stack(const Ray& ray, RayCounts& counts, Entry* stack) const {
  constexpr float kMiss = std::numeric_limits<float>::infinity();
  const detail::SlabRay slab(ray);
  const WatertightRay wt(ray);
  Hit hit;
  float tmax = ray.tmax;
  const float tmin = ray.tmin;
  const float t_root = slab.enter(wide_.bounds, tmin, tmax);
  if (t_root == kMiss) return hit;
  std::uint32_t sp = 0;
  stack[sp++] = {0, 0, t_root};
  while (sp > 0) {
    const Entry e = stack[--sp];
    if (e.t > tmax) continue;
    if (e.count > 0) {
      ++counts.leaves;
      for (std::uint32_t k = e.child, end = e.child + e.count; k < end; ++k) {
        ++counts.tris;
        const float t = watertight_hit(wt, tris_[k], tmin, tmax);
        if (t == kMiss) continue;
        hit = {t, wide_.refs[k]};
        if constexpr (AnyHit) return hit;
        tmax = t;
      }
      continue;
    }
    ++counts.inner;
    const WideNode& n = wide_.nodes[e.child];
    // The children entered, sorted by entry distance, farthest first so that the nearest is
    // popped next; an equal distance goes below, so that equals are popped in slot order.
    Entry* base = stack + sp;
    std::uint32_t m = 0;
    for (std::uint32_t s = 0; s < kMaxWidth && n.used(s); ++s) {
      const float t = slab.enter(n, s, tmin, tmax);
      if (t == kMiss) continue;
      std::uint32_t j = m++;
      while (j > 0 && base[j - 1].t <= t) base[j] = base[j - 1], --j;
      base[j] = {n.child[s], n.count[s], t};
    }
    sp += m;
  }
  return hit;
}

}  // namespace epobvh
