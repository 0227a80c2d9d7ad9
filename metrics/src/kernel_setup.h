#pragma once
// What every traversal kernel prepares from a tree before tracing.

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "epobvh/core/bvh.h"
#include "epobvh/core/error.h"
#include "epobvh/core/triangle.h"
#include "epobvh/core/walk.h"

namespace epobvh::detail {

// The scene's triangles in the order of the tree's references, so that a leaf reads contiguous
// memory. Throws InputError for a reference to a triangle the scene does not have.
inline std::vector<Triangle> triangles_in_reference_order(const std::vector<std::uint32_t>& refs,
                                                          const std::vector<Triangle>& triangles) {
  std::vector<Triangle> out;
  out.reserve(refs.size());
  for (std::uint32_t id : refs) {
    if (id >= triangles.size())
      throw InputError(
          fmt::format("tree refers to triangle {} of a scene of {}", id, triangles.size()));
    out.push_back(triangles[id]);
  }
  return out;
}

// Inner nodes on the longest root-leaf path, which sizes the traversal stack. Throws InputError
// for an empty tree or nodes that do not form one.
inline std::uint32_t leaf_depth(const Bvh& bvh) {
  if (bvh.nodes.empty()) throw InputError("cannot trace an empty tree");
  std::uint32_t depth = 0;
  walk_proper_tree(bvh, "cannot trace the tree", [&](const WalkNode& w) {
    if (bvh.nodes[w.index].is_leaf()) depth = std::max(depth, w.depth);
  });
  return depth;
}

}  // namespace epobvh::detail
