#include <fmt/format.h>

#include <chrono>

#include "epobvh/core/error.h"
#include "epobvh/metrics/predictor.h"

namespace epobvh {

double predictor(double sah, double epo, double alpha) {
  if (!(alpha >= 0.0 && alpha <= 1.0))
    throw InputError(fmt::format("--alpha: {} is not in [0, 1]", alpha));
  return (1.0 - alpha) * sah + alpha * epo;
}

MetricsReport metrics_report(const Bvh& bvh, const std::vector<Triangle>& triangles,
                             const MetricsOptions& options) {
  using clock = std::chrono::steady_clock;
  MetricsReport r;
  r.alpha = options.alpha;
  predictor(0, 0, options.alpha);  // reject a bad alpha before the expensive part
  const auto t0 = clock::now();
  r.stats = tree_stats(bvh, options.cost);
  const auto t1 = clock::now();
  r.epo = epo(bvh, triangles, {options.cost, options.worst, options.worst_triangles});
  const auto t2 = clock::now();
  r.predictor = predictor(r.stats.sah, r.epo.epo, options.alpha);
  r.sah_seconds = std::chrono::duration<double>(t1 - t0).count();
  r.epo_seconds = std::chrono::duration<double>(t2 - t1).count();
  return r;
}

}  // namespace epobvh
