// The fit must never return a number the data cannot support: a population that does not
// determine (k, alpha[, c0]) is an InputError that says what is wrong with it.

#include <fmt/format.h>

#include <Eigen/Dense>
#include <cmath>

#include "epobvh/core/error.h"
#include "estimate.h"

namespace epobvh::fit_detail {
namespace {

std::string row_name(std::span<const FitRow> rows, std::size_t i) {
  return rows[i].label.empty() ? fmt::format("row {}", i + 1)
                               : fmt::format("row {} ({})", i + 1, rows[i].label);
}

void check_values(std::span<const FitRow> rows, std::size_t terms) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const FitRow& r = rows[i];
    if (!std::isfinite(r.sah) || !std::isfinite(r.epo) || !std::isfinite(r.m))
      throw InputError(fmt::format("fit: {} has a non-finite value (sah {}, epo {}, m {})",
                                   row_name(rows, i), r.sah, r.epo, r.m));
    if (r.terms.size() != terms)
      throw InputError(fmt::format("fit: {} has {} term values, the model has {} terms",
                                   row_name(rows, i), r.terms.size(), terms));
    for (std::size_t j = 0; j < terms; ++j)
      if (!std::isfinite(r.terms[j]))
        throw InputError(fmt::format("fit: {} has a non-finite value of term {}: {}",
                                     row_name(rows, i), j + 1, r.terms[j]));
    if (!(r.weight > 0) || !std::isfinite(r.weight))
      throw InputError(fmt::format("fit: {} has weight {}; weights must be finite and > 0",
                                   row_name(rows, i), r.weight));
  }
}

bool all_alike(std::span<const FitRow> rows) {
  for (const FitRow& r : rows)
    if (r.sah != rows[0].sah || r.epo != rows[0].epo || r.m != rows[0].m) return false;
  return true;
}

bool m_constant(std::span<const FitRow> rows) {
  for (const FitRow& r : rows)
    if (r.m != rows[0].m) return false;
  return true;
}

// Rank of the weighted design [SAH, EPO (, 1) (, terms)] with unit-norm columns, so that the
// threshold is relative and the units of SAH and EPO (which differ by 10-70x) do not matter.
// With alpha held the predictor at that alpha is one column instead of SAH and EPO.
Eigen::Index design_rank(std::span<const FitRow> rows, bool intercept, std::size_t terms,
                         double fixed_alpha) {
  const bool fixed = fixed_alpha == fixed_alpha;
  const Eigen::Index lead = fixed ? 1 : 2, first_term = lead + intercept;
  const Eigen::Index n = Eigen::Index(rows.size()), q = first_term + Eigen::Index(terms);
  Eigen::MatrixXd x(n, q);
  for (Eigen::Index i = 0; i < n; ++i) {
    const FitRow& r = rows[std::size_t(i)];
    const double sw = std::sqrt(r.weight);
    if (fixed) {
      x(i, 0) = sw * ((1 - fixed_alpha) * r.sah + fixed_alpha * r.epo);
    } else {
      x(i, 0) = sw * r.sah;
      x(i, 1) = sw * r.epo;
    }
    if (intercept) x(i, lead) = sw;
    for (std::size_t j = 0; j < terms; ++j) x(i, first_term + Eigen::Index(j)) = sw * r.terms[j];
  }
  for (Eigen::Index j = 0; j < q; ++j) {
    const double norm = x.col(j).norm();
    if (norm > 0) x.col(j) /= norm;
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x);
  qr.setThreshold(1e-9);
  return qr.rank();
}

}  // namespace

void check_population(std::span<const FitRow> rows, bool intercept, std::size_t terms,
                      double fixed_alpha) {
  const bool fixed = fixed_alpha == fixed_alpha;
  const std::size_t p = 1 + !fixed + intercept + terms;
  const std::string model = fmt::format("{}{}", intercept ? "m = c0 + k*p" : "m = k*p",
                                        terms ? fmt::format(" + {} terms", terms) : "");
  if (rows.size() < p + 1)
    throw InputError(
        fmt::format("fit: the model {} has {} parameters and needs at least {} trees, got {}",
                    model, p, p + 1, rows.size()));
  check_values(rows, terms);
  if (all_alike(rows))
    throw InputError(fmt::format(
        "fit: all {} trees have the same SAH, EPO and m: the population cannot separate SAH "
        "from EPO (build trees that differ)",
        rows.size()));
  if (m_constant(rows))
    throw InputError(
        fmt::format("fit: m is {} for every one of the {} trees: there is no variation to explain",
                    rows[0].m, rows.size()));
  const Eigen::Index rank = design_rank(rows, intercept, terms, fixed_alpha);
  if (rank < Eigen::Index(p))
    throw InputError(fmt::format(
        "fit: the design of {} is rank-deficient (rank {} of {}) over the {} trees: {}, so {} "
        "not identifiable",
        model, rank, p, rows.size(),
        terms       ? "SAH, EPO, the terms (and a constant) are linearly dependent"
        : intercept ? "SAH, EPO and a constant are linearly dependent (SAH and EPO lie on a line)"
                    : "SAH and EPO are proportional (collinear)",
        terms || fixed ? "the coefficients are" : "alpha is"));
}

}  // namespace epobvh::fit_detail
