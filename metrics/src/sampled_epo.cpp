#include "epobvh/metrics/sampled_epo.h"

#include <cmath>

#include "epobvh/core/parallel.h"
#include "epobvh/core/walk.h"

namespace epobvh {

namespace {

// Which subtrees reference a triangle: nodes numbered in depth-first order, a subtree is the
// range [rank, last] of ranks, and a triangle is under node n when one of its leaves' ranks falls
// in n's range.
struct SubtreeIndex {
  std::vector<std::uint32_t> rank, last;
  std::vector<std::vector<std::uint32_t>> leaf_ranks;  // per triangle, ascending

  SubtreeIndex(const Bvh& bvh) : rank(bvh.nodes.size()), last(bvh.nodes.size()) {
    std::vector<std::uint32_t> order, parent(bvh.nodes.size());
    walk_proper_tree(bvh, "cannot sample EPO on the tree", [&](const WalkNode& w) {
      rank[w.index] = std::uint32_t(order.size());
      parent[w.index] = w.parent;
      order.push_back(w.index);
    });
    // Children come after their parent: in reverse order every subtree is complete when its
    // root's last rank is passed up.
    for (std::uint32_t n : order) last[n] = rank[n];
    for (auto it = order.rbegin(); it != order.rend(); ++it)
      if (parent[*it] != kNoParent) last[parent[*it]] = std::max(last[parent[*it]], last[*it]);
    leaf_ranks.resize(bvh.triangle_count);
    for (std::uint32_t n : order) {
      const BvhNode& node = bvh.nodes[n];
      for (std::uint32_t k = node.index; k < node.index + node.count; ++k)
        if (bvh.refs[k] < leaf_ranks.size()) leaf_ranks[bvh.refs[k]].push_back(rank[n]);
    }
  }

  bool under(std::uint32_t node, std::uint32_t triangle) const {
    for (std::uint32_t r : leaf_ranks[triangle])
      if (r >= rank[node] && r <= last[node]) return true;
    return false;
  }
};

bool contains(const Boxf& b, const Vec3f& p) {
  return p.x >= b.lo.x && p.x <= b.hi.x && p.y >= b.lo.y && p.y <= b.hi.y && p.z >= b.lo.z &&
         p.z <= b.hi.z;
}

// EPO's integrand at the point p of `triangle`: every node whose box holds p, the tree's point
// query, and of those the ones that do not reference the triangle.
double overlap_at(const Bvh& bvh, const SubtreeIndex& index, const Vec3f& p, std::uint32_t triangle,
                  const CostConstants& cost, std::vector<std::uint32_t>& stack) {
  double sum = 0;
  stack.assign(1, 0);
  while (!stack.empty()) {
    const std::uint32_t n = stack.back();
    stack.pop_back();
    const BvhNode& node = bvh.nodes[n];
    if (!contains(node.bounds, p)) continue;
    if (!index.under(n, triangle)) sum += node.is_leaf() ? cost.c_i * node.count : cost.c_t;
    if (!node.is_leaf()) {
      stack.push_back(node.right());
      stack.push_back(node.left());
    }
  }
  return sum;
}

}  // namespace

double sampled_epo(const Bvh& bvh, const RaySet& rays, const TraceCounts& counts,
                   const CostConstants& cost) {
  const SubtreeIndex index(bvh);
  const std::size_t n = rays.rays.size();
  std::vector<double> per_ray(n, 0.0);
  parallel_chunks(n, 1024, [&](std::size_t b, std::size_t e) {
    std::vector<std::uint32_t> stack;
    for (std::size_t i = b; i < e; ++i) {
      if (!std::isfinite(counts.t[i]) || counts.triangle[i] >= index.leaf_ranks.size()) continue;
      const Ray& r = rays.rays[i];
      const Vec3f p = r.org + r.dir * counts.t[i];
      per_ray[i] = overlap_at(bvh, index, p, counts.triangle[i], cost, stack);
    }
  });
  double sum = 0;  // in ray order: the same bits for any thread count
  for (double x : per_ray) sum += x;
  return n ? sum / double(n) : 0;
}

}  // namespace epobvh
