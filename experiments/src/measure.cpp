// The adapter between the experiment runner and the metric libraries: the only file that knows
// their API. Per scene it generates the rays once (or reloads them) and traces them once with
// Embree's intersector; per tree it computes SAH, exact EPO and the counting traversal of every
// set, whose hits are compared with the stored Embree hits, and the timing kernel's time per ray.

#include "epobvh/experiments/measure.h"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <type_traits>

#include "epobvh/core/error.h"
#include "epobvh/metrics/camera.h"
#include "epobvh/metrics/embree_reference.h"
#include "epobvh/metrics/epo.h"
#include "epobvh/metrics/ray_stats.h"
#include "epobvh/metrics/rays.h"
#include "epobvh/metrics/sampled_epo.h"
#include "epobvh/metrics/timed_trace.h"
#include "epobvh/metrics/trace.h"
#include "epobvh/metrics/wide_metrics.h"
#include "epobvh/metrics/wide_traversal.h"

namespace epobvh {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

RaySetSpec to_spec(const RaySetEntry& e) {
  RaySetSpec s =
      parse_ray_spec(e.type == "primary" ? fmt::format("primary:{}x{}", e.width, e.height)
                                         : fmt::format("{}:{}", e.type, e.count))
          .front();
  return s;
}

RayOptions ray_options(const Scene& scene, const std::string& camera, std::uint64_t seed) {
  RayOptions o;
  o.seed = seed;
  if (!camera.empty()) {
    const Boxf bounds = summarize(scene).bounds;
    o.camera = parse_camera(camera, "camera", default_camera(bounds));
    o.has_camera = true;
  }
  return o;
}

// The saved rays, if they are there, belong to this scene and are the sets asked for.
bool matches(const RayFile& f, const Scene& scene, const std::vector<RaySetEntry>& entries) {
  if (f.scene_fingerprint != fingerprint(scene.triangles) || f.sets.size() != entries.size())
    return false;
  for (std::size_t i = 0; i < entries.size(); ++i)
    if (to_string(f.sets[i].kind) != entries[i].type || f.sets[i].seed != entries[i].seed ||
        f.sets[i].rays.size() != entries[i].count)
      return false;
  return true;
}

// The saved rays when they are intact and the ones asked for; otherwise generated (and saved). A
// file that does not read (truncated by an interrupted run, edited, of an older version) or holds
// other rays is replaced, and `notes` says why.
std::vector<RaySet> make_rays(const Scene& scene, const std::vector<RaySetEntry>& entries,
                              const std::string& camera, const std::string& ray_dir,
                              std::vector<std::string>& notes) {
  const std::string file = ray_dir.empty() ? "" : ray_dir + "/rays.bin";
  if (!file.empty() && std::filesystem::exists(file)) {
    try {
      RayFile f = read_rays(file);
      if (matches(f, scene, entries)) return std::move(f.sets);
      notes.push_back(fmt::format("{}: other rays or another scene: generated again", file));
    } catch (const InputError& e) {
      notes.push_back(fmt::format("{}: generated again", e.what()));
    }
  }
  RayFile f;
  f.scene_fingerprint = fingerprint(scene.triangles);
  for (const RaySetEntry& e : entries)
    f.sets.push_back(
        generate_rays(scene.triangles, to_spec(e), ray_options(scene, camera, e.seed)));
  if (!file.empty()) {
    std::filesystem::create_directories(ray_dir);
    // Cells computed at once on one scene may all find its rays damaged and write them.
    const std::string tmp = fmt::format("{}.tmp.{}", file, ::getpid());
    write_rays(tmp, f);
    std::filesystem::rename(tmp, file);
  }
  return std::move(f.sets);
}

// The timing kernel on one set; its hits must be the counting kernel's.
void time_set(const FastTraverser& fast, const RaySet& rays, int repeats, const TraceCounts& counts,
              RaySetMeasurement& r) {
  const TraceTiming timed = time_trace(fast, rays, repeats);
  if (first_disagreement(timed, counts) != rays.rays.size())
    throw std::logic_error(
        fmt::format("the timing kernel's hits on the {} rays differ from the "
                    "counting kernel's",
                    r.set.type));
  r.time_per_ray_1t = timed.ns_per_ray_1t * 1e-9;
  r.time_per_ray = timed.ns_per_ray * 1e-9;
}

// What measuring a tree's rays needs of the scene bench.
struct MeasureInput {
  const std::vector<RaySet>& rays;
  const std::vector<RaySetEntry>& entries;
  const std::vector<EmbreeReference::Result>& embree;
  const CostConstants& cost;
  int timing_repeats;
};

}  // namespace

const std::vector<std::string>& ray_set_types() {
  static const std::vector<std::string> t = {to_string(RayKind::primary),
                                             to_string(RayKind::diffuse), to_string(RayKind::ao)};
  return t;
}

struct SceneBench::Impl {
  Scene scene;
  std::vector<RaySetEntry> entries;
  CostConstants cost;
  std::string camera;
  int timing_repeats = 0;
  std::vector<RaySet> rays;
  std::vector<EmbreeReference::Result> embree;  // Embree's answers per set, traced once
  double prepare_seconds = 0;
  std::vector<std::string> notes;

  MeasureInput input() const { return {rays, entries, embree, cost, timing_repeats}; }
};

SceneBench::SceneBench(Scene scene, const std::vector<RaySetEntry>& rays, const CostConstants& cost,
                       const std::string& camera, const std::string& ray_dir, int timing_repeats)
    : impl_(std::make_unique<Impl>()) {
  const auto start = Clock::now();
  Impl& b = *impl_;
  b.scene = std::move(scene);
  b.entries = rays;
  b.cost = cost;
  b.camera = camera;
  b.timing_repeats = timing_repeats;
  b.rays = make_rays(b.scene, rays, camera, ray_dir, b.notes);
  const EmbreeReference embree(b.scene.triangles);
  for (const RaySet& set : b.rays) b.embree.push_back(embree.trace(set));
  b.prepare_seconds = since(start);
}

SceneBench::~SceneBench() = default;

const Scene& SceneBench::scene() const { return impl_->scene; }
double SceneBench::prepare_seconds() const { return impl_->prepare_seconds; }
const std::vector<std::string>& SceneBench::notes() const { return impl_->notes; }

namespace {

template <typename Tree>
void measure_rays(const Tree& tree, const EpoSampler* sampler, const FastTraverser* fast,
                  const MeasureInput& b, TreeMeasurement& m) {
  for (std::size_t i = 0; i < b.rays.size(); ++i) {
    const TraceCounts counts = trace(tree, b.rays[i]);
    const RayTypeStats s = ray_stats(b.rays[i], counts, b.cost);
    RaySetMeasurement r;
    r.set = b.entries[i];
    r.nodes_per_ray = s.mean_inner;
    r.tris_per_ray = s.mean_tris;
    r.leaves_per_ray = s.mean_leaves;
    r.m_mean = s.mean_cost;
    r.m_stddev = s.stddev_cost;
    r.lcv = s.lcv;
    r.hit_rate = s.rays ? double(s.hits) / double(s.rays) : 0;
    r.leaves_per_hit_ray = s.mean_leaves_hit;
    r.leaves_per_miss_ray = s.mean_leaves_miss;
    r.tris_per_hit_ray = s.mean_tris_hit;
    r.tris_per_miss_ray = s.mean_tris_miss;
    r.m_oracle = oracle_cost(tree, b.rays[i], counts, b.cost);
    if (sampler) r.epo_sampled = sampler->mean(b.rays[i], counts, b.cost);
    r.embree_agreement = agreement(b.rays[i], counts, b.embree[i]);
    r.trace_seconds = counts.seconds;
    if (fast) time_set(*fast, b.rays[i], b.timing_repeats, counts, r);
    m.rays.push_back(r);
  }
}

}  // namespace

TreeMeasurement SceneBench::measure(const Bvh& bvh) const {
  const Impl& b = *impl_;
  TreeMeasurement m;
  m.stats = tree_stats(bvh, b.cost);
  const auto epo_start = Clock::now();
  EpoOptions eo;
  eo.cost = b.cost;
  eo.worst = 0;
  m.epo = epo(bvh, b.scene.triangles, eo).epo;
  m.epo_seconds = since(epo_start);
  std::optional<FastTraverser> fast;
  if (b.timing_repeats > 0) fast.emplace(bvh, b.scene.triangles);
  const EpoSampler sampler(bvh);
  measure_rays(Traverser(bvh, b.scene.triangles), &sampler, fast ? &*fast : nullptr, b.input(), m);
  return m;
}

TreeMeasurement SceneBench::measure(const WideBvh& wide) const {
  const Impl& b = *impl_;
  TreeMeasurement m;
  const WideTreeStats st = wide_tree_stats(wide, b.cost);
  m.stats.sah = st.sah;
  m.stats.inner = st.nodes;
  m.stats.leaves = st.leaves;
  m.stats.nodes = st.nodes + st.leaves;
  m.stats.refs = st.refs;
  m.stats.max_depth = st.max_depth;
  m.stats.mean_leaf_depth = st.mean_leaf_depth;
  m.stats.leaf_sizes = st.leaf_sizes;
  const auto epo_start = Clock::now();
  m.epo = wide_epo(wide, b.scene.triangles, b.cost).epo;
  m.epo_seconds = since(epo_start);
  // The timing kernel and the sampled EPO take binary trees: a wide tree's columns stay empty.
  measure_rays(WideTraverser(wide, b.scene.triangles), nullptr, nullptr, b.input(), m);
  return m;
}

std::vector<std::string> save_scene_rays(const Scene& scene, const std::vector<RaySetEntry>& rays,
                                         const std::string& camera, const std::string& ray_dir) {
  std::vector<std::string> notes;
  make_rays(scene, rays, camera, ray_dir, notes);
  return notes;
}

template <typename Layout>
Heatmap SceneBench::heatmap_of(const Layout& layout, int width, int height) const {
  using Tree = std::conditional_t<std::is_same_v<Layout, WideBvh>, WideTraverser, Traverser>;
  const Impl& b = *impl_;
  RaySetSpec spec;
  spec.kind = RayKind::primary;
  spec.width = std::uint32_t(width);
  spec.height = std::uint32_t(height);
  spec.count = spec.width * std::uint64_t(spec.height);
  const RaySet rays = generate_rays(b.scene.triangles, spec, ray_options(b.scene, b.camera, 1));
  const Tree tree(layout, b.scene.triangles);
  Heatmap h;
  h.width = width;
  h.height = height;
  h.cost = ray_costs(trace(tree, rays), b.cost);
  return h;
}

Heatmap SceneBench::heatmap(const Bvh& bvh, int width, int height) const {
  return heatmap_of(bvh, width, height);
}
Heatmap SceneBench::heatmap(const WideBvh& wide, int width, int height) const {
  return heatmap_of(wide, width, height);
}

}  // namespace epobvh
