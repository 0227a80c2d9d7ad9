#pragma once
// The renderer's own ray queries over epobvh's binary tree (epobvh/core/bvh.h): nodes in
// depth-first order, an inner node's children at nodes[index] and nodes[index + 1], a leaf's
// triangles at refs[index .. index + count). Nothing here calls epobvh's own traversal.

#include <epobvh/core/bvh.h>
#include <epobvh/core/triangle.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

namespace renderer {

using epobvh::Vec3f;

struct Ray {
  Vec3f org, dir;
  float tmax = std::numeric_limits<float>::infinity();
};

struct Hit {
  float t = std::numeric_limits<float>::infinity();
  std::uint32_t triangle = UINT32_MAX;  // UINT32_MAX: no hit
  bool found() const { return triangle != UINT32_MAX; }
};

// The per-ray constants of the slab test.
struct RayBox {
  Vec3f org, inv_dir;
  explicit RayBox(const Ray& r)
      : org(r.org), inv_dir(1.0f / r.dir.x, 1.0f / r.dir.y, 1.0f / r.dir.z) {}
};

// The entry distance of the ray into `box` when it enters before `tmax`, else +inf.
inline float enter(const RayBox& r, const epobvh::Boxf& box, float tmax) {
  float lo = 0, hi = tmax;
  for (int a = 0; a < 3; ++a) {
    float t0 = (box.lo[a] - r.org[a]) * r.inv_dir[a];
    float t1 = (box.hi[a] - r.org[a]) * r.inv_dir[a];
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
  }
  return lo <= hi ? lo : std::numeric_limits<float>::infinity();
}

// Möller-Trumbore: the distance along the ray to the triangle, or +inf.
inline float intersect(const Ray& r, const epobvh::Triangle& tri) {
  const Vec3f e1 = tri.v1 - tri.v0, e2 = tri.v2 - tri.v0;
  const Vec3f p = epobvh::cross(r.dir, e2);
  const float det = epobvh::dot(e1, p);
  const float inf = std::numeric_limits<float>::infinity();
  if (det == 0) return inf;
  const float inv = 1.0f / det;
  const Vec3f s = r.org - tri.v0;
  const float u = epobvh::dot(s, p) * inv;
  if (u < 0 || u > 1) return inf;
  const Vec3f q = epobvh::cross(s, e1);
  const float v = epobvh::dot(r.dir, q) * inv;
  if (v < 0 || u + v > 1) return inf;
  const float t = epobvh::dot(e2, q) * inv;
  return t > 0 && t < r.tmax ? t : inf;
}

class Scene {
 public:
  // The walk's stack holds at most one node per level.
  static constexpr std::size_t kMaxDepth = 256;

  Scene(const epobvh::Bvh& bvh, const std::vector<epobvh::Triangle>& triangles)
      : bvh_(bvh), triangles_(triangles) {
    const auto d = epobvh::depths(bvh);
    if (*std::max_element(d.begin(), d.end()) >= kMaxDepth)
      throw std::runtime_error("the tree is deeper than the renderer's stack");
  }

  // The nearest triangle: the nearer child is visited first, and a subtree the ray enters beyond
  // the best hit so far is skipped.
  Hit closest_hit(const Ray& ray) const {
    Hit best;
    walk(
        ray,
        [&](std::uint32_t tri, float t) {
          if (t < best.t) best = {t, tri};
          return false;
        },
        best.t);
    return best;
  }

  const epobvh::Triangle& triangle(std::uint32_t i) const { return triangles_[i]; }

  // Whether any triangle is hit before ray.tmax: the walk stops at the first.
  bool any_hit(const Ray& ray) const {
    float tmax = ray.tmax;
    bool hit = false;
    walk(
        ray, [&](std::uint32_t, float) { return hit = true; }, tmax);
    return hit;
  }

 private:
  struct Pending {
    std::uint32_t node;
    float t_enter;  // where the ray enters its box
  };

  // Calls on_hit(triangle, t) for hits before `tmax` (which on_hit may lower through the
  // reference); on_hit returns true to stop.
  template <typename OnHit>
  void walk(const Ray& ray, OnHit on_hit, const float& tmax) const {
    const RayBox rb(ray);
    Pending stack[kMaxDepth];
    int top = 0;
    if (enter(rb, bvh_.root().bounds, tmax) == std::numeric_limits<float>::infinity()) return;
    std::uint32_t node = 0;
    for (;;) {
      const epobvh::BvhNode& n = bvh_.nodes[node];
      if (n.is_leaf()) {
        if (test_leaf(ray, n, on_hit, tmax)) return;
      } else if (push_children(rb, n, tmax, node, stack, top)) {
        continue;
      }
      // A subtree pushed before the best hit came closer may now lie beyond it.
      do {
        if (top == 0) return;
        node = stack[--top].node;
      } while (stack[top].t_enter > tmax);
    }
  }

  template <typename OnHit>
  bool test_leaf(Ray ray, const epobvh::BvhNode& leaf, OnHit& on_hit, const float& tmax) const {
    for (std::uint32_t i = leaf.index; i < leaf.index + leaf.count; ++i) {
      ray.tmax = tmax;
      const float t = intersect(ray, triangles_[bvh_.refs[i]]);
      if (t < tmax && on_hit(bvh_.refs[i], t)) return true;
    }
    return false;
  }

  // Sets `node` to the nearer child the ray enters and pushes the farther; false when it enters
  // neither.
  bool push_children(const RayBox& rb, const epobvh::BvhNode& n, float tmax, std::uint32_t& node,
                     Pending* stack, int& top) const {
    const float inf = std::numeric_limits<float>::infinity();
    float tl = enter(rb, bvh_.nodes[n.left()].bounds, tmax);
    float tr = enter(rb, bvh_.nodes[n.right()].bounds, tmax);
    std::uint32_t near = n.left(), far = n.right();
    if (tr < tl) std::swap(tl, tr), std::swap(near, far);
    if (tl == inf) return false;
    if (tr != inf) stack[top++] = {far, tr};
    node = near;
    return true;
  }

  const epobvh::Bvh& bvh_;
  const std::vector<epobvh::Triangle>& triangles_;
};

}  // namespace renderer
