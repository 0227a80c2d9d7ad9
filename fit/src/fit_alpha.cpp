// The two models, their goodness of fit and leave-one-out error, and which explains m better.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "epobvh/core/error.h"
#include "epobvh/fit/correlation.h"
#include "epobvh/fit/fit.h"
#include "estimate.h"

namespace epobvh {
namespace {

using fit_detail::Estimate;
using fit_detail::ModelShape;

void check_options(const FitOptions& options) {
  if (!(options.loss_scale >= 0) || !std::isfinite(options.loss_scale))
    throw InputError(fmt::format(
        "fit: loss_scale is {}; it must be > 0, or 0 for the automatic scale", options.loss_scale));
  if (!std::isnan(options.fixed_alpha) && !(options.fixed_alpha >= 0 && options.fixed_alpha <= 1))
    throw InputError(
        fmt::format("fit: fixed_alpha is {}; it must be in [0, 1]", options.fixed_alpha));
}

std::vector<double> predictor(std::span<const FitRow> rows, double alpha) {
  std::vector<double> p;
  for (const FitRow& r : rows) p.push_back((1 - alpha) * r.sah + alpha * r.epo);
  return p;
}

std::vector<double> column_m(std::span<const FitRow> rows) {
  std::vector<double> m;
  for (const FitRow& r : rows) m.push_back(r.m);
  return m;
}

Correlation correlation(std::span<const double> x, std::span<const double> m) {
  return {pearson(x, m), spearman(x, m)};
}

// Goodness of fit and the Gaussian information criteria. K = parameters + 1 counts the residual
// variance as well (Burnham & Anderson); AICc is +inf when n <= K + 1 (too few trees to judge).
void goodness(std::span<const FitRow> rows, const Estimate& e, ModelFit& f) {
  const double n = double(rows.size()), p = double(f.parameters);
  double sw = 0, swm = 0;
  for (const FitRow& r : rows) {
    sw += r.weight;
    swm += r.weight * r.m;
  }
  const double mean = swm / sw;
  double ssr = 0, sst = 0;
  for (const FitRow& r : rows) {
    const double e_i = r.m - fit_detail::predict(e, r);
    ssr += r.weight * e_i * e_i;
    sst += r.weight * (r.m - mean) * (r.m - mean);
  }
  f.ssr = ssr;
  f.sigma = std::sqrt(ssr / (n - p));
  f.r2 = 1 - ssr / sst;
  f.adjusted_r2 = 1 - (1 - f.r2) * (n - 1) / (n - p);
  const double big_k = p + 1;
  const double log_likelihood_term = n * std::log(ssr / n);
  f.aicc = n > big_k + 1
               ? log_likelihood_term + 2 * big_k + 2 * big_k * (big_k + 1) / (n - big_k - 1)
               : std::numeric_limits<double>::infinity();
  f.bic = log_likelihood_term + big_k * std::log(n);
  const std::vector<double> m = column_m(rows), x = predictor(rows, f.alpha);
  f.predictor = correlation(x, m);
}

// Refit without each tree in turn (same model, same robust scale) and predict it.
void leave_one_out(std::span<const FitRow> rows, const ModelShape& shape, FitLoss loss,
                   double scale, ModelFit& f) {
  if (rows.size() < f.parameters + 2) {
    f.loo_note =
        fmt::format("leave-one-out needs at least {} trees, got {}", f.parameters + 2, rows.size());
    return;
  }
  double sse = 0, relative = 0;
  std::vector<FitRow> subset;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    subset.assign(rows.begin(), rows.begin() + std::ptrdiff_t(i));
    subset.insert(subset.end(), rows.begin() + std::ptrdiff_t(i) + 1, rows.end());
    Estimate e;
    try {
      fit_detail::check_population(subset, shape.intercept, f.terms.size(), shape.fixed_alpha);
      e = fit_detail::estimate(subset, shape, loss, scale, false);
    } catch (const InputError& error) {
      f.loo_note = fmt::format("leave-one-out: without row {}: {}", i + 1, error.what());
      return;
    }
    const double err = rows[i].m - fit_detail::predict(e, rows[i]);
    sse += err * err;
    relative += std::abs(err) / std::abs(rows[i].m);
  }
  const double n = double(rows.size());
  f.loo_rmse = std::sqrt(sse / n);
  f.loo_mean_relative_error = relative / n;  // inf or NaN if some m is 0: undefined then
}

std::string preference(const FitResult& r) {
  const ModelFit &a = r.proportional, &b = r.intercept;
  const std::string loo =
      fmt::format("LOO RMSE {:.4g} (m = k*p) vs {:.4g} (m = c0 + k*p)", a.loo_rmse, b.loo_rmse);
  if (std::isnan(r.delta_aicc))
    return fmt::format("m = k*p (the simpler model): AICc cannot separate the models here; {}",
                       loo);
  if (r.intercept_preferred)
    return fmt::format("m = c0 + k*p: the intercept lowers AICc by {:.3g} (> 2); {}", r.delta_aicc,
                       loo);
  return fmt::format(
      "m = k*p: ΔAICc = AICc(k*p) - AICc(c0 + k*p) = {:+.3g}, the intercept needs > 2 to win; {}",
      r.delta_aicc, loo);
}

// A fit whose figures are not finite (values so large that their squares overflow) says
// nothing; it must be an error, not a report of -nan. AICc and BIC are -inf for an exact fit and
// AICc +inf for too few trees, which is their meaning, so they are not checked here.
void check_finite(std::span<const FitRow> rows, const ModelFit& f) {
  const std::pair<const char*, double> figures[] = {
      {"alpha", f.alpha}, {"k", f.k},         {"c0", f.intercept ? f.c0 : 0.0},
      {"SSR", f.ssr},     {"sigma", f.sigma}, {"R2", f.r2}};
  std::string bad;
  for (const auto& [name, value] : figures)
    if (!std::isfinite(value))
      bad += fmt::format("{}{} = {}", bad.empty() ? "" : ", ", name, value);
  if (bad.empty()) return;
  double largest = 0;
  for (const FitRow& r : rows)
    largest = std::max({largest, std::abs(r.sah), std::abs(r.epo), std::abs(r.m)});
  throw InputError(
      fmt::format("fit: m = {}k*p gives non-finite results ({}); the values, up to "
                  "{:g}, are beyond what the fit can handle",
                  f.intercept ? "c0 + " : "", bad, largest));
}

}  // namespace

const char* to_string(FitLoss loss) {
  switch (loss) {
    case FitLoss::huber:
      return "huber";
    case FitLoss::cauchy:
      return "cauchy";
    case FitLoss::none:
      break;
  }
  return "none";
}

ModelFit fit_model(std::span<const FitRow> rows, bool intercept, const FitOptions& options) {
  check_options(options);
  const ModelShape shape{intercept, options.fixed_alpha};
  fit_detail::check_population(rows, intercept, options.terms.size(), options.fixed_alpha);
  double scale = 0;
  if (options.loss != FitLoss::none)
    scale = options.loss_scale > 0 ? options.loss_scale
                                   : fit_detail::automatic_loss_scale(rows, shape, options.loss);
  const Estimate e = fit_detail::estimate(rows, shape, options.loss, scale, true);
  ModelFit f;
  f.intercept = intercept;
  f.alpha_fixed = shape.alpha_fixed();
  f.parameters = 1 + !f.alpha_fixed + intercept + options.terms.size();
  f.term_names = options.terms;
  f.terms = e.b;
  f.terms_se = e.b_se;
  f.alpha = e.alpha;
  f.k = e.k;
  f.c0 = e.c0;
  f.alpha_se = e.alpha_se;
  f.k_se = e.k_se;
  f.c0_se = e.c0_se;
  f.alpha_at_bound = e.alpha_at_bound;
  f.k_at_bound = e.k_at_bound;
  f.loss_scale = scale;
  f.iterations = e.iterations;
  goodness(rows, e, f);
  check_finite(rows, f);
  if (options.leave_one_out) leave_one_out(rows, shape, options.loss, scale, f);
  return f;
}

FitResult fit_alpha(std::span<const FitRow> rows, const FitOptions& options) {
  FitResult r;
  r.rows = rows.size();
  r.loss = options.loss;
  r.proportional = fit_model(rows, false, options);
  const std::vector<double> m = column_m(rows), sah = predictor(rows, 0), epo = predictor(rows, 1);
  r.sah = correlation(sah, m);
  r.epo = correlation(epo, m);
  if (!options.with_intercept) return r;
  r.has_intercept_model = true;
  r.intercept = fit_model(rows, true, options);
  // Both AICc infinite (too few trees) or both -inf (exact fits) leave the difference NaN.
  r.delta_aicc = r.proportional.aicc - r.intercept.aicc;
  r.intercept_preferred = r.delta_aicc > 2;
  r.preference = preference(r);
  return r;
}

}  // namespace epobvh
