// The bounded Ceres fit against the closed-form least squares where the bounds are inactive,
// against the one-regressor least squares where they are active, and against the truth of
// synthetic populations.

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>
#include <utility>
#include <vector>

#include "epobvh/fit/fit.h"
#include "fit_test_data.h"

namespace epobvh {
namespace {

using test::closed_form;
using test::population;
using test::Truth;

FitOptions plain() {
  FitOptions o;
  o.leave_one_out = false;
  return o;
}

TEST(FitAlpha, MatchesClosedFormWithoutIntercept) {
  const auto rows = population(Truth{.alpha = 0.7, .k = 0.05}, 40, 1);
  const test::ClosedForm cf = closed_form(rows, false);
  ASSERT_GT(cf.a, 0);
  ASSERT_GT(cf.b, 0);
  const ModelFit f = fit_model(rows, false, plain());
  EXPECT_NEAR(f.alpha, cf.alpha(), 1e-6);
  EXPECT_NEAR(f.k / cf.k(), 1, 1e-6);
  EXPECT_EQ(f.c0, 0);
  EXPECT_FALSE(f.alpha_at_bound);
  EXPECT_FALSE(f.k_at_bound);
  EXPECT_NEAR(f.ssr / cf.ssr, 1, 1e-9);
  // The covariance of (k, alpha) is that of (a, b) carried through k = a + b and
  // alpha = b / (a + b) (exact for the Gauss-Newton covariance, the map being a bijection).
  const auto& c = cf.covariance;
  const double var_k = c[0][0] + c[1][1] + 2 * c[0][1];
  const double k = cf.k(), ga = -cf.b / (k * k), gb = cf.a / (k * k);
  const double var_alpha = ga * ga * c[0][0] + gb * gb * c[1][1] + 2 * ga * gb * c[0][1];
  EXPECT_NEAR(f.k_se / std::sqrt(var_k), 1, 1e-5);
  EXPECT_NEAR(f.alpha_se / std::sqrt(var_alpha), 1, 1e-5);
}

TEST(FitAlpha, MatchesClosedFormWithIntercept) {
  const auto rows = population(Truth{.alpha = 0.4, .k = 0.05, .c0 = 1.5}, 50, 2);
  const test::ClosedForm cf = closed_form(rows, true);
  ASSERT_GT(cf.a, 0);
  ASSERT_GT(cf.b, 0);
  const ModelFit f = fit_model(rows, true, plain());
  EXPECT_NEAR(f.alpha, cf.alpha(), 1e-6);
  EXPECT_NEAR(f.k / cf.k(), 1, 1e-6);
  EXPECT_NEAR(f.c0, cf.c, 1e-6 * std::abs(cf.c) + 1e-9);
  EXPECT_NEAR(f.c0_se / std::sqrt(cf.covariance[2][2]), 1, 1e-5);
}

TEST(FitAlpha, RecoversKnownParameters) {
  const Truth t{.alpha = 0.71, .k = 0.03, .c0 = 0.8, .noise = 0.003};
  const auto rows = population(t, 60, 3);
  const ModelFit f = fit_model(rows, true, plain());
  // Within four standard errors, and the standard errors small enough to mean something.
  EXPECT_NEAR(f.alpha, t.alpha, 4 * f.alpha_se);
  EXPECT_NEAR(f.k, t.k, 4 * f.k_se);
  EXPECT_NEAR(f.c0, t.c0, 4 * f.c0_se);
  EXPECT_LT(f.alpha_se, 0.05);
  EXPECT_LT(f.k_se, 0.05 * t.k);
  EXPECT_GT(f.r2, 0.99);
}

TEST(FitAlpha, AlphaZeroOnTheBound) {
  // Truly alpha = 0 with a slight pull below it, so that the unconstrained b is negative.
  auto rows = population(Truth{.alpha = 0, .k = 0.05}, 40, 4);
  for (FitRow& r : rows) r.m -= 0.002 * r.epo;
  ASSERT_LT(closed_form(rows, false).b, 0);
  const ModelFit f = fit_model(rows, false, plain());
  EXPECT_TRUE(f.alpha_at_bound);
  EXPECT_NEAR(f.alpha, 0, 1e-9);
  EXPECT_TRUE(std::isnan(f.alpha_se));
  // On the bound the model is m = k * SAH: its least squares through the origin.
  double sm = 0, ss = 0;
  for (const FitRow& r : rows) {
    sm += r.sah * r.m;
    ss += r.sah * r.sah;
  }
  EXPECT_NEAR(f.k / (sm / ss), 1, 1e-6);
  const double sigma2 = f.ssr / double(rows.size() - 2);
  EXPECT_NEAR(f.k_se / std::sqrt(sigma2 / ss), 1, 1e-5);
}

TEST(FitAlpha, AlphaOneOnTheBound) {
  auto rows = population(Truth{.alpha = 1, .k = 0.5}, 40, 5);
  for (FitRow& r : rows) r.m -= 0.5 * 0.001 * r.sah;
  ASSERT_LT(closed_form(rows, false).a, 0);
  const ModelFit f = fit_model(rows, false, plain());
  EXPECT_TRUE(f.alpha_at_bound);
  EXPECT_NEAR(f.alpha, 1, 1e-9);
  double em = 0, ee = 0;
  for (const FitRow& r : rows) {
    em += r.epo * r.m;
    ee += r.epo * r.epo;
  }
  EXPECT_NEAR(f.k / (em / ee), 1, 1e-6);
}

TEST(FitAlpha, KOnTheBoundWhenCostFallsWithThePredictor) {
  auto rows = population(Truth{.alpha = 0.5, .k = 0.05}, 30, 6);
  for (FitRow& r : rows) r.m = 20 - 0.01 * r.sah - 0.05 * r.epo;
  const ModelFit f = fit_model(rows, true, plain());
  EXPECT_TRUE(f.k_at_bound);
  EXPECT_NEAR(f.k, 0, 1e-9);
  EXPECT_TRUE(std::isnan(f.k_se));
  EXPECT_TRUE(std::isnan(f.alpha_se));
  // What is left is m = c0: the mean, with the standard error of a mean.
  double mean = 0;
  for (const FitRow& r : rows) mean += r.m / double(rows.size());
  EXPECT_NEAR(f.c0 / mean, 1, 1e-6);
  const double sigma2 = f.ssr / double(rows.size() - 3);
  EXPECT_NEAR(f.c0_se / std::sqrt(sigma2 / double(rows.size())), 1, 1e-5);
}

// Ten trees (a bootstrap resample of timed trees: few distinct SAH values, m nearly constant) on
// which Levenberg-Marquardt reaches the optimum with alpha held at 0, then finds no step to take
// and stops as a failure. The fit must report that optimum, not an error: alpha = 0 and the k of
// least squares on SAH alone, checked against a brute-force scan over alpha.
TEST(FitAlpha, AnOptimumThatCeresLeavesAsAFailure) {
  const double sah[] = {21.394629881204086, 14.898980030786401, 16.394272519395919};
  const double epo[] = {4.5000344112185484, 0.40207886418190025, 0.8368262373603893};
  const std::pair<int, double> trees[] = {{0, 54},      {1, 48.1},   {1, 48.075}, {1, 50.2375},
                                          {1, 48.6125}, {1, 48.075}, {0, 54},     {1, 48.075},
                                          {2, 50.825},  {1, 47.85}};
  std::vector<FitRow> rows;
  for (const auto& [i, m] : trees) rows.push_back({sah[i], epo[i], m});
  double best_ssr = INFINITY, best_alpha = 0, best_k = 0;
  for (int step = 0; step <= 10000; ++step) {
    const double alpha = step / 10000.0;
    double pm = 0, pp = 0;
    for (const FitRow& r : rows) {
      const double p = (1 - alpha) * r.sah + alpha * r.epo;
      pm += p * r.m;
      pp += p * p;
    }
    const double k = std::max(0.0, pm / pp);
    double ssr = 0;
    for (const FitRow& r : rows)
      ssr += std::pow(r.m - k * ((1 - alpha) * r.sah + alpha * r.epo), 2);
    if (ssr < best_ssr) std::tie(best_ssr, best_alpha, best_k) = std::tuple(ssr, alpha, k);
  }
  const ModelFit f = fit_model(rows, false, {.leave_one_out = false});
  EXPECT_EQ(best_alpha, 0);
  EXPECT_EQ(f.alpha, 0);
  EXPECT_NEAR(f.k, best_k, 1e-9 * best_k);
  EXPECT_NEAR(f.ssr, best_ssr, 1e-9 * best_ssr);
}

TEST(FitAlpha, WeightsActAsRepeatedRows) {
  auto rows = population(Truth{.alpha = 0.6, .k = 0.05}, 20, 7);
  auto repeated = rows;
  rows[3].weight = 3;
  repeated.push_back(repeated[3]);
  repeated.push_back(repeated[3]);
  const ModelFit w = fit_model(rows, false, plain()), r = fit_model(repeated, false, plain());
  EXPECT_NEAR(w.alpha, r.alpha, 1e-9);
  EXPECT_NEAR(w.k / r.k, 1, 1e-9);
  EXPECT_NEAR(w.ssr / r.ssr, 1, 1e-9);
}

TEST(FitAlpha, LeaveOneOutMatchesTheHatMatrix) {
  // For linear least squares the leave-one-out residual is e_i / (1 - h_ii).
  const auto rows = population(Truth{.alpha = 0.7, .k = 0.05, .noise = 0.01}, 25, 8);
  const test::ClosedForm cf = closed_form(rows, false);
  const double sigma2 = cf.ssr / double(rows.size() - 2);
  double sse = 0, relative = 0;
  for (const FitRow& r : rows) {
    const double x[2] = {r.sah, r.epo};
    double h = 0;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) h += x[i] * cf.covariance[i][j] / sigma2 * x[j];
    const double e = (r.m - cf.a * r.sah - cf.b * r.epo) / (1 - h);
    sse += e * e;
    relative += std::abs(e) / r.m;
  }
  FitOptions o;
  o.with_intercept = false;
  const FitResult result = fit_alpha(rows, o);
  const ModelFit& f = result.proportional;
  ASSERT_TRUE(f.loo_note.empty()) << f.loo_note;
  EXPECT_NEAR(f.loo_rmse / std::sqrt(sse / double(rows.size())), 1, 1e-6);
  EXPECT_NEAR(f.loo_mean_relative_error / (relative / double(rows.size())), 1, 1e-6);
}

TEST(FitAlpha, RobustLossesResistAnOutlier) {
  const Truth t{.alpha = 0.7, .k = 0.05, .noise = 0.004};
  auto rows = population(t, 40, 9);
  // One tree measured far too slow, on the tree with the largest EPO, where it pulls alpha most.
  std::size_t worst = 0;
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (rows[i].epo > rows[worst].epo) worst = i;
  rows[worst].m *= 1.4;
  FitOptions o = plain();
  const double ls = std::abs(fit_model(rows, false, o).alpha - t.alpha);
  o.loss = FitLoss::huber;
  const ModelFit huber = fit_model(rows, false, o);
  o.loss = FitLoss::cauchy;
  const ModelFit cauchy = fit_model(rows, false, o);
  EXPECT_GT(ls, 0.03);
  EXPECT_LT(std::abs(huber.alpha - t.alpha), ls / 3);
  EXPECT_LT(std::abs(cauchy.alpha - t.alpha), ls / 3);
  EXPECT_GT(huber.loss_scale, 0);
  // An explicit scale is used as given.
  o.loss_scale = 0.01;
  EXPECT_EQ(fit_model(rows, false, o).loss_scale, 0.01);
}

TEST(FitAlpha, InterceptWinsOnlyWhenThereIsOne) {
  FitOptions o;
  o.leave_one_out = false;
  const FitResult with = fit_alpha(population(Truth{.k = 0.05, .c0 = 2}, 40, 10), o);
  EXPECT_TRUE(with.intercept_preferred) << with.preference;
  EXPECT_GT(with.delta_aicc, 2);
  const FitResult without = fit_alpha(population(Truth{.k = 0.05, .c0 = 0}, 40, 11), o);
  EXPECT_FALSE(without.intercept_preferred) << without.preference;
  EXPECT_LE(without.delta_aicc, 2);
}

TEST(FitAlpha, NegativeEpoWeightIsAnOffsetInDisguise) {
  // A negative fixed cost makes the unbounded fit without intercept give EPO a negative weight;
  // the bounded one pins alpha to 0, and the intercept model finds the truth and wins.
  const Truth t{.alpha = 0.4, .k = 0.02, .c0 = -0.5};
  const auto rows = population(t, 40, 14);
  ASSERT_LT(closed_form(rows, false).b, 0);
  FitOptions o;
  o.leave_one_out = false;
  const FitResult r = fit_alpha(rows, o);
  EXPECT_TRUE(r.proportional.alpha_at_bound);
  EXPECT_EQ(r.proportional.alpha, 0);
  EXPECT_FALSE(r.intercept.alpha_at_bound);
  EXPECT_NEAR(r.intercept.alpha, t.alpha, 4 * r.intercept.alpha_se);
  EXPECT_NEAR(r.intercept.c0, t.c0, 4 * r.intercept.c0_se);
  EXPECT_TRUE(r.intercept_preferred) << r.preference;
  const std::string text = fit_report_text(r);
  EXPECT_NE(text.find("alpha = 0 (no SE)  [on the bound 0]"), std::string::npos) << text;
  EXPECT_NE(text.find("preferred: m = c0 + k*p"), std::string::npos) << text;
}

TEST(FitAlpha, CorrelationsOfTheResult) {
  const auto rows = population(Truth{.alpha = 1, .k = 0.5, .noise = 0}, 20, 12);
  const FitResult r = fit_alpha(rows);
  // m is exactly proportional to EPO: both coefficients are 1 for EPO and the predictor.
  EXPECT_NEAR(r.epo.pearson, 1, 1e-12);
  EXPECT_NEAR(r.epo.spearman, 1, 1e-12);
  EXPECT_NEAR(r.proportional.predictor.pearson, 1, 1e-9);
  EXPECT_LT(std::abs(r.sah.pearson), 0.9);
  const std::string text = fit_report_text(r);
  EXPECT_NE(text.find("alpha = 1"), std::string::npos) << text;
  EXPECT_NE(text.find("preferred:"), std::string::npos) << text;
}

TEST(FitAlpha, Deterministic) {
  const auto rows = population(Truth{.alpha = 0.3, .k = 0.05, .c0 = 1}, 30, 13);
  FitOptions o;
  o.loss = FitLoss::cauchy;
  const FitResult a = fit_alpha(rows, o), b = fit_alpha(rows, o);
  EXPECT_EQ(a.intercept.alpha, b.intercept.alpha);
  EXPECT_EQ(a.intercept.loo_rmse, b.intercept.loo_rmse);
  EXPECT_EQ(fit_report_text(a), fit_report_text(b));
}

}  // namespace
}  // namespace epobvh
