#pragma once
// How far alpha moves when the population of trees is drawn again: a percentile bootstrap over
// trees (Efron and Tibshirani, "An Introduction to the Bootstrap", ch. 13). The standard error of
// fit_alpha assumes the model is right and its residuals independent; the bootstrap asks instead
// how much alpha depends on which trees happen to be in the grid (docs/fit.md).

#include <cstddef>
#include <cstdint>
#include <span>

#include "epobvh/fit/fit.h"

namespace epobvh {

struct BootstrapOptions {
  std::size_t resamples = 1000;
  double level = 0.95;  // the interval's coverage
  std::uint64_t seed = 1;
};

struct BootstrapInterval {
  double lo = fit_nan, hi = fit_nan;  // the (1 - level) / 2 and (1 + level) / 2 quantiles
  std::size_t resamples = 0;          // that could be fitted
  std::size_t unfitted = 0;           // resamples fit_model refused (e.g. one tree drawn n times)
};

// alpha of m ≈ k p over `resamples` draws of rows.size() trees with replacement. The draws
// depend only on the seed, so the interval is the same on every run and thread count. Throws
// InputError when fewer than half of the resamples can be fitted.
BootstrapInterval bootstrap_alpha(std::span<const FitRow> rows,
                                  const BootstrapOptions& options = {});

}  // namespace epobvh
