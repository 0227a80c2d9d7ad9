#pragma once
// EPO as the rays themselves sample it. EPO integrates, over the scene's surface, the cost of the
// nodes whose box holds a surface point that is not under them (Aila et al. 2013): it is the
// expected cost of such nodes at an end point drawn uniformly by area. Real rays end where they
// hit, which is not uniform by area; this evaluates the same integrand at the rays' hit points.

#include <vector>

#include "epobvh/core/bvh.h"
#include "epobvh/core/cost.h"
#include "epobvh/core/triangle.h"
#include "epobvh/metrics/rays.h"
#include "epobvh/metrics/trace.h"

namespace epobvh {

// The mean over the rays of sum C_n over the nodes n whose box contains the ray's hit point
// org + t dir while no leaf under n references the hit triangle (C_n = c_t for inner nodes,
// c_i |n| for leaves); a miss adds 0. `counts` are the rays' hits (trace()). The same bits for
// any thread count. Throws InputError unless `bvh` is a proper tree.
double sampled_epo(const Bvh& bvh, const RaySet& rays, const TraceCounts& counts,
                   const CostConstants& cost);

}  // namespace epobvh
