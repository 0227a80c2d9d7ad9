#pragma once
// The predictor of measured ray cost (Aila, Karras and Laine 2013): p(alpha) = (1 - alpha) * SAH +
// alpha * EPO, and everything `epobvh metrics` reports about one tree.

#include <vector>

#include "epobvh/core/bvh.h"
#include "epobvh/core/triangle.h"
#include "epobvh/metrics/epo.h"
#include "epobvh/metrics/sah.h"

namespace epobvh {

// The default --alpha: tinybvh's default weight (docs/metrics.md). The right value depends on the
// scene and the ray distribution; `epobvh fit` estimates it from measured costs.
inline constexpr double default_alpha = 0.71;

// Throws InputError naming --alpha unless 0 <= alpha <= 1.
double predictor(double sah, double epo, double alpha);

struct MetricsOptions {
  CostConstants cost;  // --ct, --ci
  double alpha = default_alpha;
  std::size_t worst = 10;           // EpoOptions::worst
  std::size_t worst_triangles = 8;  // EpoOptions::worst_triangles
};

struct MetricsReport {
  TreeStats stats;  // SAH and the counts
  EpoResult epo;    // EPO, its split into inner nodes and leaves, by depth, the worst nodes
  double alpha = default_alpha;
  double predictor = 0;  // p(alpha)
  double sah_seconds = 0, epo_seconds = 0;
};

// SAH, EPO and p(alpha) of `bvh` over `triangles`, under the caller's ThreadLimit. Throws
// InputError for a bad alpha or a tree that does not fit the triangles.
MetricsReport metrics_report(const Bvh& bvh, const std::vector<Triangle>& triangles,
                             const MetricsOptions& options = {});

}  // namespace epobvh
