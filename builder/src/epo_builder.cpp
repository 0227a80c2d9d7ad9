#include "epobvh/builder/epo_builder.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "epobvh/builder/epo_cost.h"
#include "epobvh/builder/epo_presplit.h"
#include "epobvh/builder/epo_search.h"
#include "epobvh/builder/top_down.h"
#include "epobvh/core/scene.h"

namespace epobvh {

namespace {

// Pieces of one pre-split triangle that end in one leaf become one reference there, so a ray tests
// the triangle once (1.4% of the references of conference at --presplit 0.2). The recursion's
// log is keyed by the node sizes it saw, so this runs after the sizes are taken.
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

// `sizes`: the reference counts under every node as the recursion saw them (the log's keys).
void collect(const Bvh& bvh, const std::vector<std::uint32_t>& sizes, const EpoLog& log,
             const BuildOptions& o, double a_p, EpoBuildStats& s) {
  const auto exact = log.exact(), est = log.estimates();
  s.node_area.assign(bvh.nodes.size(), 0.0);
  s.node_estimate.assign(bvh.nodes.size(), 0.0);
  s.exact_epo = s.estimated_epo = 0;
  for (std::size_t i = 1; i < bvh.nodes.size(); ++i) {
    const BvhNode& n = bvh.nodes[i];
    const EpoLog::Entry* x = find_entry(exact, n.bounds, sizes[i]);
    const EpoLog::Entry* e = find_entry(est, n.bounds, sizes[i]);
    s.node_area[i] = x ? x->value : 0.0;
    s.node_estimate[i] = e ? e->value : s.node_area[i];
    const double c = n.is_leaf() ? o.cost.c_i * n.count : o.cost.c_t;
    s.exact_epo += c * s.node_area[i];
    s.estimated_epo += c * s.node_estimate[i];
  }
  if (a_p > 0) {
    s.exact_epo /= a_p;
    s.estimated_epo /= a_p;
  }
  s.foreign_entries = log.foreign_entries();
  s.references = bvh.refs.size();
}

std::vector<Reference> initial_references(const std::vector<Triangle>& triangles,
                                          const BuildOptions& o) {
  if (o.presplit_budget == 0) return make_references(triangles);
  return presplit(triangles, o.presplit_budget,
                  o.presplit_by_overlap ? PresplitPriority::overlap : PresplitPriority::area);
}

Bvh run(const std::vector<Triangle>& triangles, std::vector<Reference> refs, const BuildOptions& o,
        EpoLog* log, double a_p) {
  Boxf root;
  for (const Reference& r : refs) root.extend(r.bounds);
  EpoCost cost;
  cost.cost = o.cost;
  cost.alpha = o.alpha;
  cost.scale = a_p > 0 ? double(root.area()) / a_p : 0.0;
  cost.depth_weight = uses_depth_weight(o);
  cost.max_leaf = o.max_leaf;
  cost.budget = o.spatial_splits ? o.spatial_budget * double(triangles.size()) : 0.0;
  cost.unique_refs = !o.spatial_splits && refs.size() == triangles.size();
  cost.triangles = &triangles;
  cost.log = log;
  EpoSearch search{o.bins, &triangles, log};
  search.spatial = o.spatial_splits;
  search.overlap_threshold = o.spatial_overlap_threshold;
  search.unsplit = o.spatial_unsplit;
  search.root_area = double(root.area());
  return TopDown<EpoCost, EpoSearch>(cost, search, {o.min_leaf, o.max_leaf})
      .build(std::move(refs), std::uint32_t(triangles.size()));
}

// The spatial budget is shared between children by their sizes, so a tree spends about half of
// it (docs/builder.md), and a cap on the references needs a budget above what the cap leaves. A
// tree over the cap is built again with the budget scaled by allowance / spent (and 3% less per
// try); after three such
// tries the budget becomes the allowance itself, which no tree can exceed. Every try is
// deterministic, so the result is too.
Bvh capped(const std::vector<Triangle>& triangles, const BuildOptions& options, double a_p,
           std::unique_ptr<EpoLog>& log) {
  const std::vector<Reference> refs = initial_references(triangles, options);
  const double n = double(triangles.size()), start = double(refs.size());
  const double allowance = std::max(0.0, options.max_refs * n - start);
  BuildOptions o = options;
  for (int attempt = 0;; ++attempt) {
    if (log) log = std::make_unique<EpoLog>();
    Bvh bvh = run(triangles, refs, o, log.get(), a_p);
    const double spent = double(bvh.refs.size()) - start;
    if (!o.spatial_splits || o.max_refs == 0 || spent <= allowance) return bvh;
    // Spending is not proportional to the budget: aim 3% lower at every try.
    o.spatial_budget = attempt < 3
                           ? o.spatial_budget * allowance / spent * std::pow(0.97, attempt + 1)
                           : allowance / n;
  }
}

}  // namespace

Bvh build_epo(const std::vector<Triangle>& triangles, const BuildOptions& options) {
  std::unique_ptr<EpoLog> none;
  Bvh bvh = capped(triangles, options, total_area(triangles), none);
  if (options.presplit_budget > 0) merge_repeated_references(bvh);
  return bvh;
}

Bvh build_epo(const std::vector<Triangle>& triangles, const BuildOptions& options,
              EpoBuildStats& stats) {
  const double a_p = total_area(triangles);
  auto log = std::make_unique<EpoLog>();
  Bvh bvh = capped(triangles, options, a_p, log);
  const auto sizes = subtree_sizes(bvh);
  if (options.presplit_budget > 0) merge_repeated_references(bvh);
  collect(bvh, sizes, *log, options, a_p, stats);
  return bvh;
}

}  // namespace epobvh
