#pragma once
// The exact SAH and EPO of a tree inside the builder, which may not use the metrics library: what
// the reinsertion optimiser compares its input and its output by.

#include <vector>

#include "epobvh/builder/reinsertion.h"
#include "epobvh/builder/surface_index.h"

namespace epobvh {

// Whether a triangle lies whole in a box.
inline bool holds(const Boxf& box, const Triangle& t) { return box.contains(t.bounds()); }

// Unnormalised SAH term of one node: c_t A(n), or c_i |n| A(n).
double sah_term(const BvhNode& node, const CostConstants& cost);

// Area(S ∩ B_n) of every node, in parallel.
std::vector<double> areas_in_boxes(const Bvh& bvh, const SurfaceIndex& index);

// The objective of `bvh`; EPO only when `index` is given (alpha > 0), from `in_box`, the nodes'
// areas_in_boxes().
Objective exact_objective(const Bvh& bvh, const std::vector<Triangle>& triangles,
                          const SurfaceIndex* index, const std::vector<double>& in_box,
                          const CostConstants& cost, double alpha);

}  // namespace epobvh
