#pragma once
// The `epo` builder: the top-down recursion of top_down.h with the SAH+EPO split cost
// (epo_cost.h), by binned object splits, or with the spatial-split layer (spatial_search.h) over
// them. docs/builder.md derives the cost.

#include <cstddef>
#include <vector>

#include "epobvh/builder/options.h"
#include "epobvh/core/bvh.h"
#include "epobvh/core/triangle.h"

namespace epobvh {

// What the builder knew about the EPO of the tree it built, per node (by index in Bvh::nodes) and
// summed with the weights of metrics/epo.h (C_n = c_t or c_i |n|, divided by A_P).
struct EpoBuildStats {
  // Area((S \ Q(n)) ∩ B_n) from the foreign lists the recursion handed down: exact, for the
  // nodes of at least epo_min_refs references (0 for the others, which carry no list).
  std::vector<double> node_area;
  // The same area as the split search estimated it when it chose the split that made n (the
  // root's is 0; a node made by the median fallback has its exact value).
  std::vector<double> node_estimate;
  double exact_epo = 0, estimated_epo = 0;
  std::size_t foreign_entries = 0;  // foreign list entries over all nodes
  std::size_t references = 0;
  int builds = 1;            // trees built to meet --max-refs
  double spatial_price = 0;  // the price of the tree returned, in units of c_i A(root) / N
};

Bvh build_epo(const std::vector<Triangle>& triangles, const BuildOptions& options);
Bvh build_epo(const std::vector<Triangle>& triangles, const BuildOptions& options,
              EpoBuildStats& stats);
// The `lookahead` builder under the `epo` builder's cost (lookahead_cost epo): the candidates of
// every node scored on temporary subtrees (lookahead_search.h).
Bvh build_lookahead_epo(const std::vector<Triangle>& triangles, const BuildOptions& options,
                        EpoBuildStats& stats);

}  // namespace epobvh
