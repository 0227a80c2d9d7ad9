#pragma once
// A three-triangle scene and a tree over it built by hand, for the tests of the tree layout, the
// file format and the validator:
//
//   node 0  inner  [0,3]x[0,3]x[0,1]   children 1, 2
//   node 1  leaf   [0,1]x[0,1]x[0,0]   refs[0] = triangle 0
//   node 2  inner  [2,3]x[0,3]x[0,1]   children 3, 4
//   node 3  leaf   [2,3]x[0,1]x[0,1]   refs[1] = triangle 1
//   node 4  leaf   [2,3]x[2,3]x[0,1]   refs[2] = triangle 2

#include <numeric>
#include <vector>

#include "epobvh/core/bvh.h"
#include "epobvh/core/triangle.h"

namespace epobvh::test {

inline std::vector<Triangle> hand_scene() {
  return {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
          {{2, 0, 0}, {3, 0, 0}, {2, 1, 1}},
          {{2, 2, 0}, {3, 2, 0}, {3, 3, 1}}};
}

inline BvhNode inner(Vec3f lo, Vec3f hi, std::uint32_t first_child) {
  return {Boxf(lo, hi), first_child, 0};
}
inline BvhNode leaf(Vec3f lo, Vec3f hi, std::uint32_t first_ref, std::uint32_t count) {
  return {Boxf(lo, hi), first_ref, count};
}

inline Bvh hand_tree() {
  Bvh b;
  b.nodes = {inner({0, 0, 0}, {3, 3, 1}, 1), leaf({0, 0, 0}, {1, 1, 0}, 0, 1),
             inner({2, 0, 0}, {3, 3, 1}, 3), leaf({2, 0, 0}, {3, 1, 1}, 1, 1),
             leaf({2, 2, 0}, {3, 3, 1}, 2, 1)};
  b.refs = {0, 1, 2};
  b.triangle_count = 3;
  return b;
}

// A valid tree over any triangles: index ranges halved, leaves of at most two, exact boxes.
inline Bvh index_tree(const std::vector<Triangle>& tris) {
  Bvh b;
  b.triangle_count = std::uint32_t(tris.size());
  b.refs.resize(tris.size());
  std::iota(b.refs.begin(), b.refs.end(), 0u);
  b.nodes.resize(1);
  auto build = [&](auto& self, std::uint32_t node, std::uint32_t lo, std::uint32_t hi) -> void {
    Boxf box;
    for (std::uint32_t i = lo; i < hi; ++i) box.extend(tris[i].bounds());
    b.nodes[node].bounds = box;
    if (hi - lo <= 2) {
      b.nodes[node].index = lo;
      b.nodes[node].count = hi - lo;
      return;
    }
    const auto c = std::uint32_t(b.nodes.size());
    b.nodes.resize(c + 2);
    b.nodes[node].index = c;
    self(self, c, lo, (lo + hi) / 2);
    self(self, c + 1, (lo + hi) / 2, hi);
  };
  build(build, 0, 0, b.triangle_count);
  return b;
}

}  // namespace epobvh::test
