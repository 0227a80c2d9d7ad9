#pragma once
// Populations of trees that can separate SAH from EPO, and the questions asked of them: does
// p = (1 - alpha) SAH + alpha EPO predict m better than SAH alone, and how much of what p leaves
// unexplained does each extra term explain (docs/fit.md, "Populations and extra terms").
//
// A population of all builders rides on its clusters: object-split trees and spatial-split trees
// differ in SAH and EPO together, so a fit across them can look good without telling the two
// apart. Within a cluster, or among trees of nearly the same SAH, EPO has to earn its weight.

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "epobvh/fit/fit.h"

namespace epobvh {

enum class Population { all, similar_sah, object_splits, spatial_splits };
inline constexpr Population kPopulations[] = {Population::all, Population::similar_sah,
                                              Population::object_splits,
                                              Population::spatial_splits};
const char* to_string(Population population);
// Throws InputError listing the valid names.
Population parse_population(std::string_view name);

// The rows of the population, in their order: similar_sah keeps the trees whose SAH is at most
// (1 + sah_tolerance) times the lowest SAH of `rows`; object_splits and spatial_splits split by
// FitRow::split_references.
std::vector<FitRow> select_population(std::span<const FitRow> rows, Population population,
                                      double sah_tolerance = 0.05);

// m ≈ k p (alpha fitted) against m ≈ k SAH (alpha held at 0), both with leave-one-out; the rows'
// terms are not used.
struct PredictorComparison {
  ModelFit p, sah;
  Correlation sah_r, epo_r;  // of m with SAH and with EPO
  // p's leave-one-out mean relative error is below SAH's: EPO adds predictive power.
  bool p_beats_sah = false;
};
// Throws InputError when the rows cannot be fitted (fit_model's reasons).
PredictorComparison compare_with_sah(std::span<const FitRow> rows);

// What one extra term x adds to m ≈ k p: m ≈ k p + b x fitted to the same trees.
struct TermGain {
  std::string term;
  ModelFit fit;  // m ≈ k p + b x
  // The share of p's residual sum of squares the term removes: 1 - SSR(p + x) / SSR(p).
  double partial_r2 = fit_nan;
  double delta_aicc = fit_nan;  // AICc(p) - AICc(p + x): > 2 says the term is worth its parameter
  std::string note;             // why the term could not be fitted, when it could not
};
// One entry per term of `names` (rows hold their values in FitRow::terms, in that order), then,
// with more than one term, one for all of them together ("all"). Throws InputError when m ≈ k p
// itself cannot be fitted.
std::vector<TermGain> term_gains(std::span<const FitRow> rows,
                                 const std::vector<std::string>& names);

}  // namespace epobvh
