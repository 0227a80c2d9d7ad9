#include "objective.h"

#include <cstdint>

#include "epobvh/core/clip.h"
#include "epobvh/core/parallel.h"

namespace epobvh {

double sah_term(const BvhNode& node, const CostConstants& cost) {
  const double a = node.bounds.area();
  return node.is_leaf() ? cost.c_i * node.count * a : cost.c_t * a;
}

namespace {

constexpr std::uint32_t kNone = UINT32_MAX;

// Nodes in depth-first order, parents before children.
std::vector<std::uint32_t> preorder(const Bvh& bvh) {
  std::vector<std::uint32_t> order, stack = {0};
  order.reserve(bvh.nodes.size());
  while (!stack.empty()) {
    const std::uint32_t i = stack.back();
    stack.pop_back();
    order.push_back(i);
    if (!bvh.nodes[i].is_leaf())
      stack.insert(stack.end(), {bvh.nodes[i].right(), bvh.nodes[i].left()});
  }
  return order;
}

// Area(Q(n) ∩ B_n) for every node. A triangle referenced once and lying whole in its leaf's box
// lies in every ancestor's box too: subtree sums count it. Any other triangle is clipped against
// the box of every node above one of its references, once per node.
std::vector<double> own_areas(const Bvh& bvh, const std::vector<Triangle>& triangles) {
  const std::size_t n = bvh.nodes.size();
  const std::vector<std::uint32_t> parent = parents(bvh);
  std::vector<std::uint32_t> refs_of(triangles.size(), 0);
  std::vector<bool> whole(triangles.size(), true);
  for (const BvhNode& node : bvh.nodes)
    for (std::uint32_t r = node.index; node.is_leaf() && r < node.index + node.count; ++r) {
      ++refs_of[bvh.refs[r]];
      if (!holds(node.bounds, triangles[bvh.refs[r]])) whole[bvh.refs[r]] = false;
    }
  std::vector<double> own(n, 0.0);
  // The leaves of each other triangle, grouped by triangle (counting sort).
  std::vector<std::uint32_t> start(triangles.size() + 1, 0), leaves;
  for (std::uint32_t i = 0; i < n; ++i) {
    const BvhNode& node = bvh.nodes[i];
    for (std::uint32_t r = node.index; node.is_leaf() && r < node.index + node.count; ++r) {
      const std::uint32_t t = bvh.refs[r];
      if (whole[t] && refs_of[t] == 1)
        own[i] += triangles[t].area();
      else
        ++start[t + 1];
    }
  }
  const std::vector<std::uint32_t> order = preorder(bvh);
  for (auto it = order.rbegin(); it != order.rend(); ++it)
    if (!bvh.nodes[*it].is_leaf())
      own[*it] = own[bvh.nodes[*it].left()] + own[bvh.nodes[*it].right()];
  for (std::size_t t = 0; t < triangles.size(); ++t) start[t + 1] += start[t];
  leaves.resize(start.back());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::uint32_t i = 0; i < n; ++i) {
    const BvhNode& node = bvh.nodes[i];
    for (std::uint32_t r = node.index; node.is_leaf() && r < node.index + node.count; ++r)
      if (const std::uint32_t t = bvh.refs[r]; !(whole[t] && refs_of[t] == 1))
        leaves[fill[t]++] = i;
  }
  std::vector<std::uint32_t> stamp(n, kNone);
  for (std::uint32_t t = 0; t < triangles.size(); ++t)
    for (std::uint32_t k = start[t]; k < start[t + 1]; ++k)
      for (std::uint32_t a = leaves[k]; a != kNone && stamp[a] != t; a = parent[a]) {
        stamp[a] = t;
        own[a] += holds(bvh.nodes[a].bounds, triangles[t])
                      ? triangles[t].area()
                      : clipped_area(triangles[t], Boxd(bvh.nodes[a].bounds));
      }
  return own;
}

}  // namespace

std::vector<double> areas_in_boxes(const Bvh& bvh, const SurfaceIndex& index) {
  std::vector<double> in_box(bvh.nodes.size());
  parallel_chunks(in_box.size(), 256, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) in_box[i] = index.area_in(bvh.nodes[i].bounds);
  });
  return in_box;
}

Objective exact_objective(const Bvh& bvh, const std::vector<Triangle>& triangles,
                          const SurfaceIndex* index, const std::vector<double>& in_box,
                          const CostConstants& cost, double alpha) {
  Objective o;
  for (const BvhNode& node : bvh.nodes) o.sah += sah_term(node, cost);
  const double root_area = bvh.root().bounds.area();
  o.sah = root_area > 0 ? o.sah / root_area : 0.0;
  if (index) {
    const std::size_t n = bvh.nodes.size();
    const std::vector<double> own = own_areas(bvh, triangles);
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const BvhNode& node = bvh.nodes[i];
      const double c_n = node.is_leaf() ? cost.c_i * node.count : cost.c_t;
      sum += c_n * (in_box[i] - own[i]);
    }
    o.epo = index->total() > 0 ? sum / index->total() : 0.0;
  }
  o.p = (1 - alpha) * o.sah + alpha * o.epo;
  return o;
}

}  // namespace epobvh
