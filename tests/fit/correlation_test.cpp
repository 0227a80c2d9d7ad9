// Pearson and Spearman against hand-derived values.

#include "epobvh/fit/correlation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace epobvh {
namespace {

TEST(Correlation, PearsonByHand) {
  // Deviations x: -1.5 -0.5 0.5 1.5, y: -2 -1 2 1 -> sxy = 6, sxx = 5, syy = 10.
  const std::vector<double> x{1, 2, 3, 4}, y{2, 3, 6, 5};
  EXPECT_NEAR(pearson(x, y), 6 / std::sqrt(50.0), 1e-15);
  const std::vector<double> neg{-1, -2, -3, -4};
  EXPECT_NEAR(pearson(x, neg), -1, 1e-15);
}

TEST(Correlation, PearsonCancellation) {
  // Large offset, small spread: the two-pass mean keeps the exact answer.
  const std::vector<double> x{1e8 + 1, 1e8 + 2, 1e8 + 3}, y{1, 2, 3};
  EXPECT_NEAR(pearson(x, y), 1, 1e-12);
}

TEST(Correlation, UndefinedIsNaN) {
  const std::vector<double> x{1, 1, 1}, y{1, 2, 3};
  EXPECT_TRUE(std::isnan(pearson(x, y)));
  EXPECT_TRUE(std::isnan(spearman(x, y)));
  EXPECT_TRUE(std::isnan(pearson(std::vector<double>{1}, std::vector<double>{2})));
}

TEST(Correlation, SpearmanIsRankBased) {
  const std::vector<double> x{1, 2, 3, 4, 5}, y{1, 8, 27, 64, 125};
  EXPECT_NEAR(spearman(x, y), 1, 1e-15);
  EXPECT_LT(pearson(x, y), 1 - 1e-3);
}

TEST(Correlation, SpearmanAverageRanksForTies) {
  // x ranks 1, 2.5, 2.5, 4 (mean 2.5: deviations -1.5 0 0 1.5); y ranks 1 3 2 4 (-1.5 .5 -.5 1.5)
  // -> sxy = 4.5, sxx = 4.5, syy = 5: rho = 4.5 / sqrt(22.5).
  const std::vector<double> x{10, 20, 20, 30}, y{1, 3, 2, 4};
  EXPECT_NEAR(spearman(x, y), 4.5 / std::sqrt(22.5), 1e-15);
}

}  // namespace
}  // namespace epobvh
