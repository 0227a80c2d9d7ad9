// Extra terms and a held alpha against the closed-form linear least squares (Gauss-Jordan of
// the normal equations, fit_test_data.h), the populations by hand, and the term gains on terms
// built to explain everything or nothing.

#include "epobvh/fit/populations.h"

#include <gtest/gtest.h>

#include <cmath>

#include "epobvh/core/error.h"
#include "fit_test_data.h"

namespace epobvh {
namespace {

using test::population;
using test::Rng;
using test::Truth;

// Least squares of m on the given regressor columns: the normal equations solved directly.
std::vector<double> least_squares(const std::vector<std::vector<double>>& x,
                                  const std::vector<double>& m) {
  const std::size_t q = x.front().size();
  std::vector<std::vector<double>> a(q, std::vector<double>(q, 0));
  std::vector<double> b(q, 0);
  for (std::size_t i = 0; i < m.size(); ++i)
    for (std::size_t r = 0; r < q; ++r) {
      b[r] += x[i][r] * m[i];
      for (std::size_t c = 0; c < q; ++c) a[r][c] += x[i][r] * x[i][c];
    }
  return test::solve(a, b).x;
}

// m = k ((1 - alpha) SAH + alpha EPO) + 0.4 x + noise, x independent of SAH and EPO.
std::vector<FitRow> with_a_term(std::size_t n, std::uint64_t seed) {
  std::vector<FitRow> rows = population(Truth{.alpha = 0.6, .k = 0.05}, n, seed);
  Rng rng(seed + 100);
  for (FitRow& r : rows) {
    r.terms = {10 * rng.uniform()};
    r.m += 0.4 * r.terms[0];
  }
  return rows;
}

TEST(FitTerms, AnExtraTermMatchesTheLinearLeastSquares) {
  const std::vector<FitRow> rows = with_a_term(40, 3);
  std::vector<std::vector<double>> x;
  std::vector<double> m;
  for (const FitRow& r : rows) {
    x.push_back({r.sah, r.epo, r.terms[0]});
    m.push_back(r.m);
  }
  // Inside the bounds the model is the linear one in (a, b, c): k = a + b, alpha = b / k.
  const std::vector<double> beta = least_squares(x, m);
  FitOptions o;
  o.terms = {"x"};
  const ModelFit f = fit_model(rows, false, o);
  EXPECT_EQ(f.parameters, 3u);
  EXPECT_NEAR(f.k / (beta[0] + beta[1]), 1, 1e-6);
  EXPECT_NEAR(f.alpha, beta[1] / (beta[0] + beta[1]), 1e-6);
  ASSERT_EQ(f.terms.size(), 1u);
  EXPECT_NEAR(f.terms[0], beta[2], 1e-6);
  EXPECT_NEAR(f.terms[0], 0.4, 0.02);
  EXPECT_GT(f.terms_se[0], 0);
  EXPECT_LT(f.terms_se[0], 0.02);
  EXPECT_EQ(f.term_names, o.terms);
  EXPECT_TRUE(f.loo_note.empty()) << f.loo_note;
  EXPECT_NE(fit_report_text(fit_alpha(rows, o)).find("b_x = "), std::string::npos);
}

TEST(FitTerms, AHeldAlphaIsTheRegressionOnThatPredictor) {
  const std::vector<FitRow> rows = population(Truth{.alpha = 0.5, .k = 0.05}, 30, 4);
  FitOptions o;
  o.fixed_alpha = 0;
  const ModelFit f = fit_model(rows, false, o);
  double ms = 0, ss = 0;
  for (const FitRow& r : rows) {
    ms += r.m * r.sah;
    ss += r.sah * r.sah;
  }
  EXPECT_TRUE(f.alpha_fixed);
  EXPECT_EQ(f.alpha, 0);
  EXPECT_EQ(f.parameters, 1u);
  EXPECT_NEAR(f.k / (ms / ss), 1, 1e-9);
  EXPECT_TRUE(std::isnan(f.alpha_se));
  EXPECT_GT(f.k_se, 0);
  // EPO carries half of m here: SAH alone predicts it worse than the fitted p.
  const PredictorComparison c = compare_with_sah(rows);
  EXPECT_TRUE(c.p_beats_sah);
  EXPECT_LT(c.p.loo_mean_relative_error, c.sah.loo_mean_relative_error);
  EXPECT_NEAR(c.p.alpha, 0.5, 0.05);
}

TEST(FitTerms, BadTermsAndAlphasAreErrors) {
  std::vector<FitRow> rows = with_a_term(10, 5);
  FitOptions o;
  o.terms = {"x", "y"};  // the rows hold one value
  EXPECT_THROW(fit_model(rows, false, o), InputError);
  o.terms = {"x"};
  rows[3].terms[0] = NAN;
  EXPECT_THROW(fit_model(rows, false, o), InputError);
  FitOptions a;
  a.fixed_alpha = 1.5;
  EXPECT_THROW(fit_model(population(Truth{}, 10, 1), false, a), InputError);
  // A term equal to SAH makes the design rank-deficient.
  std::vector<FitRow> same = population(Truth{}, 10, 1);
  for (FitRow& r : same) r.terms = {r.sah};
  FitOptions s;
  s.terms = {"sah again"};
  try {
    fit_model(same, false, s);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rank-deficient"), std::string::npos) << e.what();
  }
}

TEST(Populations, SelectedByHand) {
  std::vector<FitRow> rows(5);
  const double sah[] = {100, 104, 106, 120, 103};
  const bool split[] = {false, true, false, true, true};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    rows[i].sah = sah[i];
    rows[i].split_references = split[i];
    rows[i].label = std::to_string(i);
  }
  const auto labels = [](const std::vector<FitRow>& r) {
    std::string s;
    for (const FitRow& x : r) s += x.label;
    return s;
  };
  EXPECT_EQ(labels(select_population(rows, Population::all)), "01234");
  EXPECT_EQ(labels(select_population(rows, Population::similar_sah)), "014");  // <= 105
  EXPECT_EQ(labels(select_population(rows, Population::similar_sah, 0.1)), "0124");
  EXPECT_EQ(labels(select_population(rows, Population::object_splits)), "02");
  EXPECT_EQ(labels(select_population(rows, Population::spatial_splits)), "134");
  EXPECT_EQ(parse_population("similar-sah"), Population::similar_sah);
  EXPECT_THROW(parse_population("some"), InputError);
}

TEST(TermGains, TheMissingTermExplainsTheResidualAndNoiseDoesNot) {
  std::vector<FitRow> rows = with_a_term(40, 6);
  Rng rng(77);
  for (FitRow& r : rows) r.terms.push_back(rng.uniform());  // noise, unrelated to m
  // One of the leave-one-out fits starts at its exact optimum, where Ceres stops on "invalid
  // steps" (fit.md): the fit takes it, and glog stays silent about it.
  testing::internal::CaptureStderr();
  const std::vector<TermGain> g = term_gains(rows, {"x", "noise"});
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_EQ(log.find("Terminating"), std::string::npos) << log;
  ASSERT_EQ(g.size(), 3u);
  EXPECT_EQ(g[0].term, "x");
  EXPECT_EQ(g[2].term, "all");
  EXPECT_GT(g[0].partial_r2, 0.9);
  EXPECT_GT(g[0].delta_aicc, 10);
  EXPECT_LT(g[1].partial_r2, 0.2);
  EXPECT_LT(g[1].delta_aicc, 2);
  EXPECT_GE(g[2].partial_r2, g[0].partial_r2);
  // partial R² from the two fits' own residual sums
  std::vector<FitRow> bare = rows;
  for (FitRow& r : bare) r.terms.clear();
  const ModelFit base = fit_model(bare, false);
  EXPECT_NEAR(g[0].partial_r2, 1 - g[0].fit.ssr / base.ssr, 1e-12);
  EXPECT_NEAR(g[0].delta_aicc, base.aicc - g[0].fit.aicc, 1e-9);
}

}  // namespace
}  // namespace epobvh
