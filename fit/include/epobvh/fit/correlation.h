#pragma once
// Correlation coefficients used to judge how well a cost metric ranks trees.

#include <span>

namespace epobvh {

// Pearson's r; NaN when either sample has zero variance or the sizes differ or are below 2.
double pearson(std::span<const double> x, std::span<const double> y);

// Spearman's rho: Pearson's r of the ranks, ties getting the average of the ranks they span.
double spearman(std::span<const double> x, std::span<const double> y);

}  // namespace epobvh
