#pragma once
// Synthetic tree populations with known alpha, k and c0, and the closed-form weighted linear
// least squares the bounded fit must reduce to when its bounds are inactive.

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "epobvh/fit/fit.h"

namespace epobvh::test {

// SplitMix64: a fixed, portable sequence (std:: distributions differ between libraries).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  double uniform() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }

 private:
  std::uint64_t state_;
};

struct Truth {
  double alpha = 0.7, k = 0.05, c0 = 0;
  double noise = 0.005;  // uniform noise, +- this fraction of the mean of m
};

// SAH in [60, 140] and EPO in [2, 10] drawn independently, as between builders and leaf sizes.
inline std::vector<FitRow> population(const Truth& t, std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<FitRow> rows(n);
  for (FitRow& r : rows) {
    r.sah = 60 + 80 * rng.uniform();
    r.epo = 2 + 8 * rng.uniform();
  }
  const double mean_m = t.c0 + t.k * ((1 - t.alpha) * 100 + t.alpha * 6);
  for (std::size_t i = 0; i < n; ++i) {
    FitRow& r = rows[i];
    r.m = t.c0 + t.k * ((1 - t.alpha) * r.sah + t.alpha * r.epo) +
          t.noise * mean_m * (2 * rng.uniform() - 1);
    r.label = fmt::format("t{}", i);
  }
  return rows;
}

// Solves a small dense system by Gauss-Jordan elimination with partial pivoting and returns
// the inverse too (for the covariance).
struct Solved {
  std::vector<double> x;
  std::vector<std::vector<double>> inverse;
};

inline Solved solve(std::vector<std::vector<double>> a, std::vector<double> b) {
  const std::size_t n = b.size();
  std::vector<std::vector<double>> inv(n, std::vector<double>(n, 0));
  for (std::size_t i = 0; i < n; ++i) inv[i][i] = 1;
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t pivot = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::abs(a[r][c]) > std::abs(a[pivot][c])) pivot = r;
    std::swap(a[c], a[pivot]);
    std::swap(inv[c], inv[pivot]);
    std::swap(b[c], b[pivot]);
    for (std::size_t r = 0; r < n; ++r) {
      if (r == c) continue;
      const double f = a[r][c] / a[c][c];
      for (std::size_t j = 0; j < n; ++j) {
        a[r][j] -= f * a[c][j];
        inv[r][j] -= f * inv[c][j];
      }
      b[r] -= f * b[c];
    }
  }
  Solved s{std::vector<double>(n), inv};
  for (std::size_t i = 0; i < n; ++i) {
    s.x[i] = b[i] / a[i][i];
    for (double& v : s.inverse[i]) v /= a[i][i];
  }
  return s;
}

// The regressors of row r: (SAH, EPO) or (SAH, EPO, 1).
inline std::vector<double> regressors(const FitRow& r, bool intercept) {
  if (intercept) return {r.sah, r.epo, 1.0};
  return {r.sah, r.epo};
}

// Unconstrained weighted least squares m = a*SAH + b*EPO [+ c], with the covariance
// sigma^2 (X^T W X)^-1, sigma^2 = SSR / (n - p).
struct ClosedForm {
  double a = 0, b = 0, c = 0, ssr = 0;
  std::vector<std::vector<double>> covariance;
  double k() const { return a + b; }
  double alpha() const { return b / (a + b); }
};

inline ClosedForm closed_form(const std::vector<FitRow>& rows, bool intercept) {
  const std::size_t p = intercept ? 3 : 2;
  std::vector<std::vector<double>> xtx(p, std::vector<double>(p, 0));
  std::vector<double> xty(p, 0);
  for (const FitRow& r : rows) {
    const std::vector<double> x = regressors(r, intercept);
    for (std::size_t i = 0; i < p; ++i) {
      xty[i] += r.weight * x[i] * r.m;
      for (std::size_t j = 0; j < p; ++j) xtx[i][j] += r.weight * x[i] * x[j];
    }
  }
  const Solved s = solve(xtx, xty);
  ClosedForm f;
  f.a = s.x[0];
  f.b = s.x[1];
  f.c = intercept ? s.x[2] : 0;
  for (const FitRow& r : rows) {
    const double e = r.m - (f.a * r.sah + f.b * r.epo + f.c);
    f.ssr += r.weight * e * e;
  }
  const double sigma2 = f.ssr / double(rows.size() - p);
  f.covariance = s.inverse;
  for (auto& row : f.covariance)
    for (double& v : row) v *= sigma2;
  return f;
}

}  // namespace epobvh::test
