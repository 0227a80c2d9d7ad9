#include "epobvh/builder/build.h"

#include <fmt/format.h>

#include <cmath>

#include "epobvh/builder/embree_builder.h"
#include "epobvh/builder/epo_builder.h"
#include "epobvh/builder/sah_builders.h"
#include "epobvh/core/error.h"
#include "epobvh/core/parallel.h"

namespace epobvh {

namespace {

using BuildFn = Bvh (*)(const std::vector<Triangle>&, const BuildOptions&);

struct Entry {
  BuilderInfo info;
  BuildFn fn;
};

template <EmbreeQuality Q>
Bvh embree(const std::vector<Triangle>& t, const BuildOptions& o) {
  return build_embree(t, Q, o);
}

const std::vector<Entry>& registry() {
  static const std::vector<Entry> r = {
      {{"sah", "binned SAH, object splits (ours)"}, build_binned_sah},
      {{"sweep", "full-sweep SAH over every object split on all axes (ours)"}, build_sweep_sah},
      {{"median", "object median on the longest axis (ours)"}, build_median},
      {{"sbvh", "binned SAH with spatial splits (SBVH, Stich et al. 2009; ours)"},
       [](const std::vector<Triangle>& t, const BuildOptions& o) { return build_sbvh(t, o); }},
      {{"embree-low", "Embree rtcBuildBVH LOW: Morton"}, embree<EmbreeQuality::low>},
      {{"embree-medium", "Embree rtcBuildBVH MEDIUM: binned SAH"}, embree<EmbreeQuality::medium>},
      {{"embree-high", "Embree rtcBuildBVH HIGH: SAH with spatial splits"},
       embree<EmbreeQuality::high>},
      {{"epo", "binned SAH+EPO split cost, optional EPO-aware spatial and pre-splits (ours)"},
       build_epo},
  };
  return r;
}

std::string names() {
  std::string s;
  for (const Entry& e : registry()) s += (s.empty() ? "" : ", ") + e.info.name;
  return s;
}

}  // namespace

const std::vector<BuilderInfo>& builders() {
  static const std::vector<BuilderInfo> infos = [] {
    std::vector<BuilderInfo> v;
    for (const Entry& e : registry()) v.push_back(e.info);
    return v;
  }();
  return infos;
}

void check(const BuildOptions& o) {
  auto bad = [](const char* opt, auto value, const char* want) {
    throw InputError(fmt::format("option {} = {}: {}", opt, value, want));
  };
  if (o.max_leaf < 1 || o.max_leaf > 32) bad("--max-leaf", o.max_leaf, "must be in [1, 32]");
  if (o.min_leaf < 1 || o.min_leaf > o.max_leaf)
    bad("--min-leaf", o.min_leaf, "must be in [1, --max-leaf]");
  if (o.bins < 2 || o.bins > 256) bad("--bins", o.bins, "must be in [2, 256]");
  if (!(o.cost.c_t > 0) || !std::isfinite(o.cost.c_t)) bad("--ct", o.cost.c_t, "must be > 0");
  if (!(o.cost.c_i > 0) || !std::isfinite(o.cost.c_i)) bad("--ci", o.cost.c_i, "must be > 0");
  if (!(o.alpha >= 0 && o.alpha <= 1)) bad("--alpha", o.alpha, "must be in [0, 1]");
  if (!(o.spatial_price >= 0 && o.spatial_price <= 1e6))
    bad("--spatial-price", o.spatial_price, "must be in [0, 1e6]");
  if (!(o.spatial_overlap_threshold >= 0 && o.spatial_overlap_threshold <= 1))
    bad("--spatial-overlap", o.spatial_overlap_threshold, "must be in [0, 1]");
  if (!(o.max_refs == 0 || (o.max_refs >= 1 && o.max_refs <= 8)))
    bad("--max-refs", o.max_refs, "must be 0 (no cap) or in [1, 8]");
  if (!(o.presplit_budget >= 0 && o.presplit_budget <= 4))
    bad("--presplit", o.presplit_budget, "must be in [0, 4]");
  if (o.threads < 0) bad("--threads", o.threads, "must be >= 0 (0: all cores)");
}

Bvh build(const std::vector<Triangle>& triangles, std::string_view builder,
          const BuildOptions& options) {
  check(options);
  if (triangles.empty()) throw InputError("cannot build a tree over an empty scene");
  for (const Entry& e : registry()) {
    if (e.info.name != builder) continue;
    ThreadLimit limit(options.threads);
    return e.fn(triangles, options);
  }
  throw InputError(fmt::format("unknown builder '{}'; valid builders: {}", builder, names()));
}

}  // namespace epobvh
