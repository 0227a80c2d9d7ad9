#pragma once
// Reading the fit input from the tidy results CSV (one row per scene x tree x ray type) that the
// experiments write. Columns are found by header name; docs/fit.md lists them.

#include <string>
#include <vector>

#include "epobvh/fit/fit.h"

namespace epobvh {

// The measured cost m a fit explains: the counting kernel's m_mean (c_t inner + c_i tris per
// ray), or the timing kernel's trace time per ray on one thread (column time_per_ray_1t_s, read
// in nanoseconds so that k is of order one), what Aila et al. fitted to.
enum class FitTarget { counts, time };
const char* to_string(FitTarget target);

// The results column m is read from for a target, the factor into the fit's unit, and what to
// tell someone whose results lack it.
struct FitTargetColumn {
  const char* column;
  double scale;
  const char* hint;
};
FitTargetColumn target_column(FitTarget target);

// The rows of one ray set of one scene: the population one fit is made from. A set is its type
// and, where the results have the column, its seed (several seeds of one type are several sets).
struct FitGroup {
  std::string scene, rays;
  std::string ray_seed;  // as written in the ray_seed column; empty without the column
  std::vector<FitRow> rows;
};

// Every row, grouped by (scene, rays, ray_seed) in the order the groups first appear. Throws
// InputError naming the file, the line and the column of the first problem. `terms` names columns
// read into FitRow::terms, in that order. FitRow::split_references is refs > triangles where both
// columns are there.
std::vector<FitGroup> read_fit_groups_csv(const std::string& path,
                                          FitTarget target = FitTarget::counts,
                                          const std::vector<std::string>& terms = {});

// The rows whose `scene` and `rays` columns equal the given values (and `ray_seed`, unless it is
// empty), in file order. Throws InputError naming the file, the line and the column of the first
// problem, when no row matches (listing the scenes and ray types present), and when the rows
// are of several ray seeds and none is given.
std::vector<FitRow> read_fit_rows_csv(const std::string& path, const std::string& scene,
                                      const std::string& rays, FitTarget target = FitTarget::counts,
                                      const std::vector<std::string>& terms = {},
                                      const std::string& ray_seed = {});

}  // namespace epobvh
