#include "epobvh/metrics/sampled_epo.h"

#include <algorithm>
#include <cmath>

#include "epobvh/core/parallel.h"
#include "epobvh/core/walk.h"

namespace epobvh {

namespace {

bool contains(const Boxf& b, const Vec3f& p) {
  return p.x >= b.lo.x && p.x <= b.hi.x && p.y >= b.lo.y && p.y <= b.hi.y && p.z >= b.lo.z &&
         p.z <= b.hi.z;
}

}  // namespace

EpoSampler::EpoSampler(const Bvh& bvh)
    : bvh_(bvh), rank_(bvh.nodes.size()), last_(bvh.nodes.size()) {
  std::vector<std::uint32_t> order, parent(bvh.nodes.size());
  walk_proper_tree(bvh, "cannot sample EPO on the tree", [&](const WalkNode& w) {
    rank_[w.index] = std::uint32_t(order.size());
    parent[w.index] = w.parent;
    order.push_back(w.index);
  });
  // Children come after their parent: walking the order backwards, every subtree's last rank is
  // complete before it is passed up.
  for (std::uint32_t n : order) last_[n] = rank_[n];
  for (auto it = order.rbegin(); it != order.rend(); ++it)
    if (parent[*it] != kNoParent) last_[parent[*it]] = std::max(last_[parent[*it]], last_[*it]);
  // Counting sort of (triangle, leaf rank) by triangle; in rank order within a triangle.
  first_.assign(std::size_t(bvh.triangle_count) + 1, 0);
  for (std::uint32_t id : bvh.refs)
    if (id < bvh.triangle_count) ++first_[id + 1];
  for (std::size_t i = 1; i < first_.size(); ++i) first_[i] += first_[i - 1];
  leaf_ranks_.resize(first_.back());
  std::vector<std::uint32_t> next(first_.begin(), first_.end() - 1);
  for (std::uint32_t n : order) {
    const BvhNode& node = bvh.nodes[n];
    for (std::uint32_t k = node.index; k < node.index + node.count; ++k)
      if (bvh.refs[k] < bvh.triangle_count) leaf_ranks_[next[bvh.refs[k]]++] = rank_[n];
  }
}

bool EpoSampler::under(std::uint32_t node, std::uint32_t triangle) const {
  for (std::uint32_t k = first_[triangle]; k < first_[triangle + 1]; ++k)
    if (leaf_ranks_[k] >= rank_[node] && leaf_ranks_[k] <= last_[node]) return true;
  return false;
}

// EPO's integrand at the point p of `triangle`: of the nodes whose box holds p (the tree's point
// query), those that do not reference the triangle.
double EpoSampler::overlap_at(const Vec3f& p, std::uint32_t triangle, const CostConstants& cost,
                              std::vector<std::uint32_t>& stack) const {
  double sum = 0;
  stack.assign(1, 0);
  while (!stack.empty()) {
    const std::uint32_t n = stack.back();
    stack.pop_back();
    const BvhNode& node = bvh_.nodes[n];
    if (!contains(node.bounds, p)) continue;
    if (!under(n, triangle)) sum += node.is_leaf() ? cost.c_i * node.count : cost.c_t;
    if (!node.is_leaf()) {
      stack.push_back(node.right());
      stack.push_back(node.left());
    }
  }
  return sum;
}

double EpoSampler::mean(const RaySet& rays, const TraceCounts& counts,
                        const CostConstants& cost) const {
  const std::size_t n = rays.rays.size();
  std::vector<double> per_ray(n, 0.0);
  parallel_chunks(n, 1024, [&](std::size_t b, std::size_t e) {
    std::vector<std::uint32_t> stack;
    for (std::size_t i = b; i < e; ++i) {
      if (!std::isfinite(counts.t[i]) || counts.triangle[i] >= bvh_.triangle_count) continue;
      const Ray& r = rays.rays[i];
      per_ray[i] = overlap_at(r.org + r.dir * counts.t[i], counts.triangle[i], cost, stack);
    }
  });
  double sum = 0;  // in ray order: the same bits for any thread count
  for (double x : per_ray) sum += x;
  return n ? sum / double(n) : 0;
}

}  // namespace epobvh
