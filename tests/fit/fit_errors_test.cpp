// Populations that cannot determine the model give an InputError that says why, never a number.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "epobvh/core/error.h"
#include "epobvh/fit/fit.h"
#include "fit_test_data.h"

namespace epobvh {
namespace {

using test::population;
using test::Truth;

// The InputError message of fit(), or "" when it did not throw one.
template <typename F>
std::string error_of(F&& fit) {
  try {
    fit();
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

TEST(FitErrors, AllTreesAlike) {
  const std::vector<FitRow> rows(10,
                                 FitRow{.sah = 80, .epo = 5, .m = 4, .weight = 1, .label = "same"});
  const std::string message = error_of([&] { fit_alpha(rows); });
  EXPECT_NE(message.find("all 10 trees have the same SAH, EPO and m"), std::string::npos)
      << message;
}

TEST(FitErrors, TooFewTrees) {
  const auto rows = population(Truth{}, 3, 1);
  const std::span<const FitRow> two(rows.data(), 2);
  EXPECT_NE(error_of([&] { fit_model(two, false); }).find("needs at least 3 trees, got 2"),
            std::string::npos);
  EXPECT_NE(error_of([&] { fit_model(rows, true); }).find("needs at least 4 trees, got 3"),
            std::string::npos);
  // Three trees are enough for m = k*p alone, but not for leave-one-out.
  FitOptions o;
  o.with_intercept = false;
  const FitResult r = fit_alpha(rows, o);
  EXPECT_TRUE(std::isnan(r.proportional.loo_rmse));
  EXPECT_NE(r.proportional.loo_note.find("at least 4"), std::string::npos);
}

TEST(FitErrors, SahAndEpoProportional) {
  auto rows = population(Truth{}, 20, 2);
  for (FitRow& r : rows) r.epo = 0.05 * r.sah;
  const std::string message = error_of([&] { fit_model(rows, false); });
  EXPECT_NE(message.find("rank-deficient"), std::string::npos) << message;
  EXPECT_NE(message.find("proportional"), std::string::npos) << message;
}

TEST(FitErrors, SahAndEpoOnALine) {
  auto rows = population(Truth{}, 20, 3);
  for (FitRow& r : rows) r.epo = 0.05 * r.sah + 2;
  // Without an intercept the design has full rank; with one it does not.
  EXPECT_NO_THROW(fit_model(rows, false));
  const std::string message = error_of([&] { fit_model(rows, true); });
  EXPECT_NE(message.find("lie on a line"), std::string::npos) << message;
}

TEST(FitErrors, ConstantCost) {
  auto rows = population(Truth{}, 20, 4);
  for (FitRow& r : rows) r.m = 3;
  EXPECT_NE(error_of([&] { fit_alpha(rows); }).find("no variation"), std::string::npos);
}

TEST(FitErrors, NonFiniteValueNamesTheRow) {
  auto rows = population(Truth{}, 20, 5);
  rows[2].epo = std::numeric_limits<double>::quiet_NaN();
  const std::string message = error_of([&] { fit_alpha(rows); });
  EXPECT_NE(message.find("row 3 (t2)"), std::string::npos) << message;
}

TEST(FitErrors, BadWeightAndLossScale) {
  auto rows = population(Truth{}, 20, 6);
  rows[4].weight = 0;
  EXPECT_NE(error_of([&] { fit_alpha(rows); }).find("weight"), std::string::npos);
  rows[4].weight = 1;
  FitOptions o;
  o.loss = FitLoss::huber;
  o.loss_scale = -1;
  EXPECT_NE(error_of([&] { fit_alpha(rows, o); }).find("loss_scale"), std::string::npos);
}

}  // namespace
}  // namespace epobvh

namespace epobvh {
namespace {

// One m of 1e300: its square overflows, and both models' figures would be NaN and infinities.
// Each model must be an error naming what is not finite, never a report with a number in it.
TEST(FitErrors, HugeValuesGiveAnErrorNotNaN) {
  auto rows = test::population(test::Truth{}, 12, 3);
  rows[3].m = 1e300;
  for (const bool intercept : {false, true}) {
    const std::string message = error_of([&] { fit_model(rows, intercept); });
    EXPECT_NE(message.find("non-finite results"), std::string::npos) << message;
    EXPECT_NE(message.find("1e+300"), std::string::npos) << message;
  }
  EXPECT_NE(error_of([&] { fit_alpha(rows); }), "");
  // The same population without the huge value fits.
  rows[3].m = rows[2].m;
  EXPECT_TRUE(std::isfinite(fit_alpha(rows).proportional.k));
}

}  // namespace
}  // namespace epobvh
