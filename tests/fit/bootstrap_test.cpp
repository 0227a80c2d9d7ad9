// The bootstrap interval of alpha: exact on noise-free data, covering the true alpha about as
// often as its level says on noisy populations, the same for the same seed, and refusing what
// it cannot resample.

#include "epobvh/fit/bootstrap.h"

#include <gtest/gtest.h>

#include "epobvh/core/error.h"
#include "fit_test_data.h"

namespace epobvh {
namespace {

using test::population;
using test::Truth;

TEST(Bootstrap, NoiseFreeTreesGiveTheTrueAlphaInEveryResample) {
  const auto rows = population(Truth{.alpha = 0.3, .k = 0.05, .noise = 0}, 20, 7);
  const BootstrapInterval b = bootstrap_alpha(rows, {.resamples = 200});
  EXPECT_NEAR(b.lo, 0.3, 1e-6);
  EXPECT_NEAR(b.hi, 0.3, 1e-6);
  EXPECT_EQ(b.resamples + b.unfitted, 200u);
}

// Each population is drawn anew with its own noise; the 90% interval must contain the true alpha
// in about 90% of them (binomial: 40 populations, at least 30 is p < 0.01 to fail by chance),
// without being wider than it needs to: on these well-behaved populations about as wide as the
// normal interval of the fit's standard error, 2 x 1.645 s.e. (checked within a factor of 1.5).
TEST(Bootstrap, CoversTheTrueAlphaAboutAsOftenAsItsLevel) {
  int covered = 0;
  const int populations = 40;
  double width = 0, normal_width = 0;
  for (int i = 0; i < populations; ++i) {
    const auto rows = population(Truth{.alpha = 0.6, .k = 0.05, .noise = 0.02}, 30, 100 + i);
    const BootstrapInterval b =
        bootstrap_alpha(rows, {.resamples = 300, .level = 0.9, .seed = std::uint64_t(i)});
    ASSERT_LT(b.lo, b.hi);
    covered += b.lo <= 0.6 && 0.6 <= b.hi;
    width += b.hi - b.lo;
    normal_width += 2 * 1.645 * fit_model(rows, false, {.leave_one_out = false}).alpha_se;
  }
  EXPECT_GE(covered, 30);
  EXPECT_LE(covered, populations);
  EXPECT_GT(width, normal_width / 1.5);
  EXPECT_LT(width, normal_width * 1.5);
}

TEST(Bootstrap, TheSameSeedGivesTheSameIntervalAndANarrowerLevelSitsInside) {
  const auto rows = population(Truth{.alpha = 0.5, .noise = 0.03}, 25, 3);
  const BootstrapInterval a = bootstrap_alpha(rows, {.resamples = 300, .seed = 9});
  const BootstrapInterval b = bootstrap_alpha(rows, {.resamples = 300, .seed = 9});
  EXPECT_EQ(a.lo, b.lo);
  EXPECT_EQ(a.hi, b.hi);
  const BootstrapInterval half = bootstrap_alpha(rows, {.resamples = 300, .level = 0.5, .seed = 9});
  EXPECT_GE(half.lo, a.lo);
  EXPECT_LE(half.hi, a.hi);
  EXPECT_LT(half.hi - half.lo, a.hi - a.lo);
}

TEST(Bootstrap, RefusesWhatItCannotResample) {
  const auto rows = population(Truth{}, 10, 1);
  EXPECT_THROW(bootstrap_alpha(rows, {.resamples = 1}), InputError);
  EXPECT_THROW(bootstrap_alpha(rows, {.level = 1}), InputError);
  // Two trees: most resamples draw one tree twice, and one tree cannot be fitted.
  EXPECT_THROW(bootstrap_alpha(std::span(rows).first(2), {.resamples = 100}), InputError);
}

}  // namespace
}  // namespace epobvh
