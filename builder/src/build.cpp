#include "epobvh/builder/build.h"

#include <fmt/format.h>

#include <cmath>

#include "epobvh/builder/embree_builder.h"
#include "epobvh/builder/epo_builder.h"
#include "epobvh/builder/option_table.h"
#include "epobvh/builder/reinsertion.h"
#include "epobvh/builder/sah_builders.h"
#include "epobvh/core/coordinate_range.h"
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

Bvh build_lookahead(const std::vector<Triangle>& t, const BuildOptions& o) {
  if (!o.lookahead_epo) return build_lookahead_sah(t, o);
  EpoBuildStats stats;
  return build_lookahead_epo(t, o, stats);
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
      {{"lookahead",
        "splits scored on temporary subtrees (Wodniok and Goesele 2017), SAH or SAH+EPO cost, "
        "optional spatial splits (ours)"},
       build_lookahead},
  };
  return r;
}

std::string names() {
  std::string s;
  for (const Entry& e : registry()) s += (s.empty() ? "" : ", ") + e.info.name;
  return s + fmt::format(", each optionally with {}", kOptSuffix);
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

BuilderName split_builder_name(std::string_view name) {
  if (name.ends_with(kOptSuffix)) return {name.substr(0, name.size() - kOptSuffix.size()), true};
  return {name, false};
}

const std::vector<std::string>& builder_names() {
  static const std::vector<std::string> v = [] {
    std::vector<std::string> names;
    for (const Entry& e : registry()) names.push_back(e.info.name);
    for (const Entry& e : registry()) names.push_back(e.info.name + std::string(kOptSuffix));
    return names;
  }();
  return v;
}

void check(const BuildOptions& o) {
  for (const BuildOption& row : build_options())
    if (row.numeric() && !row.in_range(to_number(row.get(o))))
      throw row.error(row.text(o), row.requirement_for(to_number(row.get(o))));
  if (o.min_leaf > o.max_leaf) {
    const BuildOption& min_leaf = *find_build_option("min_leaf");
    throw min_leaf.error(min_leaf.text(o),
                         fmt::format("must be in [1, {}]", find_build_option("max_leaf")->flag()));
  }
}

// The loaders hold scenes to the coordinate range; a library caller may not have used them, and
// beyond it box areas overflow and every cost is NaN.
void check(const std::vector<Triangle>& triangles) {
  if (triangles.empty()) throw InputError("cannot build a tree over an empty scene");
  for (std::size_t i = 0; i < triangles.size(); ++i)
    for (const Vec3f& v : {triangles[i].v0, triangles[i].v1, triangles[i].v2})
      if (!within(v, kMaxSceneCoordinate))
        throw InputError(fmt::format(
            "triangle {} (0-based): vertex {} is not finite or outside the coordinate range "
            "|x| <= {:g} (docs/formats.md)",
            i, point_text(v), kMaxSceneCoordinate));
}

Bvh refine(Bvh bvh, const std::vector<Triangle>& triangles, std::string_view builder,
           const BuildOptions& o) {
  const BuilderName name = split_builder_name(builder);
  const BuildOption& final_treelet = *find_build_option("final_treelet");
  if (o.final_treelet > 0 && final_treelet.used_by(name.base) &&
      final_treelet.matters(name.base, o))
    bvh = final_treelet_round(bvh, triangles, o.cost, o.final_treelet, o.max_leaf);
  if (!name.optimized) return bvh;
  return optimize_reinsertion(bvh, triangles, reinsertion_options(o)).bvh;
}

Bvh build(const std::vector<Triangle>& triangles, std::string_view builder,
          const BuildOptions& options) {
  check(options);
  check(triangles);
  const BuilderName name = split_builder_name(builder);
  for (const Entry& e : registry()) {
    if (e.info.name != name.base) continue;
    ThreadLimit limit(options.threads);
    return refine(e.fn(triangles, options), triangles, builder, options);
  }
  throw InputError(fmt::format("unknown builder '{}'; valid builders: {}", builder, names()));
}

}  // namespace epobvh
