#include "epobvh/metrics/fast_traversal.h"

#include <limits>

#include "epobvh/metrics/watertight.h"
#include "kernel_setup.h"
#include "slab.h"
#include "traversal_stack.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace epobvh {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

#if defined(__SSE2__)
// The slab test of both children at once, one register per axis holding {lo0, lo1, hi0, hi1}.
// Written by hand because it is the innermost loop. It repeats SlabRay::enter's operations in
// its order: the same products, and _mm_max_ps(a, b) = a > b ? a : b, the scalar test's NaN rule.
struct PairSlab {
  __m128 org[3], inv[3], neg[3];  // neg: all ones where the direction is negative

  explicit PairSlab(const detail::SlabRay& s) {
    for (int k = 0; k < 3; ++k) {
      org[k] = _mm_set1_ps((&s.org.x)[k]);
      inv[k] = _mm_set1_ps((&s.inv.x)[k]);
      neg[k] = _mm_castsi128_ps(_mm_set1_epi32(s.near[k] == k ? 0 : -1));
    }
  }

  static __m128 select(__m128 mask, __m128 a, __m128 b) {
    return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b));
  }

  // Bit c set when the segment overlaps child c's box; t[c] its entry distance.
  int enter(const float (&box)[3][4], float tmin, float tmax, float (&t)[2]) const {
    __m128 tn = _mm_set1_ps(tmin), tf = _mm_set1_ps(tmax);
    const __m128 exit = _mm_set1_ps(detail::kExitScale);
    for (int k = 0; k < 3; ++k) {
      const __m128 d = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(box[k]), org[k]), inv[k]);
      const __m128 swapped = _mm_shuffle_ps(d, d, _MM_SHUFFLE(1, 0, 3, 2));
      const __m128 t0 = select(neg[k], swapped, d);
      const __m128 t1 = _mm_mul_ps(select(neg[k], d, swapped), exit);
      tn = _mm_max_ps(t0, tn);
      tf = _mm_min_ps(t1, tf);
    }
    _mm_storel_pi(reinterpret_cast<__m64*>(t), tn);
    return _mm_movemask_ps(_mm_cmple_ps(tn, tf)) & 3;
  }
};
#else
// Without SSE2: the scalar test on each child.
struct PairSlab {
  const detail::SlabRay& s;
  explicit PairSlab(const detail::SlabRay& slab) : s(slab) {}
  int enter(const float (&box)[3][4], float tmin, float tmax, float (&t)[2]) const {
    int mask = 0;
    for (int c = 0; c < 2; ++c) {
      const Boxf b{{box[0][c], box[1][c], box[2][c]},
                   {box[0][c + 2], box[1][c + 2], box[2][c + 2]}};
      t[c] = s.enter(b, tmin, tmax);
      if (t[c] != kInf) mask |= 1 << c;
    }
    return mask;
  }
};
#endif

}  // namespace

FastTraverser::FastTraverser(const Bvh& bvh, const std::vector<Triangle>& triangles)
    : depth_(detail::leaf_depth(bvh)),
      tris_(detail::triangles_in_reference_order(bvh.refs, triangles)),
      ids_(bvh.refs) {
  // Inner node i of the binary tree becomes nodes_[rank[i]]; the order does not matter to the
  // traversal, which follows the same children in the same order either way.
  std::vector<std::uint32_t> rank(bvh.nodes.size(), 0);
  std::uint32_t inner = 0;
  for (std::size_t i = 0; i < bvh.nodes.size(); ++i)
    if (!bvh.nodes[i].is_leaf()) rank[i] = inner++;
  const auto child = [&](std::uint32_t i) {
    const BvhNode& n = bvh.nodes[i];
    return n.is_leaf() ? Child{n.index, n.count} : Child{rank[i], 0};
  };
  nodes_.resize(inner);
  for (std::size_t i = 0; i < bvh.nodes.size(); ++i) {
    const BvhNode& n = bvh.nodes[i];
    if (n.is_leaf()) continue;
    Node& f = nodes_[rank[i]];
    for (int c = 0; c < 2; ++c) {
      const Boxf& b = bvh.nodes[n.index + c].bounds;
      for (int k = 0; k < 3; ++k) {
        f.box[k][c] = (&b.lo.x)[k];
        f.box[k][c + 2] = (&b.hi.x)[k];
      }
      f.child[c] = child(n.index + c);
    }
  }
  root_bounds_ = bvh.nodes[0].bounds;
  root_ = child(0);
}

Hit FastTraverser::intersect(const Ray& ray) const { return trace<false>(ray); }
Hit FastTraverser::occluded(const Ray& ray) const { return trace<true>(ray); }

template <bool AnyHit>
Hit FastTraverser::trace(const Ray& ray) const {
  // One entry per level at most is pushed.
  return detail::with_stack<StackEntry, 64>(
      depth_ + 1, [&](StackEntry* stack) { return trace_with_stack<AnyHit>(ray, stack); });
}

template <bool AnyHit>
Hit FastTraverser::trace_with_stack(const Ray& ray, StackEntry* stack) const {
  const detail::SlabRay slab(ray);
  const PairSlab pair(slab);
  const WatertightRay wt(ray);
  Hit hit;
  float tmax = ray.tmax;
  const float tmin = ray.tmin;
  if (slab.enter(root_bounds_, tmin, tmax) == kInf) return hit;
  std::uint32_t sp = 0;
  Child c = root_;
  for (;;) {
    if (c.count == 0) {
      const Node& n = nodes_[c.index];
      float t[2];
      const int mask = pair.enter(n.box, tmin, tmax, t);
      if (mask == 3) {
        const int first = t[0] <= t[1] ? 0 : 1;
        stack[sp++] = {n.child[1 - first], t[1 - first]};
        c = n.child[first];
        continue;
      }
      if (mask != 0) {
        c = n.child[mask - 1];
        continue;
      }
    } else {
      for (std::uint32_t k = c.index, e = c.index + c.count; k < e; ++k) {
        const float t = watertight_hit(wt, tris_[k], tmin, tmax);
        if (t == kInf) continue;
        hit = {t, ids_[k]};
        if constexpr (AnyHit) return hit;
        tmax = t;
      }
    }
    for (;;) {
      if (sp == 0) return hit;
      const StackEntry& e = stack[--sp];
      if (e.t <= tmax) {
        c = e.child;
        break;
      }
    }
  }
}

}  // namespace epobvh
