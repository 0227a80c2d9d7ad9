#pragma once
// Embree 3's rtcBuildBVH as a baseline, converted into our layout. docs/builders.md ("Embree
// builders") says what each quality runs and which options it honours.

#include <vector>

#include "epobvh/builder/options.h"
#include "epobvh/core/bvh.h"
#include "epobvh/core/triangle.h"

namespace epobvh {

// LOW: Morton codes (ignores c_t and c_i); MEDIUM: binned SAH; HIGH: binned SAH with spatial
// splits that clip each triangle to its fragment box (up to 2N references for N triangles).
enum class EmbreeQuality { low, medium, high };

// A binary tree with c_t, c_i, max_leaf and min_leaf from `options` (LOW uses max_leaf for both
// leaf limits); `bins` is ignored. Runs on an Embree device of `options.threads` threads (0: all
// cores); the tree is the same bits for every thread count. `triangles` must be non-empty and
// finite. Throws std::runtime_error naming the Embree error if Embree fails.
Bvh build_embree(const std::vector<Triangle>& triangles, EmbreeQuality quality,
                 const BuildOptions& options);

}  // namespace epobvh
