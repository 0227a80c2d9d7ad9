#pragma once
// Internals of the fit shared by its source files: the population checks, the Ceres estimate of
// one model and the automatic robust scale.

#include <span>

#include "epobvh/fit/fit.h"

namespace epobvh::fit_detail {

// Throws InputError when `rows` cannot determine the model (see fit_alpha).
void check_population(std::span<const FitRow> rows, bool intercept);

struct Estimate {
  double k = 0, alpha = 0, c0 = 0;
  double k_se = fit_nan, alpha_se = fit_nan, c0_se = fit_nan;
  bool k_at_bound = false, alpha_at_bound = false;
  int iterations = 0;
};

// The bounded (robust) least-squares estimate of m ≈ [c0 +] k * p on checked rows. loss_scale is
// in units of m. Standard errors only with `covariance`.
Estimate estimate(std::span<const FitRow> rows, bool intercept, FitLoss loss, double loss_scale,
                  bool covariance);

// The scale a robust loss starts at when FitOptions::loss_scale is 0: the usual tuning constant
// (95% efficiency under Gaussian noise) times the normalised median absolute deviation of the
// least-squares residuals.
double automatic_loss_scale(std::span<const FitRow> rows, bool intercept, FitLoss loss);

inline double predict(const Estimate& e, double sah, double epo) {
  return e.c0 + e.k * ((1 - e.alpha) * sah + e.alpha * epo);
}

}  // namespace epobvh::fit_detail
