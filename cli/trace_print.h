#pragma once

#include <vector>

#include "epobvh/metrics/ray_stats.h"

namespace epobvh::cli {

// The per-ray-type table of measured costs, for people.
void print_ray_stats(const std::vector<RayTypeStats>& sets);

}  // namespace epobvh::cli
