#pragma once
// Area(S ∩ B) for any box B, exactly: the total triangle area inside a box, the first term of a
// node's EPO area Area((S_P \ Q(n)) ∩ B_n). An object-split SAH tree over all triangles, built
// once, whose nodes store the total area of their triangles: a node inside B adds its total, a
// triangle that sticks out of B is clipped (clip.h), a node apart from B adds nothing.

#include <cstdint>
#include <vector>

#include "epobvh/core/bvh.h"
#include "epobvh/core/triangle.h"

namespace epobvh {

class SurfaceIndex {
 public:
  explicit SurfaceIndex(const std::vector<Triangle>& triangles);

  // Area(S ∩ B) of the closed box B.
  double area_in(const Boxf& b) const;
  // A_P: the total area.
  double total() const { return node_area_.front(); }
  double triangle_area(std::uint32_t t) const { return tri_area_[t]; }

 private:
  const std::vector<Triangle>& triangles_;
  Bvh tree_;
  std::vector<double> node_area_;  // by node of tree_
  std::vector<double> tri_area_;   // by triangle
  std::vector<Boxd> tri_box_;      // by triangle
};

}  // namespace epobvh
