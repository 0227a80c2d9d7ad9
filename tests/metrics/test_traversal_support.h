#pragma once
// Small scenes and a tiny object-median tree for the traversal tests, written here so that the
// tests do not depend on the builders under test elsewhere.

#include <algorithm>
#include <cstdint>
#include <functional>
#include <numeric>
#include <vector>

#include "epobvh/core/bvh.h"
#include "epobvh/core/triangle.h"

namespace epobvh::test {

// A tiny deterministic generator (splitmix64), independent of the library's.
struct TestRng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  float uniform(float lo = 0, float hi = 1) {
    return lo + (hi - lo) * float(double(next() >> 40) * 0x1p-24);
  }
  Vec3f point(float lo, float hi) { return {uniform(lo, hi), uniform(lo, hi), uniform(lo, hi)}; }
};

// The closed axis-aligned box [lo, hi] as 12 triangles.
inline std::vector<Triangle> closed_box(Vec3f lo, Vec3f hi) {
  const Vec3f c[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {lo.x, hi.y, lo.z},
                      {hi.x, hi.y, lo.z}, {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z},
                      {lo.x, hi.y, hi.z}, {hi.x, hi.y, hi.z}};
  const int quads[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  std::vector<Triangle> t;
  for (const auto& q : quads) {
    t.push_back({c[q[0]], c[q[1]], c[q[2]]});
    t.push_back({c[q[0]], c[q[2]], c[q[3]]});
  }
  return t;
}

// Random small triangles inside a closed box: a soup with overlap, enclosed so that every
// surface ray hits something.
inline std::vector<Triangle> soup_in_box(int n, std::uint64_t seed) {
  TestRng rng{seed};
  std::vector<Triangle> t = closed_box({-1, -1, -1}, {1, 1, 1});
  for (int i = 0; i < n; ++i) {
    const Vec3f c = rng.point(-0.9f, 0.9f);
    const float s = rng.uniform(0.02f, 0.3f);
    t.push_back({c + rng.point(-s, s), c + rng.point(-s, s), c + rng.point(-s, s)});
  }
  return t;
}

// Object median split on the longest centroid axis, leaves of at most `max_leaf` triangles; the
// two children of a node are allocated together, as the layout requires.
inline Bvh median_tree(const std::vector<Triangle>& tris, std::uint32_t max_leaf = 4) {
  Bvh bvh;
  bvh.triangle_count = std::uint32_t(tris.size());
  bvh.refs.resize(tris.size());
  std::iota(bvh.refs.begin(), bvh.refs.end(), 0u);
  bvh.nodes.emplace_back();
  std::function<void(std::uint32_t, std::uint32_t, std::uint32_t)> build =
      [&](std::uint32_t node, std::uint32_t b, std::uint32_t e) {
        Boxf box, cbox;
        for (std::uint32_t i = b; i < e; ++i) {
          box.extend(tris[bvh.refs[i]].bounds());
          cbox.extend(tris[bvh.refs[i]].centroid());
        }
        bvh.nodes[node].bounds = box;
        if (e - b <= max_leaf) {
          bvh.nodes[node].index = b;
          bvh.nodes[node].count = e - b;
          return;
        }
        const int axis = cbox.largest_axis();
        const std::uint32_t mid = (b + e) / 2;
        std::nth_element(bvh.refs.begin() + b, bvh.refs.begin() + mid, bvh.refs.begin() + e,
                         [&](std::uint32_t x, std::uint32_t y) {
                           return tris[x].centroid()[axis] < tris[y].centroid()[axis];
                         });
        const std::uint32_t left = std::uint32_t(bvh.nodes.size());
        bvh.nodes.emplace_back();
        bvh.nodes.emplace_back();
        bvh.nodes[node].index = left;
        bvh.nodes[node].count = 0;
        build(left, b, mid);
        build(left + 1, mid, e);
      };
  build(0, 0, std::uint32_t(tris.size()));
  return bvh;
}

}  // namespace epobvh::test
