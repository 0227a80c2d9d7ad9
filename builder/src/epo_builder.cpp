#include "epobvh/builder/epo_builder.h"

#include <algorithm>
#include <cmath>

#include "epobvh/builder/epo_cost.h"
#include "epobvh/builder/epo_presplit.h"
#include "epobvh/builder/lookahead_search.h"
#include "epobvh/builder/sah_builders.h"
#include "epobvh/builder/spatial_search.h"
#include "epobvh/builder/top_down.h"
#include "epobvh/core/parallel.h"
#include "epobvh/core/scene.h"
#include "spatial_build.h"

namespace epobvh {

namespace {

// Notes every node's exact and estimated overlap where the recursion makes it.
struct EpoObserver {
  struct Record {
    double area = 0, estimate = 0;
    std::size_t foreign = 0;
  };
  Record record(const NodeInfo&, const EpoState& s) const {
    return {s.foreign_area, s.estimate, s.foreign.size()};
  }
  // A node handed to the SAH term alone (EpoCost::hands_off) has neither.
  Record record(const NodeInfo&, const NoState&) const { return {}; }
};
using Records = std::vector<EpoObserver::Record>;

// Pieces of one pre-split triangle that end in one leaf become one reference there, so a ray tests
// the triangle once.
void merge_repeated_references(Bvh& bvh) {
  std::vector<std::uint32_t> refs;
  refs.reserve(bvh.refs.size());
  for (BvhNode& n : bvh.nodes) {
    if (!n.is_leaf()) continue;
    const auto first = std::uint32_t(refs.size());
    for (std::uint32_t i = n.index; i < n.index + n.count; ++i)
      if (std::find(refs.begin() + first, refs.end(), bvh.refs[i]) == refs.end())
        refs.push_back(bvh.refs[i]);
    n.index = first;
    n.count = std::uint32_t(refs.size()) - first;
  }
  bvh.refs = std::move(refs);
}

// The statistics from the records, with the weights C_n of the finished tree. The records belong
// to the recursion's nodes, whose leaf sizes are the tree's before merge_repeated_references.
void collect(const Bvh& bvh, const Records& records, const BuildOptions& o, double a_p,
             EpoBuildStats& s) {
  s.node_area.assign(bvh.nodes.size(), 0.0);
  s.node_estimate.assign(bvh.nodes.size(), 0.0);
  s.exact_epo = s.estimated_epo = 0;
  s.foreign_entries = 0;
  for (std::size_t i = 0; i < bvh.nodes.size(); ++i) {
    const BvhNode& n = bvh.nodes[i];
    s.node_area[i] = records[i].area;
    s.node_estimate[i] = records[i].estimate;
    s.foreign_entries += records[i].foreign;
    const double c = n.is_leaf() ? o.cost.c_i * n.count : o.cost.c_t;
    s.exact_epo += c * s.node_area[i];
    s.estimated_epo += c * s.node_estimate[i];
  }
  if (a_p > 0) {
    s.exact_epo /= a_p;
    s.estimated_epo /= a_p;
  }
  s.references = bvh.refs.size();
}

std::vector<Reference> initial_references(const std::vector<Triangle>& triangles,
                                          const BuildOptions& o) {
  if (o.presplit_budget == 0) return make_references(triangles);
  return presplit(triangles, o.presplit_budget,
                  o.presplit_by_overlap ? PresplitPriority::overlap : PresplitPriority::area);
}

EpoCost make_cost(const std::vector<Triangle>& triangles, const std::vector<double>& areas,
                  const BuildOptions& o, double root_area, double a_p, bool unique) {
  EpoCost cost;
  cost.sah = SahCost{o.cost};
  cost.alpha = o.alpha;
  cost.scale = a_p > 0 ? root_area / a_p : 0.0;
  cost.depth_weight = uses_depth_weight(o);
  cost.max_leaf = o.max_leaf;
  cost.min_refs = std::size_t(resolved_epo_min_refs(o));
  if (!o.spatial_splits && o.epo_max_refs > 0) cost.large_refs = std::size_t(o.epo_max_refs);
  cost.bins = o.bins;
  cost.unique_refs = unique;
  cost.triangles = &triangles;
  cost.areas = &areas;
  return cost;
}

template <typename Search>
Bvh run(const EpoCost& cost, Search search, const BuildOptions& o, std::vector<Reference> refs,
        std::size_t triangles, Records& records) {
  return TopDown<EpoCost, Search, EpoObserver>(cost, std::move(search), {o.min_leaf, o.max_leaf})
      .build(std::move(refs), std::uint32_t(triangles), &records);
}

template <typename Wrap>
Bvh build(const std::vector<Triangle>& triangles, const BuildOptions& o, double a_p,
          Records& records, EpoBuildStats& stats, Wrap wrap) {
  std::vector<Reference> refs = initial_references(triangles, o);
  const double root_area = double(bounds_of(refs).area());
  const bool unique = !o.spatial_splits && refs.size() == triangles.size();
  std::vector<double> areas(triangles.size());
  parallel_chunks(triangles.size(), 16384, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) areas[i] = triangles[i].area();
  });
  const EpoCost cost = make_cost(triangles, areas, o, root_area, a_p, unique);
  const BinnedSearch<EpoCost> object{o.bins};
  if (!o.spatial_splits)
    return run(cost, wrap(object), o, std::move(refs), triangles.size(), records);
  const std::size_t n = triangles.size(), start = refs.size();
  const double allowance =
      o.max_refs == 0 ? INFINITY : std::max(0.0, o.max_refs * double(n) - double(start));
  const double unit = detail::absolute_price(1.0, o.cost.c_i, root_area, n);
  auto attempt = [&](double price, SpatialLog* log) {
    SpatialSearch<EpoCost> search{object, spatial_options(o, price), root_area, &triangles, log};
    return run(cost, wrap(search), o, refs, n, records);
  };
  double price = 0;
  Bvh bvh = detail::capped_spatial_build(o.spatial_price * unit, allowance, start, attempt,
                                         &stats.builds, &price);
  stats.spatial_price = price / unit;
  return bvh;
}

template <typename Wrap>
Bvh finish(const std::vector<Triangle>& triangles, const BuildOptions& o, EpoBuildStats& stats,
           Wrap wrap) {
  const double a_p = total_area(triangles);
  Records records;
  Bvh bvh = build(triangles, o, a_p, records, stats, wrap);
  if (o.presplit_budget > 0) merge_repeated_references(bvh);
  collect(bvh, records, o, a_p, stats);
  return bvh;
}

}  // namespace

Bvh build_epo(const std::vector<Triangle>& triangles, const BuildOptions& options) {
  EpoBuildStats stats;
  return build_epo(triangles, options, stats);
}

Bvh build_epo(const std::vector<Triangle>& triangles, const BuildOptions& options,
              EpoBuildStats& stats) {
  return finish(triangles, options, stats, Greedy{});
}

Bvh build_lookahead_epo(const std::vector<Triangle>& triangles, const BuildOptions& options,
                        EpoBuildStats& stats) {
  const Lookahead<EpoCost> wrap = lookahead<EpoCost>(options);
  return finish(triangles, options, stats, wrap);
}

}  // namespace epobvh
