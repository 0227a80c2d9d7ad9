#pragma once
// EPO as the rays themselves sample it. EPO integrates, over the scene's surface, the cost of the
// nodes whose box holds a surface point that is not under them (Aila et al. 2013): it is the
// expected cost of such nodes at an end point drawn uniformly by area. Real rays end where they
// hit, which is not uniform by area; this evaluates the same integrand at the rays' hit points.

#include <cstdint>
#include <vector>

#include "epobvh/core/bvh.h"
#include "epobvh/core/cost.h"
#include "epobvh/metrics/rays.h"
#include "epobvh/metrics/trace.h"

namespace epobvh {

// One tree's index of which subtrees reference which triangle, made once for all its ray sets.
class EpoSampler {
 public:
  // Throws InputError unless `bvh` is a proper tree.
  explicit EpoSampler(const Bvh& bvh);

  // The mean over the rays of sum C_n over the nodes n whose box contains the ray's hit point
  // org + t dir while no leaf under n references the hit triangle (C_n = c_t for inner nodes,
  // c_i |n| for leaves); a miss adds 0. `counts` are the rays' hits (trace()). The same bits for
  // any thread count.
  double mean(const RaySet& rays, const TraceCounts& counts, const CostConstants& cost) const;

 private:
  bool under(std::uint32_t node, std::uint32_t triangle) const;
  double overlap_at(const Vec3f& p, std::uint32_t triangle, const CostConstants& cost,
                    std::vector<std::uint32_t>& stack) const;

  const Bvh& bvh_;
  // Nodes numbered depth-first: a subtree is the ranks [rank_[n], last_[n]].
  std::vector<std::uint32_t> rank_, last_;
  // The ranks of the leaves referencing triangle i: leaf_ranks_[first_[i] .. first_[i + 1]).
  std::vector<std::uint32_t> first_, leaf_ranks_;
};

}  // namespace epobvh
