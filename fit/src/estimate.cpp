// The Ceres estimate of m ≈ [c0 +] k * ((1 - alpha) * SAH + alpha * EPO) with k >= 0 and
// 0 <= alpha <= 1 as parameter bounds.

#include "estimate.h"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

namespace epobvh::fit_detail {
namespace {

// The solver works on SAH, EPO scaled by one common factor (alpha is invariant only under a
// common scale) and m by another, so that k and the residuals are O(1) whatever the cost units.
struct Scaled {
  std::vector<double> sah, epo, m, sqrt_w;
  double s_x = 1, s_m = 1;
};

Scaled scaled(std::span<const FitRow> rows) {
  Scaled s;
  double xx = 0, mm = 0;
  for (const FitRow& r : rows) {
    xx += r.sah * r.sah + r.epo * r.epo;
    mm += r.m * r.m;
  }
  const double n = double(rows.size());
  s.s_x = std::sqrt(xx / (2 * n));
  s.s_m = std::sqrt(mm / n);
  for (const FitRow& r : rows) {
    s.sah.push_back(r.sah / s.s_x);
    s.epo.push_back(r.epo / s.s_x);
    s.m.push_back(r.m / s.s_m);
    s.sqrt_w.push_back(std::sqrt(r.weight));
  }
  return s;
}

struct Residual {
  double sah, epo, m, sqrt_w;
  template <typename T>
  bool operator()(const T* k, const T* alpha, const T* c0, T* r) const {
    r[0] = sqrt_w * (c0[0] + k[0] * ((1.0 - alpha[0]) * sah + alpha[0] * epo) - m);
    return true;
  }
};

// Start from the unconstrained linear least squares m = a*SAH + b*EPO [+ c] (k = a + b,
// alpha = b / (a + b)) projected into the bounds: for plain least squares the bounded problem is
// a convex quadratic program in (a, b), so Ceres then only has to walk to the active bound.
void initial_guess(const Scaled& s, bool intercept, double& k, double& alpha, double& c0) {
  const Eigen::Index n = Eigen::Index(s.m.size()), q = intercept ? 3 : 2;
  Eigen::MatrixXd x(n, q);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::size_t j = std::size_t(i);
    x(i, 0) = s.sqrt_w[j] * s.sah[j];
    x(i, 1) = s.sqrt_w[j] * s.epo[j];
    if (intercept) x(i, 2) = s.sqrt_w[j];
    y(i) = s.sqrt_w[j] * s.m[j];
  }
  const Eigen::VectorXd beta = x.colPivHouseholderQr().solve(y);
  k = beta(0) + beta(1);
  c0 = intercept ? beta(2) : 0.0;
  if (k > 1e-6) {
    alpha = std::clamp(beta(1) / k, 0.0, 1.0);
    return;
  }
  // m falls as the predictor grows: k ends on its bound. Start inside, where alpha still acts.
  k = 1e-3;
  alpha = 0.5;
}

std::unique_ptr<ceres::LossFunction> make_loss(FitLoss loss, double scale) {
  switch (loss) {
    case FitLoss::huber:
      return std::make_unique<ceres::HuberLoss>(scale);
    case FitLoss::cauchy:
      return std::make_unique<ceres::CauchyLoss>(scale);
    case FitLoss::none:
      break;
  }
  return nullptr;
}

// Diagonal of the covariance of the free parameters, scaled by sigma^2 = 2 * cost / (n - p)
// (SSR / (n - p) without a robust loss): Ceres assumes unit-variance residuals.
void standard_errors(ceres::Problem& problem, const std::vector<double*>& free, double sigma2,
                     std::vector<double>& se) {
  ceres::Covariance::Options options;
  options.algorithm_type = ceres::DENSE_SVD;
  options.num_threads = 1;
  ceres::Covariance covariance(options);
  std::vector<const double*> blocks(free.begin(), free.end());
  se.assign(free.size(), fit_nan);
  if (free.empty() || !covariance.Compute(blocks, &problem)) return;
  for (std::size_t i = 0; i < free.size(); ++i) {
    double var = 0;
    if (covariance.GetCovarianceBlock(free[i], free[i], &var)) se[i] = std::sqrt(var * sigma2);
  }
}

ceres::Solver::Summary solve(ceres::Problem& problem, int max_iterations) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.num_threads = 1;
  options.max_num_iterations = max_iterations;
  // Tiny problems: solve to machine precision so that the result matches the closed form.
  options.function_tolerance = 1e-16;
  options.parameter_tolerance = 1e-16;
  options.gradient_tolerance = 1e-16;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (!summary.IsSolutionUsable())
    throw std::runtime_error(fmt::format("fit: Ceres failed: {}", summary.message));
  return summary;
}

bool on_alpha_bound(double alpha) { return alpha <= 1e-9 || alpha >= 1 - 1e-9; }

// k <= 1e-9 in the scaled units, where k is O(1).
bool on_k_bound(double k) { return k <= 1e-9; }

// The parameters held constant on their bound. alpha is also held when k = 0 (it does not act).
struct ActiveSet {
  bool k = false, alpha = false;
};

// Holds k and alpha where they reached a bound, set to the bound exactly. True if any is new.
bool hold_reached_bounds(ceres::Problem& problem, double& k, double& alpha, ActiveSet& held) {
  bool newly = false;
  if (!held.k && on_k_bound(k)) {
    k = 0;
    held.k = newly = true;
    problem.SetParameterBlockConstant(&k);
  }
  if (!held.alpha && (held.k || on_alpha_bound(alpha))) {
    if (on_alpha_bound(alpha)) alpha = alpha < 0.5 ? 0 : 1;
    held.alpha = newly = true;
    problem.SetParameterBlockConstant(&alpha);
  }
  return newly;
}

// d cost / d x at the current point, x held or not.
double gradient(ceres::Problem& problem, double* x) {
  const bool held = problem.IsParameterBlockConstant(x);
  problem.SetParameterBlockVariable(x);
  ceres::Problem::EvaluateOptions options;
  options.parameter_blocks = {x};
  std::vector<double> g;
  problem.Evaluate(options, nullptr, nullptr, &g, nullptr);
  if (held) problem.SetParameterBlockConstant(x);
  return g[0];
}

// A held parameter whose gradient points into the box only touched its bound on the way to the
// optimum: release everything held (the bounded solve that follows sorts it out).
bool release_wrongly_held(ceres::Problem& problem, double& k, double& alpha, ActiveSet& held) {
  constexpr double tolerance = 1e-12;
  bool wrong = held.k && gradient(problem, &k) < -tolerance;
  if (held.alpha && !held.k) {
    const double g = gradient(problem, &alpha);
    wrong = alpha == 0 ? g < -tolerance : g > tolerance;
  }
  if (!wrong) return false;
  if (held.k) problem.SetParameterBlockVariable(&k);
  if (held.alpha) problem.SetParameterBlockVariable(&alpha);
  held = {};
  return true;
}

// Ceres' bounded Levenberg-Marquardt projects its steps on the box and then creeps along an
// active bound (a hundred iterations and more). So: a few bounded iterations to find the active
// bounds, hold them and solve for the rest (exact in a few steps), then check the held ones
// against the sign of their gradient (the KKT condition) and release them if they were wrong.
ceres::Solver::Summary solve_bounded(ceres::Problem& problem, double& k, double& alpha,
                                     ActiveSet& held, int& iterations) {
  ceres::Solver::Summary summary;
  for (int round = 0; round < 4; ++round) {
    summary = solve(problem, round == 0 ? 10 : 200);
    iterations += int(summary.iterations.size());
    const bool newly = hold_reached_bounds(problem, k, alpha, held);
    if (!newly && summary.termination_type == ceres::CONVERGENCE) break;
  }
  if (release_wrongly_held(problem, k, alpha, held)) {
    summary = solve(problem, 200);
    iterations += int(summary.iterations.size());
    hold_reached_bounds(problem, k, alpha, held);
  }
  return summary;
}

}  // namespace

Estimate estimate(std::span<const FitRow> rows, bool intercept, FitLoss loss, double loss_scale,
                  bool covariance) {
  const Scaled s = scaled(rows);
  double k = 0, alpha = 0, c0 = 0;
  initial_guess(s, intercept, k, alpha, c0);

  std::unique_ptr<ceres::LossFunction> loss_function = make_loss(loss, loss_scale / s.s_m);
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (std::size_t i = 0; i < s.m.size(); ++i)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Residual, 1, 1, 1, 1>(
                                 new Residual{s.sah[i], s.epo[i], s.m[i], s.sqrt_w[i]}),
                             loss_function.get(), &k, &alpha, &c0);
  problem.SetParameterLowerBound(&k, 0, 0.0);
  problem.SetParameterLowerBound(&alpha, 0, 0.0);
  problem.SetParameterUpperBound(&alpha, 0, 1.0);
  if (!intercept) problem.SetParameterBlockConstant(&c0);

  ActiveSet held;
  Estimate e;
  const ceres::Solver::Summary summary = solve_bounded(problem, k, alpha, held, e.iterations);
  e.k_at_bound = held.k;
  e.alpha_at_bound = on_alpha_bound(alpha);
  e.k = k * s.s_m / s.s_x;
  e.alpha = alpha;
  e.c0 = c0 * s.s_m;
  if (!covariance) return e;

  // A parameter on its bound stays held there: its covariance would describe an unconstrained
  // optimum that does not exist. With k = 0, alpha does not act and is held too.
  std::vector<double*> free;
  if (!held.k) free.push_back(&k);
  if (!held.alpha) free.push_back(&alpha);
  if (intercept) free.push_back(&c0);
  const std::size_t p = intercept ? 3 : 2;
  const double sigma2 = 2 * summary.final_cost / double(rows.size() - p);
  std::vector<double> se;
  standard_errors(problem, free, sigma2, se);
  for (std::size_t i = 0; i < free.size(); ++i) {
    if (free[i] == &k) e.k_se = se[i] * s.s_m / s.s_x;
    if (free[i] == &alpha) e.alpha_se = se[i];
    if (free[i] == &c0) e.c0_se = se[i] * s.s_m;
  }
  return e;
}

double automatic_loss_scale(std::span<const FitRow> rows, bool intercept, FitLoss loss) {
  const Estimate ls = estimate(rows, intercept, FitLoss::none, 0, false);
  std::vector<double> residual;
  for (const FitRow& r : rows)
    residual.push_back(std::sqrt(r.weight) * (r.m - predict(ls, r.sah, r.epo)));
  auto median = [](std::vector<double> v) {
    const std::size_t h = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(h), v.end());
    const double upper = v[h];
    if (v.size() % 2) return upper;
    return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + std::ptrdiff_t(h)));
  };
  const double centre = median(residual);
  std::vector<double> deviation;
  for (double r : residual) deviation.push_back(std::abs(r - centre));
  double sigma = 1.4826 * median(deviation);
  if (!(sigma > 0)) {
    // More than half the trees are fitted exactly: fall back to the residual RMS, or to the
    // scale of m for an exact fit (then every scale gives the same estimate).
    double ssr = 0, mm = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      ssr += residual[i] * residual[i];
      mm += rows[i].m * rows[i].m;
    }
    sigma = ssr > 0 ? std::sqrt(ssr / double(rows.size())) : std::sqrt(mm / double(rows.size()));
  }
  return (loss == FitLoss::huber ? 1.345 : 2.3849) * sigma;
}

}  // namespace epobvh::fit_detail
