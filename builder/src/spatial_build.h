#pragma once
// The reference cap of the builders with spatial splits (`sbvh`, `epo --spatial-splits`).

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "epobvh/builder/spatial_search.h"
#include "epobvh/core/bvh.h"

namespace epobvh::detail {

// The price of an added reference in the cost's units: `price` (BuildOptions::spatial_price)
// times c_i A(root) / N, the cost of one triangle test spread over the root box per triangle, so
// that one price means the same on scenes of any size and scale.
inline double absolute_price(double price, double c_i, double root_area, std::size_t triangles) {
  return price * c_i * root_area / double(std::max<std::size_t>(1, triangles));
}

// build(price, log) builds a tree at an absolute reference price. A tree with more than
// `allowance` references beyond `start` is built again at the price where the spatial splits it
// took, in order of their gain per reference, first exceed kAim of the allowance (and at least
// 1.25 times the last price): the splits that paid least go first. Aiming below the allowance
// leaves room for the splits a changed tree takes instead, so a second build is usually the last.
// Each build is deterministic, so the result is too; after kTries builds the price becomes
// infinite, which no tree can exceed.
template <typename Build>
Bvh capped_spatial_build(double price, double allowance, std::size_t start, Build&& build,
                         int* builds = nullptr, double* final_price = nullptr) {
  constexpr int kTries = 8;
  constexpr double kAim = 0.9;
  for (int attempt = 1;; ++attempt) {
    SpatialLog log;
    Bvh bvh = build(price, &log);
    const double spent = double(bvh.refs.size()) - double(start);
    if (spent <= allowance || std::isinf(price)) {
      if (builds) *builds = attempt;
      if (final_price) *final_price = price;
      return bvh;
    }
    double next = INFINITY, taken = 0;
    for (const SpatialLog::Entry& e : log.sorted()) {
      taken += e.added;
      if (taken > kAim * allowance) {
        next = e.gain_per_ref;
        break;
      }
    }
    const double least = price > 0 ? 1.25 * price : next;
    price = attempt + 1 >= kTries ? INFINITY : std::max(next, least);
  }
}

}  // namespace epobvh::detail
