#pragma once
// What the top-down builders sort and split: a reference is a triangle index and the box of the
// part of that triangle it stands for. Object splits keep one reference per triangle with the
// triangle's own box; spatial splits (SBVH, pre-splitting) will add references to clipped pieces,
// so the builders never assume that the references are a permutation of the triangles.

#include <cstdint>
#include <span>
#include <vector>

#include "epobvh/core/triangle.h"

namespace epobvh {

struct Reference {
  Boxf bounds;
  std::uint32_t tri = 0;

  // The split axis orders references by their box centre (Embree's and pbrt's choice): it is
  // defined for clipped pieces too, where a triangle centroid would not be.
  Vec3f center() const { return (bounds.lo + bounds.hi) * 0.5f; }
};

// One reference per triangle, with the triangle's box (computed in parallel).
std::vector<Reference> make_references(const std::vector<Triangle>& triangles);

// The union of the references' boxes: the root's box.
Boxf bounds_of(std::span<const Reference> refs);

}  // namespace epobvh
