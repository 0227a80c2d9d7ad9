// The Ceres estimate of m ≈ [c0 +] k * ((1 - alpha) * SAH + alpha * EPO) [+ sum b_j x_j] with
// k >= 0 and 0 <= alpha <= 1 as parameter bounds (alpha possibly held at a given value).

#include "estimate.h"

#include <ceres/ceres.h>
#include <fmt/format.h>
#include <glog/logging.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

namespace epobvh::fit_detail {
namespace {

// The solver works on SAH, EPO scaled by one common factor (alpha is invariant only under a
// common scale), m by another and each extra term by its own, so that k, the b_j and the
// residuals are O(1) whatever the units.
struct Scaled {
  std::vector<double> sah, epo, m, sqrt_w;
  std::vector<std::vector<double>> terms;  // per row
  double s_x = 1, s_m = 1;
  std::vector<double> s_t;  // per term
};

Scaled scaled(std::span<const FitRow> rows) {
  Scaled s;
  const std::size_t terms = rows.front().terms.size();
  double xx = 0, mm = 0;
  std::vector<double> tt(terms, 0.0);
  for (const FitRow& r : rows) {
    xx += r.sah * r.sah + r.epo * r.epo;
    mm += r.m * r.m;
    for (std::size_t j = 0; j < terms; ++j) tt[j] += r.terms[j] * r.terms[j];
  }
  const double n = double(rows.size());
  s.s_x = std::sqrt(xx / (2 * n));
  s.s_m = std::sqrt(mm / n);
  for (double t : tt) s.s_t.push_back(t > 0 ? std::sqrt(t / n) : 1.0);
  for (const FitRow& r : rows) {
    s.sah.push_back(r.sah / s.s_x);
    s.epo.push_back(r.epo / s.s_x);
    s.m.push_back(r.m / s.s_m);
    s.sqrt_w.push_back(std::sqrt(r.weight));
    std::vector<double> x;
    for (std::size_t j = 0; j < terms; ++j) x.push_back(r.terms[j] / s.s_t[j]);
    s.terms.push_back(std::move(x));
  }
  return s;
}

// sqrt(w) (c0 + k ((1 - alpha) SAH + alpha EPO) + sum b_j x_j - m) over the parameter blocks k,
// alpha, c0 and, with terms, b. Analytic: the model is linear in all but the product k alpha.
class Residual : public ceres::CostFunction {
 public:
  Residual(double sah, double epo, double m, double sqrt_w, std::vector<double> terms)
      : sah_(sah), epo_(epo), m_(m), sqrt_w_(sqrt_w), x_(std::move(terms)) {
    set_num_residuals(1);
    *mutable_parameter_block_sizes() = {1, 1, 1};
    if (!x_.empty()) mutable_parameter_block_sizes()->push_back(int(x_.size()));
  }

  bool Evaluate(double const* const* p, double* r, double** jacobian) const override {
    const double k = p[0][0], alpha = p[1][0], c0 = p[2][0];
    const double predictor = (1.0 - alpha) * sah_ + alpha * epo_;
    double model = c0 + k * predictor;
    for (std::size_t j = 0; j < x_.size(); ++j) model += p[3][j] * x_[j];
    r[0] = sqrt_w_ * (model - m_);
    if (!jacobian) return true;
    if (jacobian[0]) jacobian[0][0] = sqrt_w_ * predictor;
    if (jacobian[1]) jacobian[1][0] = sqrt_w_ * (k * (epo_ - sah_));
    if (jacobian[2]) jacobian[2][0] = sqrt_w_;
    if (!x_.empty() && jacobian[3])
      for (std::size_t j = 0; j < x_.size(); ++j) jacobian[3][j] = sqrt_w_ * x_[j];
    return true;
  }

 private:
  double sah_, epo_, m_, sqrt_w_;
  std::vector<double> x_;
};

struct Parameters {
  double k = 0, alpha = 0, c0 = 0;
  std::vector<double> b;
};

// Start from the unconstrained linear least squares m = a*SAH + b*EPO [+ c] [+ terms] (k = a + b,
// alpha = b / (a + b); with alpha held, m = k*p [+ ...]) projected into the bounds: for plain
// least squares the bounded problem is a convex quadratic program in (a, b), so Ceres then only
// has to walk to the active bound.
Parameters initial_guess(const Scaled& s, const ModelShape& shape) {
  const bool fixed = shape.alpha_fixed();
  const Eigen::Index n = Eigen::Index(s.m.size()), lead = fixed ? 1 : 2;
  const Eigen::Index terms = Eigen::Index(s.s_t.size()), first_term = lead + shape.intercept;
  Eigen::MatrixXd x(n, first_term + terms);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::size_t j = std::size_t(i);
    const double w = s.sqrt_w[j];
    if (fixed) {
      x(i, 0) = w * ((1 - shape.fixed_alpha) * s.sah[j] + shape.fixed_alpha * s.epo[j]);
    } else {
      x(i, 0) = w * s.sah[j];
      x(i, 1) = w * s.epo[j];
    }
    if (shape.intercept) x(i, lead) = w;
    for (Eigen::Index t = 0; t < terms; ++t) x(i, first_term + t) = w * s.terms[j][std::size_t(t)];
    y(i) = w * s.m[j];
  }
  const Eigen::VectorXd beta = x.colPivHouseholderQr().solve(y);
  Parameters p;
  p.k = fixed ? beta(0) : beta(0) + beta(1);
  p.alpha = fixed ? shape.fixed_alpha : 0.0;
  p.c0 = shape.intercept ? beta(lead) : 0.0;
  for (Eigen::Index t = 0; t < terms; ++t) p.b.push_back(beta(first_term + t));
  if (p.k > 1e-6) {
    if (!fixed) p.alpha = std::clamp(beta(1) / p.k, 0.0, 1.0);
    return p;
  }
  // m falls as the predictor grows: k ends on its bound. Start inside, where alpha still acts.
  p.k = 1e-3;
  if (!fixed) p.alpha = 0.5;
  return p;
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

// Standard errors of the free parameter blocks (each block's diagonal; empty where the
// covariance cannot be computed), scaled by sigma^2 = 2 * cost / (n - p) (SSR / (n - p) without a
// robust loss): Ceres assumes unit-variance residuals.
std::vector<std::vector<double>> standard_errors(ceres::Problem& problem,
                                                 const std::vector<double*>& free, double sigma2) {
  ceres::Covariance::Options options;
  options.algorithm_type = ceres::DENSE_SVD;
  options.num_threads = 1;
  ceres::Covariance covariance(options);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (double* b : free) pairs.emplace_back(b, b);
  std::vector<std::vector<double>> se(free.size());
  if (free.empty() || !covariance.Compute(pairs, &problem)) return se;
  for (std::size_t i = 0; i < free.size(); ++i) {
    const int size = problem.ParameterBlockSize(free[i]);
    std::vector<double> block(std::size_t(size * size));
    if (!covariance.GetCovarianceBlock(free[i], free[i], block.data())) continue;
    for (int j = 0; j < size; ++j)
      se[i].push_back(std::sqrt(block[std::size_t(j * size + j)] * sigma2));
  }
  return se;
}

// Ceres reports a stop it counts as a failure through glog at ERROR level even when the solver is
// silent; solve() decides itself what such a stop means, so glog is muted while Ceres runs.
class QuietGlog {
 public:
  QuietGlog() : saved_(FLAGS_minloglevel) { FLAGS_minloglevel = google::GLOG_FATAL; }
  ~QuietGlog() { FLAGS_minloglevel = saved_; }
  QuietGlog(const QuietGlog&) = delete;
  QuietGlog& operator=(const QuietGlog&) = delete;

 private:
  int saved_;
};

// Whether the cost's gradient in the free parameters (O(1) in the scaled units) vanishes at the
// current point.
bool stationary(ceres::Problem& problem) {
  double cost = 0;
  std::vector<double> gradient;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, &gradient, nullptr);
  double largest = 0;
  for (double g : gradient) largest = std::max(largest, std::abs(g));
  return std::isfinite(cost) && largest <= 1e-9;
}

// The parameter values after each successful step. Ceres hands back the starting point when it
// stops as a failure, and Levenberg-Marquardt does stop so: at the optimum (or started there) it
// finds no step it can take, and after a few such "invalid steps" gives up. The last successful
// step is then the optimum, which solve() restores and checks.
class LastAccepted : public ceres::IterationCallback {
 public:
  explicit LastAccepted(ceres::Problem& problem) : problem_(problem) {
    problem.GetParameterBlocks(&blocks_);
    record();
  }
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (s.step_is_successful) record();
    return ceres::SOLVER_CONTINUE;
  }
  void restore() const {
    std::size_t i = 0;
    for (double* b : blocks_)
      for (int j = 0; j < problem_.ParameterBlockSize(b); ++j) b[j] = values_[i++];
  }

 private:
  void record() {
    values_.clear();
    for (double* b : blocks_) values_.insert(values_.end(), b, b + problem_.ParameterBlockSize(b));
  }
  ceres::Problem& problem_;
  std::vector<double*> blocks_;
  std::vector<double> values_;
};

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
  // The callback reads the iterate from the parameter blocks.
  options.update_state_every_iteration = true;
  LastAccepted last(problem);
  options.callbacks.push_back(&last);
  ceres::Solver::Summary summary;
  {
    const QuietGlog quiet;
    ceres::Solve(options, &problem, &summary);
  }
  if (!summary.IsSolutionUsable()) {
    last.restore();
    if (!stationary(problem))
      throw std::runtime_error(fmt::format("fit: Ceres failed: {}", summary.message));
    problem.Evaluate(ceres::Problem::EvaluateOptions(), &summary.final_cost, nullptr, nullptr,
                     nullptr);
  }
  return summary;
}

bool on_alpha_bound(double alpha) { return alpha <= 1e-9 || alpha >= 1 - 1e-9; }

// k <= 1e-9 in the scaled units, where k is O(1).
bool on_k_bound(double k) { return k <= 1e-9; }

// The parameters held constant on their bound. alpha is also held when k = 0 (it does not act),
// and always when the model fixes it.
struct ActiveSet {
  bool k = false, alpha = false, alpha_fixed = false;
};

// Holds k and alpha where they reached a bound, set to the bound exactly. True if any is new.
bool hold_reached_bounds(ceres::Problem& problem, double& k, double& alpha, ActiveSet& held) {
  bool newly = false;
  if (!held.k && on_k_bound(k)) {
    k = 0;
    held.k = newly = true;
    problem.SetParameterBlockConstant(&k);
  }
  if (!held.alpha_fixed && !held.alpha && (held.k || on_alpha_bound(alpha))) {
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
  if (held.alpha && !held.k && !held.alpha_fixed) {
    const double g = gradient(problem, &alpha);
    wrong = alpha == 0 ? g < -tolerance : g > tolerance;
  }
  if (!wrong) return false;
  if (held.k) problem.SetParameterBlockVariable(&k);
  if (held.alpha && !held.alpha_fixed) problem.SetParameterBlockVariable(&alpha);
  held = {.k = false, .alpha = held.alpha_fixed, .alpha_fixed = held.alpha_fixed};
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

Estimate estimate(std::span<const FitRow> rows, const ModelShape& shape, FitLoss loss,
                  double loss_scale, bool covariance) {
  const Scaled s = scaled(rows);
  Parameters x = initial_guess(s, shape);
  double &k = x.k, &alpha = x.alpha, &c0 = x.c0;
  const std::size_t terms = x.b.size();

  std::unique_ptr<ceres::LossFunction> loss_function = make_loss(loss, loss_scale / s.s_m);
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  std::vector<double*> blocks = {&k, &alpha, &c0};
  if (terms) blocks.push_back(x.b.data());
  for (std::size_t i = 0; i < s.m.size(); ++i)
    problem.AddResidualBlock(new Residual(s.sah[i], s.epo[i], s.m[i], s.sqrt_w[i], s.terms[i]),
                             loss_function.get(), blocks);
  problem.SetParameterLowerBound(&k, 0, 0.0);
  problem.SetParameterLowerBound(&alpha, 0, 0.0);
  problem.SetParameterUpperBound(&alpha, 0, 1.0);
  if (!shape.intercept) problem.SetParameterBlockConstant(&c0);
  ActiveSet held;
  if (shape.alpha_fixed()) {
    problem.SetParameterBlockConstant(&alpha);
    held.alpha = held.alpha_fixed = true;
  }

  Estimate e;
  const ceres::Solver::Summary summary = solve_bounded(problem, k, alpha, held, e.iterations);
  e.k_at_bound = held.k;
  e.alpha_at_bound = !shape.alpha_fixed() && on_alpha_bound(alpha);
  e.k = k * s.s_m / s.s_x;
  e.alpha = alpha;
  e.c0 = c0 * s.s_m;
  for (std::size_t j = 0; j < terms; ++j) e.b.push_back(x.b[j] * s.s_m / s.s_t[j]);
  e.b_se.assign(terms, fit_nan);
  if (!covariance) return e;

  // A parameter on its bound stays held there: its covariance would describe an unconstrained
  // optimum that does not exist. With k = 0, alpha does not act and is held too.
  std::vector<double*> free;
  if (!held.k) free.push_back(&k);
  if (!held.alpha) free.push_back(&alpha);
  if (shape.intercept) free.push_back(&c0);
  if (terms) free.push_back(x.b.data());
  const std::size_t p = 1 + !shape.alpha_fixed() + shape.intercept + terms;
  const double sigma2 = 2 * summary.final_cost / double(rows.size() - p);
  const std::vector<std::vector<double>> se = standard_errors(problem, free, sigma2);
  for (std::size_t i = 0; i < free.size(); ++i) {
    if (se[i].empty()) continue;
    if (free[i] == &k) e.k_se = se[i][0] * s.s_m / s.s_x;
    if (free[i] == &alpha) e.alpha_se = se[i][0];
    if (free[i] == &c0) e.c0_se = se[i][0] * s.s_m;
    if (free[i] == x.b.data())
      for (std::size_t j = 0; j < terms; ++j) e.b_se[j] = se[i][j] * s.s_m / s.s_t[j];
  }
  return e;
}

double automatic_loss_scale(std::span<const FitRow> rows, const ModelShape& shape, FitLoss loss) {
  const Estimate ls = estimate(rows, shape, FitLoss::none, 0, false);
  std::vector<double> residual;
  for (const FitRow& r : rows) residual.push_back(std::sqrt(r.weight) * (r.m - predict(ls, r)));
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
