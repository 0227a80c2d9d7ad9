#include "epobvh/metrics/sah.h"

#include <algorithm>

namespace epobvh {

double sah(const Bvh& bvh, const CostConstants& cost) {
  double inner = 0, leaves = 0;
  for (const BvhNode& n : bvh.nodes) {
    if (n.is_leaf())
      leaves += double(n.count) * double(n.bounds.area());
    else
      inner += double(n.bounds.area());
  }
  const double root = bvh.root().bounds.area();
  // A tree over one point (or a flat scene seen edge-on) has a root of zero area: SAH is then the
  // cost of the root alone.
  if (root == 0.0) return bvh.root().is_leaf() ? cost.c_i * bvh.root().count : cost.c_t;
  return (cost.c_t * inner + cost.c_i * leaves) / root;
}

TreeStats tree_stats(const Bvh& bvh, const CostConstants& cost) {
  TreeStats s;
  s.sah = sah(bvh, cost);
  s.nodes = bvh.nodes.size();
  s.refs = bvh.refs.size();
  const std::vector<std::uint32_t> depth = depths(bvh);
  const double root = bvh.root().bounds.area();
  double depth_sum = 0;
  for (std::size_t i = 0; i < bvh.nodes.size(); ++i) {
    const BvhNode& n = bvh.nodes[i];
    s.max_depth = std::max(s.max_depth, depth[i]);
    if (s.sah_by_depth.size() <= depth[i]) s.sah_by_depth.resize(depth[i] + 1);
    if (root > 0) {
      const double a = double(n.bounds.area()) / root;
      (n.is_leaf() ? s.sah_by_depth[depth[i]].leaves : s.sah_by_depth[depth[i]].inner) +=
          n.is_leaf() ? cost.c_i * double(n.count) * a : cost.c_t * a;
    }
    if (!n.is_leaf()) {
      ++s.inner;
      continue;
    }
    ++s.leaves;
    depth_sum += depth[i];
    if (s.leaf_sizes.size() <= n.count) s.leaf_sizes.resize(n.count + 1, 0);
    ++s.leaf_sizes[n.count];
  }
  s.mean_leaf_depth = s.leaves ? depth_sum / double(s.leaves) : 0.0;
  if (root == 0.0)
    s.sah_by_depth.assign(1, bvh.root().is_leaf() ? SahDepth{0, s.sah} : SahDepth{s.sah, 0});
  return s;
}

}  // namespace epobvh
