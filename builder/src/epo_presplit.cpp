#include "epobvh/builder/epo_presplit.h"

#include <algorithm>
#include <cmath>

#include "epobvh/builder/sah_builders.h"
#include "epobvh/core/clip.h"
#include "epobvh/core/parallel.h"

namespace epobvh {

namespace {

// Area of the triangles other than `self` inside box b, found through `bvh`. A triangle whose box
// lies inside b is there whole, and needs no clipping.
double foreign_in_box(const Bvh& bvh, const std::vector<Triangle>& tris, std::uint32_t self,
                      const Boxf& b) {
  double sum = 0;
  std::vector<std::uint32_t> stack = {0};
  while (!stack.empty()) {
    const BvhNode& n = bvh.nodes[stack.back()];
    stack.pop_back();
    if (!n.bounds.overlaps(b)) continue;
    if (!n.is_leaf()) {
      stack.push_back(n.right());
      stack.push_back(n.left());
      continue;
    }
    for (std::uint32_t k = n.index; k < n.index + n.count; ++k) {
      const std::uint32_t u = bvh.refs[k];
      const Boxf ub = tris[u].bounds();
      if (u == self || !ub.overlaps(b)) continue;
      sum += b.contains(ub) ? tris[u].area() : clipped_area(tris[u], Boxd(b));
    }
  }
  return sum;
}

// Cuts triangle t into `pieces` pieces (fewer when a piece has no area left to cut).
void cut(const Triangle& t, std::uint32_t index, int pieces, std::vector<Reference>& out) {
  std::vector<Boxf> p = {t.bounds()};
  for (int guard = 0; int(p.size()) < pieces && guard < 2 * pieces; ++guard) {
    std::size_t big = 0;
    for (std::size_t i = 1; i < p.size(); ++i)
      if (p[i].area() > p[big].area()) big = i;
    const int axis = p[big].largest_axis();
    const float pos = p[big].center()[std::size_t(axis)];
    const BoxSplit s = split_reference(t, p[big], axis, pos);
    if (s.left.empty() || s.right.empty()) break;
    p[big] = s.left;
    p.insert(p.begin() + std::ptrdiff_t(big) + 1, s.right);
  }
  for (const Boxf& b : p) out.push_back({b, index});
}

}  // namespace

std::vector<double> presplit_priorities(const std::vector<Triangle>& tris,
                                        PresplitPriority priority) {
  std::vector<double> p(tris.size());
  if (priority == PresplitPriority::area) {
    for (std::size_t i = 0; i < tris.size(); ++i) p[i] = double(tris[i].bounds().area());
    return p;
  }
  const Bvh bvh = build_binned_sah(tris, BuildOptions{});
  parallel_chunks(tris.size(), 1024, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i)
      p[i] = foreign_in_box(bvh, tris, std::uint32_t(i), tris[i].bounds());
  });
  return p;
}

std::vector<Reference> presplit(const std::vector<Triangle>& tris, double budget,
                                PresplitPriority priority) {
  const std::vector<double> p = presplit_priorities(tris, priority);
  const double extra = std::floor(budget * double(tris.size()));
  // Karras & Aila's allocation: triangle i gets floor(beta * p_i) extra pieces, with the largest
  // beta whose total stays within the budget (bisection). At most 16 pieces per triangle, so that
  // one huge triangle does not take the whole budget.
  constexpr double kMaxExtra = 15;
  auto extra_of = [&](double beta, std::size_t i) {
    return tris[i].area() > 0 ? std::min(kMaxExtra, std::floor(beta * p[i])) : 0.0;
  };
  auto spent = [&](double beta) {
    double s = 0;
    for (std::size_t i = 0; i < tris.size(); ++i) s += extra_of(beta, i);
    return s;
  };
  double top = 0;
  for (double x : p) top = std::max(top, x);
  double lo = 0, hi = top > 0 ? (kMaxExtra + 1) / top : 0;
  while (hi > 0 && spent(hi) <= extra && hi < 1e300) hi *= 2;  // every triangle at the cap
  for (int it = 0; it < 60 && hi > 0; ++it) {
    const double mid = 0.5 * (lo + hi);
    (spent(mid) <= extra ? lo : hi) = mid;
  }
  std::vector<Reference> out;
  out.reserve(tris.size() + std::size_t(extra));
  for (std::size_t i = 0; i < tris.size(); ++i) {
    const int pieces = 1 + int(extra_of(lo, i));
    if (pieces > 1)
      cut(tris[i], std::uint32_t(i), pieces, out);
    else
      out.push_back({tris[i].bounds(), std::uint32_t(i)});
  }
  return out;
}

}  // namespace epobvh
