#include "epobvh/fit/populations.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "epobvh/core/error.h"
#include "epobvh/fit/correlation.h"

namespace epobvh {

namespace {

// The rows with only the terms at `keep` (indices into FitRow::terms).
std::vector<FitRow> with_terms(std::span<const FitRow> rows, const std::vector<std::size_t>& keep) {
  std::vector<FitRow> out(rows.begin(), rows.end());
  for (FitRow& r : out) {
    std::vector<double> t;
    for (std::size_t j : keep) t.push_back(r.terms[j]);
    r.terms = std::move(t);
  }
  return out;
}

TermGain gain(std::span<const FitRow> rows, const ModelFit& base, std::string name,
              const std::vector<std::string>& names, const std::vector<std::size_t>& keep) {
  TermGain g;
  g.term = std::move(name);
  FitOptions o;
  for (std::size_t j : keep) o.terms.push_back(names[j]);
  try {
    g.fit = fit_model(with_terms(rows, keep), false, o);
  } catch (const InputError& e) {
    g.note = e.what();
    return g;
  }
  g.partial_r2 = base.ssr > 0 ? 1 - g.fit.ssr / base.ssr : fit_nan;
  g.delta_aicc = base.aicc - g.fit.aicc;
  return g;
}

}  // namespace

const char* to_string(Population p) {
  switch (p) {
    case Population::similar_sah:
      return "similar-sah";
    case Population::object_splits:
      return "object-splits";
    case Population::spatial_splits:
      return "spatial-splits";
    case Population::all:
      break;
  }
  return "all";
}

Population parse_population(std::string_view name) {
  std::vector<std::string> valid;
  for (Population p : kPopulations) {
    if (name == to_string(p)) return p;
    valid.emplace_back(to_string(p));
  }
  throw InputError(fmt::format("unknown population '{}'; valid: {}", name, fmt::join(valid, ", ")));
}

std::vector<FitRow> select_population(std::span<const FitRow> rows, Population population,
                                      double sah_tolerance) {
  double best = std::numeric_limits<double>::infinity();
  for (const FitRow& r : rows) best = std::min(best, r.sah);
  std::vector<FitRow> out;
  for (const FitRow& r : rows) {
    const bool keep =
        population == Population::all ||
        (population == Population::similar_sah && r.sah <= best * (1 + sah_tolerance)) ||
        (population == Population::object_splits && !r.split_references) ||
        (population == Population::spatial_splits && r.split_references);
    if (keep) out.push_back(r);
  }
  return out;
}

PredictorComparison compare_with_sah(std::span<const FitRow> all) {
  const std::vector<FitRow> rows = with_terms(all, {});
  PredictorComparison c;
  c.p = fit_model(rows, false);
  FitOptions sah_only;
  sah_only.fixed_alpha = 0;
  c.sah = fit_model(rows, false, sah_only);
  std::vector<double> m, sah, epo;
  for (const FitRow& r : rows) {
    m.push_back(r.m);
    sah.push_back(r.sah);
    epo.push_back(r.epo);
  }
  c.sah_r = {pearson(sah, m), spearman(sah, m)};
  c.epo_r = {pearson(epo, m), spearman(epo, m)};
  c.p_beats_sah = c.p.loo_mean_relative_error < c.sah.loo_mean_relative_error;
  return c;
}

std::vector<TermGain> term_gains(std::span<const FitRow> rows,
                                 const std::vector<std::string>& names) {
  const ModelFit base = fit_model(with_terms(rows, {}), false);
  std::vector<TermGain> gains;
  std::vector<std::size_t> all;
  for (std::size_t j = 0; j < names.size(); ++j) {
    gains.push_back(gain(rows, base, names[j], names, {j}));
    all.push_back(j);
  }
  if (names.size() > 1) gains.push_back(gain(rows, base, "all", names, all));
  return gains;
}

}  // namespace epobvh
