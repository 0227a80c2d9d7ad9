#include "epobvh/builder/binned_search.h"

#include <cmath>

namespace epobvh {

BinMapping::BinMapping(const NodeInfo& node, int bins_) : bins(bins_) {
  for (int a = 0; a < 3; ++a) {
    const float lo = 2.0f * node.centers.lo[a];
    const float extent = 2.0f * node.centers.hi[a] - lo;
    const float s = extent > 0.0f ? float(bins) / extent : 0.0f;
    offset[a] = lo;
    // A denormal extent overflows the scale; such an axis cannot be binned.
    scale[a] = std::isfinite(s) ? s : 0.0f;
  }
}

}  // namespace epobvh
