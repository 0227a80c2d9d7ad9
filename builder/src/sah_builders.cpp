#include "epobvh/builder/sah_builders.h"

#include "epobvh/builder/binned_search.h"
#include "epobvh/builder/leaf_size_cost.h"
#include "epobvh/builder/lookahead_search.h"
#include "epobvh/builder/median_split.h"
#include "epobvh/builder/sah_cost.h"
#include "epobvh/builder/spatial_search.h"
#include "epobvh/builder/sweep.h"
#include "epobvh/builder/top_down.h"
#include "spatial_build.h"

namespace epobvh {

namespace {

LeafLimits limits(const BuildOptions& o) { return {o.min_leaf, o.max_leaf}; }

template <SplitCost C, typename S>
requires SplitSearch<S, C> Bvh run(const std::vector<Triangle>& triangles, C cost, S search,
                                   const BuildOptions& o, std::vector<Reference> refs = {}) {
  if (refs.empty()) refs = make_references(triangles);
  return TopDown<C, S>(std::move(cost), std::move(search), limits(o))
      .build(std::move(refs), std::uint32_t(triangles.size()));
}

template <typename Wrap>
Bvh binned_sah(const std::vector<Triangle>& triangles, const BuildOptions& o, Wrap wrap) {
  return run(triangles, SahCost{o.cost}, wrap(BinnedSearch<SahCost>{o.bins}), o);
}

template <typename Wrap>
Bvh sbvh(const std::vector<Triangle>& triangles, const BuildOptions& options,
         SpatialBuildStats* stats, Wrap wrap) {
  const std::size_t n = triangles.size();
  const std::vector<Reference> refs = make_references(triangles);
  const double root_area = double(bounds_of(refs).area());
  auto build = [&](double price, SpatialLog* log) {
    SpatialSearch<SahCost> search{BinnedSearch<SahCost>{options.bins},
                                  spatial_options(options, price), root_area, &triangles, log};
    return run(triangles, SahCost{options.cost}, wrap(search), options, refs);
  };
  const double allowance = options.max_refs == 0 ? INFINITY : (options.max_refs - 1) * double(n);
  const double unit = detail::absolute_price(1.0, options.cost.c_i, root_area, n);
  SpatialBuildStats s;
  Bvh bvh = detail::capped_spatial_build(options.spatial_price * unit, allowance, n, build,
                                         &s.builds, &s.price);
  s.price /= unit;
  if (stats) *stats = s;
  return bvh;
}

}  // namespace

Bvh build_binned_sah(const std::vector<Triangle>& triangles, const BuildOptions& options) {
  return binned_sah(triangles, options, Greedy{});
}

Bvh build_sweep_sah(const std::vector<Triangle>& triangles, const BuildOptions& options) {
  return run(triangles, SahCost{options.cost}, SweepSearch<SahCost>{}, options);
}

Bvh build_median(const std::vector<Triangle>& triangles, const BuildOptions& options) {
  return run(triangles, LeafSizeCost{}, MedianSearch<LeafSizeCost>{}, options);
}

Bvh build_sbvh(const std::vector<Triangle>& triangles, const BuildOptions& options,
               SpatialBuildStats* stats) {
  return sbvh(triangles, options, stats, Greedy{});
}

Bvh build_lookahead_sah(const std::vector<Triangle>& triangles, const BuildOptions& options,
                        SpatialBuildStats* stats) {
  const Lookahead<SahCost> wrap = lookahead<SahCost>(options);
  if (!options.spatial_splits) return binned_sah(triangles, options, wrap);
  return sbvh(triangles, options, stats, wrap);
}

SpatialOptions spatial_options(const BuildOptions& o, double absolute_price) {
  return {o.spatial_overlap_threshold, absolute_price, o.spatial_unsplit};
}

}  // namespace epobvh
