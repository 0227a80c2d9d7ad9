#pragma once
// Small scenes and trees for the EPO tests, made here so that the tests do not depend on the
// builders they check, and a brute-force EPO straight from the definition.

#include <algorithm>
#include <cstdint>
#include <functional>
#include <set>
#include <vector>

#include "epobvh/core/bvh.h"
#include "epobvh/core/clip.h"
#include "epobvh/core/cost.h"
#include "epobvh/core/triangle.h"

namespace epobvh::test {

// splitmix64: the same numbers on every platform, unlike std:: distributions.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  float range(double lo, double hi) { return float(lo + (hi - lo) * uniform()); }
  Vec3f point(double lo, double hi) { return {range(lo, hi), range(lo, hi), range(lo, hi)}; }

 private:
  std::uint64_t s_;
};

// Random triangles of very different sizes in [0, 1]^3, with axis-aligned, sliver and zero-area
// ones among them.
inline std::vector<Triangle> random_scene(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Triangle> tris;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3f c = rng.point(0.0, 1.0);
    const double size = 0.3 * rng.uniform() * rng.uniform();
    Triangle t{c, c + rng.point(-size, size), c + rng.point(-size, size)};
    switch (i % 7) {
      case 1:  // in an axis plane
        t.v1.z = t.v2.z = c.z;
        break;
      case 2:  // a sliver
        t.v2 = t.v1 + Vec3f(1e-4f, -1e-4f, 2e-4f);
        break;
      case 3:  // zero area
        if (i % 3 == 0) t.v2 = t.v1;
        break;
      default:
        break;
    }
    tris.push_back(t);
  }
  return tris;
}

// An object-median tree over the centroids with leaves of at most `max_leaf` triangles.
inline Bvh median_tree(const std::vector<Triangle>& tris, std::uint32_t max_leaf) {
  Bvh bvh;
  bvh.triangle_count = std::uint32_t(tris.size());
  std::vector<std::uint32_t> ids(tris.size());
  for (std::uint32_t i = 0; i < ids.size(); ++i) ids[i] = i;
  bvh.nodes.emplace_back();
  // (node, begin, end) in ids; children are allocated in pairs.
  std::function<void(std::uint32_t, std::size_t, std::size_t)> make =
      [&](std::uint32_t node, std::size_t b, std::size_t e) {
        Boxf box, centroids;
        for (std::size_t i = b; i < e; ++i) {
          box.extend(tris[ids[i]].bounds());
          centroids.extend(tris[ids[i]].centroid());
        }
        bvh.nodes[node].bounds = box;
        if (e - b <= max_leaf) {
          bvh.nodes[node].index = std::uint32_t(bvh.refs.size());
          bvh.nodes[node].count = std::uint32_t(e - b);
          bvh.refs.insert(bvh.refs.end(), ids.begin() + b, ids.begin() + e);
          return;
        }
        const int axis = centroids.largest_axis();
        const std::size_t mid = (b + e) / 2;
        std::nth_element(ids.begin() + b, ids.begin() + mid, ids.begin() + e,
                         [&](std::uint32_t x, std::uint32_t y) {
                           const float cx = tris[x].centroid()[axis], cy = tris[y].centroid()[axis];
                           return cx != cy ? cx < cy : x < y;
                         });
        const std::uint32_t left = std::uint32_t(bvh.nodes.size());
        bvh.nodes.resize(bvh.nodes.size() + 2);
        bvh.nodes[node].index = left;
        bvh.nodes[node].count = 0;
        make(left, b, mid);
        make(left + 1, mid, e);
      };
  make(0, 0, tris.size());
  return bvh;
}

// EPO by the definition: every (node, triangle) pair, Q(n) gathered as a set per node.
inline double brute_force_epo(const Bvh& bvh, const std::vector<Triangle>& tris,
                              const CostConstants& cost) {
  std::function<void(std::uint32_t, std::set<std::uint32_t>&)> gather =
      [&](std::uint32_t n, std::set<std::uint32_t>& q) {
        const BvhNode& node = bvh.nodes[n];
        if (node.is_leaf()) {
          for (std::uint32_t k = 0; k < node.count; ++k) q.insert(bvh.refs[node.index + k]);
          return;
        }
        gather(node.left(), q);
        gather(node.right(), q);
      };
  double area = 0, sum = 0;
  for (const Triangle& t : tris) area += t.area();
  for (std::uint32_t n = 0; n < bvh.nodes.size(); ++n) {
    std::set<std::uint32_t> q;
    gather(n, q);
    const BvhNode& node = bvh.nodes[n];
    const double c_n = node.is_leaf() ? cost.c_i * node.count : cost.c_t;
    for (std::uint32_t t = 0; t < tris.size(); ++t)
      if (!q.count(t) && tris[t].area() > 0) sum += c_n * clipped_area(tris[t], Boxd(node.bounds));
  }
  return sum / area;
}

}  // namespace epobvh::test
