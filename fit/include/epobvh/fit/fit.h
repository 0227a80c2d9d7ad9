#pragma once
// Fitting the scene-dependent weight alpha of the predictor p = (1 - alpha) * SAH + alpha * EPO
// (Aila, Karras & Laine, HPG 2013) to measured traversal cost m over a population of trees of
// one scene and one ray type: m ≈ k * p, and the variant with an intercept m ≈ c0 + k * p.
// The model, the standard errors and the model comparison are described in docs/fit.md.

#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace epobvh {

// One tree of the population: its SAH, its EPO and its measured cost per ray m, and the values
// of the model's extra terms (FitOptions::terms), if any.
struct FitRow {
  double sah = 0, epo = 0, m = 0;
  // Relative precision of m (e.g. 1 / variance of the mean); residuals are scaled by sqrt(weight).
  double weight = 1;
  // Names the tree in error messages and reports (e.g. "sweep_sah/max_leaf=4").
  std::string label;
  std::vector<double> terms = {};
  // The tree references some triangle more than once (spatial splits): its own cluster.
  bool split_references = false;
};

enum class FitLoss { none, huber, cauchy };

struct FitOptions {
  FitLoss loss = FitLoss::none;
  // Residual size where the robust loss starts to discount, in units of m. 0: automatic, from the
  // median absolute deviation of the least-squares residuals (docs/fit.md).
  double loss_scale = 0;
  // Also fit m ≈ c0 + k * p and compare the two models.
  bool with_intercept = true;
  // Leave-one-out prediction error (one refit per tree).
  bool leave_one_out = true;
  // Extra terms of the model, m ≈ [c0 +] k * p + sum_j b_j * x_j, by name (e.g. results
  // columns: "lcv"); every row holds their values in FitRow::terms. The b_j are unbounded.
  std::vector<std::string> terms = {};
  // alpha held at this value instead of fitted (0: SAH alone); NaN: fitted.
  double fixed_alpha = std::numeric_limits<double>::quiet_NaN();
};

inline constexpr double fit_nan = std::numeric_limits<double>::quiet_NaN();

struct Correlation {
  double pearson = fit_nan;
  double spearman = fit_nan;  // ties get average ranks
};

// One fitted model. Standard errors are NaN where they are not meaningful: for a parameter on a
// bound, and for alpha when k sits on its bound (then alpha does not change the prediction).
struct ModelFit {
  bool intercept = false;
  // k, alpha (unless fixed), c0 (with the intercept) and one per extra term
  std::size_t parameters = 0;
  bool alpha_fixed = false;
  double alpha = 0, k = 0, c0 = 0;
  double alpha_se = fit_nan, k_se = fit_nan, c0_se = fit_nan;
  std::vector<std::string> term_names;  // FitOptions::terms
  std::vector<double> terms, terms_se;  // b_j and their standard errors
  bool alpha_at_bound = false;          // alpha == 0 or alpha == 1
  bool k_at_bound = false;              // k == 0
  double loss_scale = 0;  // the robust scale used, in units of m; 0 without a robust loss
  double ssr = 0;         // weighted sum of squared residuals
  double sigma = 0;       // sqrt(ssr / (n - parameters))
  double r2 = 0, adjusted_r2 = 0;
  double aicc = 0, bic = 0;  // Gaussian, from ssr; see docs/fit.md
  Correlation predictor;     // of m with (1 - alpha) * SAH + alpha * EPO
  double loo_rmse = fit_nan, loo_mean_relative_error = fit_nan;
  std::string loo_note;  // why the leave-one-out figures are NaN, when they are
  int iterations = 0;    // Ceres iterations of the full fit
};

struct FitResult {
  std::size_t rows = 0;
  FitLoss loss = FitLoss::none;
  Correlation sah, epo;   // of m with SAH alone and with EPO alone
  ModelFit proportional;  // m ≈ k * p
  bool has_intercept_model = false;
  ModelFit intercept;  // m ≈ c0 + k * p, when has_intercept_model
  // The comparison (only with the intercept model): delta_aicc = AICc(proportional) -
  // AICc(intercept); the intercept model is preferred when delta_aicc > 2.
  double delta_aicc = fit_nan;
  bool intercept_preferred = false;
  std::string preference;  // one sentence: which model and why
};

// Fits both models (or only m ≈ k * p without options.with_intercept). Throws InputError for a
// population the model cannot be fitted to: fewer trees than parameters + 1, non-finite values or
// non-positive weights, all trees alike, m the same for every tree, SAH and EPO collinear.
FitResult fit_alpha(std::span<const FitRow> rows, const FitOptions& options = {});

// The same for one model, without the comparison.
ModelFit fit_model(std::span<const FitRow> rows, bool intercept, const FitOptions& options = {});

// A few lines for people: both models, their figures and the verdict.
std::string fit_report_text(const FitResult& result);

const char* to_string(FitLoss loss);

}  // namespace epobvh
