#pragma once
// Embree 3's rtcBuildBVH as a baseline, converted into our layout.

#include <vector>

#include "epobvh/builder/options.h"
#include "epobvh/core/bvh.h"
#include "epobvh/core/triangle.h"

namespace epobvh {

enum class EmbreeQuality { low, medium, high };

Bvh build_embree(const std::vector<Triangle>& triangles, EmbreeQuality quality,
                 const BuildOptions& options);

}  // namespace epobvh
