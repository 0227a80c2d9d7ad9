#pragma once

#include <string>
#include <vector>

#include "epobvh/core/bvh.h"
#include "epobvh/core/triangle.h"

namespace epobvh {

// Checks the invariants every tree must keep; returns one message per violation (empty: valid):
// the layout is a proper binary tree reached from the root; every non-degenerate triangle is
// referenced; each child's box lies inside its parent's; each leaf's box contains the pieces of
// its triangles that lie in it (for unsplit references, the whole triangle's box).
std::vector<std::string> validate(const Bvh& bvh, const std::vector<Triangle>& triangles,
                                  std::size_t max_messages = 20);

}  // namespace epobvh
