#pragma once
// Internals of the fit shared by its source files: the population checks, the Ceres estimate of
// one model and the automatic robust scale.

#include <span>

#include "epobvh/fit/fit.h"

namespace epobvh::fit_detail {

// Throws InputError when `rows` cannot determine the model (see fit_alpha).
// `terms`: the number of extra terms every row must hold; `fixed_alpha`: alpha is held there (NaN:
// fitted).
void check_population(std::span<const FitRow> rows, bool intercept, std::size_t terms = 0,
                      double fixed_alpha = fit_nan);

struct Estimate {
  double k = 0, alpha = 0, c0 = 0;
  double k_se = fit_nan, alpha_se = fit_nan, c0_se = fit_nan;
  std::vector<double> b, b_se;  // the extra terms' coefficients
  bool k_at_bound = false, alpha_at_bound = false;
  int iterations = 0;
};

// The model's shape: the intercept, and alpha held at a value (NaN: fitted). The rows' terms
// are its extra terms.
struct ModelShape {
  bool intercept = false;
  double fixed_alpha = fit_nan;
  bool alpha_fixed() const { return fixed_alpha == fixed_alpha; }
};

// The bounded (robust) least-squares estimate of m ≈ [c0 +] k * p + sum b_j x_j on checked rows.
// loss_scale is in units of m. Standard errors only with `covariance`.
Estimate estimate(std::span<const FitRow> rows, const ModelShape& shape, FitLoss loss,
                  double loss_scale, bool covariance);

// The scale a robust loss starts at when FitOptions::loss_scale is 0: the usual tuning constant
// (95% efficiency under Gaussian noise) times the normalised median absolute deviation of the
// least-squares residuals.
double automatic_loss_scale(std::span<const FitRow> rows, const ModelShape& shape, FitLoss loss);

inline double predict(const Estimate& e, const FitRow& r) {
  double m = e.c0 + e.k * ((1 - e.alpha) * r.sah + e.alpha * r.epo);
  for (std::size_t j = 0; j < e.b.size(); ++j) m += e.b[j] * r.terms[j];
  return m;
}

}  // namespace epobvh::fit_detail
