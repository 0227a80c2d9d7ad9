#include "epobvh/fit/bootstrap.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "epobvh/core/error.h"
#include "epobvh/core/splitmix.h"

namespace epobvh {

namespace {

// A uniform index below n (Lemire's multiply-shift; its bias, below n / 2^64, does not matter
// here).
std::size_t index_below(std::uint64_t& state, std::size_t n) {
  return std::size_t((unsigned __int128)splitmix_next(state) * n >> 64);
}

// The q-quantile of sorted values, linear between order statistics (type 7 of Hyndman & Fan).
double quantile(const std::vector<double>& sorted, double q) {
  const double h = q * double(sorted.size() - 1);
  const std::size_t i = std::size_t(std::floor(h));
  if (i + 1 >= sorted.size()) return sorted.back();
  return sorted[i] + (h - double(i)) * (sorted[i + 1] - sorted[i]);
}

}  // namespace

BootstrapInterval bootstrap_alpha(std::span<const FitRow> rows, const BootstrapOptions& options) {
  if (options.resamples < 2)
    throw InputError(fmt::format("bootstrap: {} resamples (at least 2)", options.resamples));
  if (!(options.level > 0 && options.level < 1))
    throw InputError(fmt::format("bootstrap: level {} (expected in (0, 1))", options.level));
  FitOptions fit;
  fit.with_intercept = false;
  fit.leave_one_out = false;
  std::uint64_t state = options.seed;
  std::vector<FitRow> sample(rows.size());
  std::vector<double> alphas;
  BootstrapInterval out;
  for (std::size_t b = 0; b < options.resamples; ++b) {
    for (FitRow& r : sample) r = rows[index_below(state, rows.size())];
    try {
      alphas.push_back(fit_model(sample, false, fit).alpha);
    } catch (const InputError&) {
      ++out.unfitted;
    }
  }
  out.resamples = alphas.size();
  if (2 * alphas.size() < options.resamples)
    throw InputError(fmt::format("bootstrap: only {} of {} resamples of {} trees could be fitted",
                                 alphas.size(), options.resamples, rows.size()));
  std::sort(alphas.begin(), alphas.end());
  out.lo = quantile(alphas, (1 - options.level) / 2);
  out.hi = quantile(alphas, (1 + options.level) / 2);
  return out;
}

}  // namespace epobvh
