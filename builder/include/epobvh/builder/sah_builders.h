#pragma once
// Our own top-down builders: binned SAH, full-sweep SAH and the object median.

#include <vector>

#include "epobvh/builder/options.h"
#include "epobvh/core/bvh.h"
#include "epobvh/core/triangle.h"

namespace epobvh {

Bvh build_binned_sah(const std::vector<Triangle>& triangles, const BuildOptions& options);
Bvh build_sweep_sah(const std::vector<Triangle>& triangles, const BuildOptions& options);
Bvh build_median(const std::vector<Triangle>& triangles, const BuildOptions& options);

}  // namespace epobvh
