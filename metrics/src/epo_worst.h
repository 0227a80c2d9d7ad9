#pragma once

#include <vector>

#include "epo_index.h"
#include "epobvh/metrics/epo.h"

namespace epobvh::detail {

// The options.worst nodes of largest contribution in `result` (ties: lower node index first),
// each with the triangles outside Q(n) that overlap its box.
std::vector<EpoNode> worst_nodes(const Bvh& bvh, const std::vector<Triangle>& triangles,
                                 const EpoIndex& index, const EpoResult& result,
                                 const EpoOptions& options);

}  // namespace epobvh::detail
