#include "epobvh/metrics/wide_metrics.h"

#include <fmt/format.h>

#include <algorithm>

#include "epobvh/core/error.h"
#include "epobvh/metrics/epo.h"

namespace epobvh {

double wide_sah(const WideBvh& wide, const CostConstants& cost) {
  const double root = wide.bounds.area();
  double inner = root, leaves = 0;
  for (const WideNode& n : wide.nodes)
    for (std::uint32_t s = 0; s < kMaxWidth && n.used(s); ++s)
      (n.leaf(s) ? leaves : inner) += (n.leaf(s) ? double(n.count[s]) : 1.0) * n.box(s).area();
  // As for binary trees (sah.h): a root of zero area costs its own visit.
  if (root == 0.0) return cost.c_t;
  return (cost.c_t * inner + cost.c_i * leaves) / root;
}

WideTreeStats wide_tree_stats(const WideBvh& wide, const CostConstants& cost) {
  if (const std::optional<WideFault> f = wide_fault(wide))
    throw InputError(fmt::format("wide tree: node {}: {}", f->node, f->why));
  WideTreeStats s;
  s.sah = wide_sah(wide, cost);
  s.nodes = wide.nodes.size();
  s.refs = wide.refs.size();
  std::vector<std::uint32_t> depth(wide.nodes.size(), 0);
  std::uint64_t slots = 0;
  double depth_sum = 0;
  for (std::uint32_t i = 0; i < wide.nodes.size(); ++i) {
    const WideNode& n = wide.nodes[i];
    for (std::uint32_t k = 0; k < n.slots(); ++k, ++slots) {
      if (!n.leaf(k)) {
        depth[n.child[k]] = depth[i] + 1;
        continue;
      }
      ++s.leaves;
      depth_sum += depth[i] + 1;
      s.max_depth = std::max(s.max_depth, depth[i] + 1);
      if (s.leaf_sizes.size() <= n.count[k]) s.leaf_sizes.resize(n.count[k] + 1, 0);
      ++s.leaf_sizes[n.count[k]];
    }
  }
  s.mean_children = double(slots) / double(s.nodes);
  s.mean_leaf_depth = depth_sum / double(s.leaves);
  return s;
}

WideEpoResult wide_epo(const WideBvh& wide, const std::vector<Triangle>& triangles,
                       const CostConstants& cost) {
  const BinaryExpansion x = expand_to_binary(wide);
  EpoOptions o;
  o.cost = cost;
  o.worst = 0;
  const EpoResult binary = epo(x.bvh, triangles, o);
  WideEpoResult r;
  r.cost = cost;
  r.surface_area = binary.surface_area;
  double inner = 0, leaves = 0;
  for (std::size_t i = 0; i < x.bvh.nodes.size(); ++i) {
    inner += cost.c_t * x.inner[i] * binary.node_area[i];
    leaves += cost.c_i * x.leaf_refs[i] * binary.node_area[i];
  }
  const double scale = r.surface_area > 0 ? 1.0 / r.surface_area : 0.0;
  r.inner = inner * scale;
  r.leaves = leaves * scale;
  r.epo = r.inner + r.leaves;
  return r;
}

}  // namespace epobvh
