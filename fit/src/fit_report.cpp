#include <fmt/format.h>

#include <cmath>
#include <string>

#include "epobvh/fit/fit.h"

namespace epobvh {
namespace {

std::string with_se(double value, double se) {
  return std::isnan(se) ? fmt::format("{:.6g} (no SE)", value)
                        : fmt::format("{:.6g} ± {:.3g}", value, se);
}

std::string correlation_text(const Correlation& c) {
  return fmt::format("Pearson {:.4f}, Spearman {:.4f}", c.pearson, c.spearman);
}

std::string model_text(const ModelFit& f) {
  std::string terms;
  for (const std::string& t : f.term_names) terms += " + b_" + t + "*" + t;
  std::string s = fmt::format(
      "{}{}\n",
      f.intercept ? "m = c0 + k*((1-alpha)*SAH + alpha*EPO)" : "m = k*((1-alpha)*SAH + alpha*EPO)",
      terms);
  if (f.alpha_fixed)
    s += fmt::format("  alpha = {:.6g} (held)\n", f.alpha);
  else
    s += fmt::format("  alpha = {}{}\n", with_se(f.alpha, f.alpha_se),
                     f.alpha_at_bound ? fmt::format("  [on the bound {}]", f.alpha < 0.5 ? 0 : 1)
                                      : std::string());
  s += fmt::format("  k     = {}{}\n", with_se(f.k, f.k_se),
                   f.k_at_bound ? "  [on the bound 0: the predictor explains nothing]" : "");
  if (f.intercept) s += fmt::format("  c0    = {}\n", with_se(f.c0, f.c0_se));
  for (std::size_t j = 0; j < f.terms.size(); ++j)
    s += fmt::format("  b_{} = {}\n", f.term_names[j], with_se(f.terms[j], f.terms_se[j]));
  if (f.loss_scale > 0) s += fmt::format("  robust loss scale {:.4g}\n", f.loss_scale);
  s += fmt::format("  R² {:.4f}, adjusted R² {:.4f}, sigma {:.4g}, AICc {:.4g}, BIC {:.4g}\n", f.r2,
                   f.adjusted_r2, f.sigma, f.aicc, f.bic);
  s += fmt::format("  m vs predictor: {}\n", correlation_text(f.predictor));
  if (f.loo_note.empty())
    s += fmt::format("  leave-one-out: RMSE {:.4g}, mean relative error {:.2f}%\n", f.loo_rmse,
                     100 * f.loo_mean_relative_error);
  else
    s += fmt::format("  {}\n", f.loo_note);
  return s;
}

}  // namespace

std::string fit_report_text(const FitResult& r) {
  std::string s = fmt::format("fit of {} trees, loss {}\n", r.rows, to_string(r.loss));
  s += fmt::format("m vs SAH: {}\n", correlation_text(r.sah));
  s += fmt::format("m vs EPO: {}\n", correlation_text(r.epo));
  s += model_text(r.proportional);
  if (r.has_intercept_model) {
    s += model_text(r.intercept);
    s += fmt::format("preferred: {}\n", r.preference);
  }
  return s;
}

}  // namespace epobvh
