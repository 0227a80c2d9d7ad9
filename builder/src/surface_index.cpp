#include "epobvh/builder/surface_index.h"

#include <vector>

#include "epobvh/builder/sah_builders.h"
#include "epobvh/core/clip.h"

namespace epobvh {

namespace {

bool inside(const Boxd& inner, const Boxd& outer) {
  return inner.lo.x >= outer.lo.x && inner.lo.y >= outer.lo.y && inner.lo.z >= outer.lo.z &&
         inner.hi.x <= outer.hi.x && inner.hi.y <= outer.hi.y && inner.hi.z <= outer.hi.z;
}

}  // namespace

SurfaceIndex::SurfaceIndex(const std::vector<Triangle>& triangles)
    : triangles_(triangles), tree_(build_binned_sah(triangles, BuildOptions{})) {
  tri_area_.resize(triangles.size());
  tri_box_.resize(triangles.size());
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    tri_area_[i] = triangles[i].area();
    tri_box_[i] = Boxd(triangles[i].bounds());
  }
  // Children follow their parents in the layout, so a backward pass sums bottom-up.
  node_area_.assign(tree_.nodes.size(), 0.0);
  for (std::size_t n = tree_.nodes.size(); n-- > 0;) {
    const BvhNode& node = tree_.nodes[n];
    if (node.is_leaf())
      for (std::uint32_t i = 0; i < node.count; ++i)
        node_area_[n] += tri_area_[tree_.refs[node.index + i]];
    else
      node_area_[n] = node_area_[node.left()] + node_area_[node.right()];
  }
}

double SurfaceIndex::area_in(const Boxf& box) const {
  const Boxd b(box);
  double sum = 0;
  std::vector<std::uint32_t> stack = {0};
  while (!stack.empty()) {
    const BvhNode& node = tree_.nodes[stack.back()];
    stack.pop_back();
    const Boxd nb(node.bounds);
    if (!b.overlaps(nb)) continue;
    if (inside(nb, b)) {
      sum += node_area_[&node - tree_.nodes.data()];
      continue;
    }
    if (!node.is_leaf()) {
      stack.push_back(node.left());
      stack.push_back(node.right());
      continue;
    }
    for (std::uint32_t i = 0; i < node.count; ++i) {
      const std::uint32_t t = tree_.refs[node.index + i];
      if (inside(tri_box_[t], b))
        sum += tri_area_[t];
      else if (b.overlaps(tri_box_[t]))
        sum += clipped_area(triangles_[t], b);
    }
  }
  return sum;
}

}  // namespace epobvh
