#include "epo_worst.h"

#include <algorithm>

#include "epobvh/core/clip.h"
#include "epobvh/core/parallel.h"

namespace epobvh::detail {

namespace {

// Larger pieces first; equal areas by triangle index, so the list does not depend on the order
// the chunks were merged in.
bool larger(const EpoOverlap& a, const EpoOverlap& b) {
  return a.area != b.area ? a.area > b.area : a.triangle < b.triangle;
}

struct Overlaps {
  std::uint64_t count = 0;
  std::vector<EpoOverlap> largest;

  void keep(std::size_t m) {
    const auto end = largest.begin() + std::ptrdiff_t(std::min(m, largest.size()));
    std::partial_sort(largest.begin(), end, largest.end(), larger);
    largest.erase(end, largest.end());
  }
};

std::vector<std::uint32_t> largest_contributions(const EpoResult& r, const Bvh& bvh,
                                                 std::size_t k) {
  std::vector<std::uint32_t> ids;
  for (std::uint32_t i = 0; i < r.node_area.size(); ++i)
    if (r.node_area[i] > 0) ids.push_back(i);
  const auto term = [&](std::uint32_t i) {
    return epo_node_cost(bvh.nodes[i], r.cost) * r.node_area[i];
  };
  const auto end = ids.begin() + std::ptrdiff_t(std::min(k, ids.size()));
  std::partial_sort(ids.begin(), end, ids.end(), [&](std::uint32_t a, std::uint32_t b) {
    return term(a) != term(b) ? term(a) > term(b) : a < b;
  });
  ids.erase(end, ids.end());
  return ids;
}

// One pass over the triangles finds the pieces in all the worst boxes at once.
std::vector<Overlaps> overlaps(const std::vector<std::uint32_t>& ids, const Bvh& bvh,
                               const std::vector<Triangle>& triangles, const EpoIndex& index,
                               std::size_t m) {
  const auto find = [&](std::size_t begin, std::size_t end) {
    std::vector<Overlaps> mine(ids.size());
    for (std::size_t t = begin; t < end; ++t) {
      const Boxf tb = triangles[t].bounds();
      for (std::size_t w = 0; w < ids.size(); ++w) {
        const Boxf& nb = bvh.nodes[ids[w]].bounds;
        if (!nb.overlaps(tb) || index.in_subtree(ids[w], std::uint32_t(t))) continue;
        const double a = clipped_area(triangles[t], Boxd(nb));
        if (a <= 0) continue;
        ++mine[w].count;
        mine[w].largest.push_back({std::uint32_t(t), a});
      }
    }
    for (Overlaps& o : mine) o.keep(m);
    return mine;
  };
  const auto merge = [&](std::vector<Overlaps>& all, std::vector<Overlaps>&& chunk) {
    for (std::size_t w = 0; w < ids.size(); ++w) {
      all[w].count += chunk[w].count;
      all[w].largest.insert(all[w].largest.end(), chunk[w].largest.begin(), chunk[w].largest.end());
      all[w].keep(m);
    }
  };
  return parallel_reduce(triangles.size(), 1 << 14, std::vector<Overlaps>(ids.size()), find, merge);
}

}  // namespace

std::vector<EpoNode> worst_nodes(const Bvh& bvh, const std::vector<Triangle>& triangles,
                                 const EpoIndex& index, const EpoResult& result,
                                 const EpoOptions& options) {
  const std::vector<std::uint32_t> ids = largest_contributions(result, bvh, options.worst);
  const std::vector<Overlaps> found = overlaps(ids, bvh, triangles, index, options.worst_triangles);
  std::vector<EpoNode> worst;
  for (std::size_t w = 0; w < ids.size(); ++w) {
    const BvhNode& node = bvh.nodes[ids[w]];
    EpoNode e;
    e.node = ids[w];
    e.depth = index.depth()[ids[w]];
    e.leaf = node.is_leaf();
    e.bounds = node.bounds;
    e.c_n = epo_node_cost(node, result.cost);
    e.area = result.node_area[ids[w]];
    e.contribution = result.surface_area > 0 ? e.c_n * e.area / result.surface_area : 0.0;
    e.overlapping = found[w].count;
    e.triangles = found[w].largest;
    worst.push_back(std::move(e));
  }
  return worst;
}

}  // namespace epobvh::detail
