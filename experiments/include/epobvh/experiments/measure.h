#pragma once
// Evaluating one tree for the experiments: SAH and the tree's counts, exact EPO, and the counting
// traversal of every ray set (nodes and triangles per ray, measured cost, LCV, agreement with
// Embree's intersector). This is the one place that calls the metric libraries; the experiment
// runner only sees the structs below.

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "epobvh/core/bvh.h"
#include "epobvh/core/cost.h"
#include "epobvh/core/scene.h"
#include "epobvh/core/wide_bvh.h"
#include "epobvh/experiments/config.h"
#include "epobvh/metrics/sah.h"

namespace epobvh {

// The ray types a config's [[rays]] may name.
const std::vector<std::string>& ray_set_types();

struct RaySetMeasurement {
  RaySetEntry set;
  double nodes_per_ray = 0;   // inner nodes visited (one pair of child-box tests each: c_t)
  double tris_per_ray = 0;    // ray-triangle tests
  double leaves_per_ray = 0;  // leaves visited
  double m_mean = 0;          // measured cost per ray: c_t * nodes_per_ray + c_i * tris_per_ray
  double m_stddev = 0;        // its population standard deviation over the rays
  double lcv = 0;             // leaf count variability: std. deviation of leaves per ray
  double hit_rate = 0;        // fraction of rays that hit a triangle
  // leaves_per_ray and tris_per_ray over the rays that hit, and over those that miss (NaN when
  // there are none)
  double leaves_per_hit_ray = 0, leaves_per_miss_ray = 0, tris_per_hit_ray = 0,
         tris_per_miss_ray = 0;
  double m_oracle = 0;  // oracle_cost(): m had every ray known its hit distance (trace.h)
  // EpoSampler::mean(): EPO's integrand at the rays' hit points; NaN for wide trees
  double epo_sampled = std::numeric_limits<double>::quiet_NaN();
  double embree_agreement = 0;  // fraction of rays whose hit agrees with Embree's intersector
  double trace_seconds = 0;
  // The timing kernel's trace time per ray (median of the config's repeats), on one thread and
  // on all; NaN when not timed.
  double time_per_ray_1t = std::numeric_limits<double>::quiet_NaN();
  double time_per_ray = std::numeric_limits<double>::quiet_NaN();
};

struct TreeMeasurement {
  TreeStats stats;  // SAH, node, leaf and reference counts, depths
  double epo = 0;
  double epo_seconds = 0;
  std::vector<RaySetMeasurement> rays;  // in the config's ray-set order
};

// Per-pixel traversal cost of one tree (row-major, width * height), for the report's heat maps.
struct Heatmap {
  int width = 0, height = 0;
  std::vector<float> cost;
};

// A scene with its ray sets, generated once and shared by every tree measured on it.
class SceneBench {
 public:
  // `camera` (parse_camera() syntax, "" for default_camera()) aims the primary rays and the heat
  // maps. `ray_dir`, when not empty, is where the generated rays are saved and reloaded from.
  // `timing_repeats` > 0 also times every set with the timing kernel.
  SceneBench(Scene scene, const std::vector<RaySetEntry>& rays, const CostConstants& cost,
             const std::string& camera, const std::string& ray_dir, int timing_repeats = 0);
  ~SceneBench();
  SceneBench(const SceneBench&) = delete;
  SceneBench& operator=(const SceneBench&) = delete;

  const Scene& scene() const;
  double prepare_seconds() const;  // generating (or loading) the rays, Embree's reference hits
  // Why saved rays were not used ("OUT/rays/.../rays.bin: byte N: checksum mismatch ...").
  const std::vector<std::string>& notes() const;
  TreeMeasurement measure(const Bvh& bvh) const;
  // A wide tree (config key `width`): the wide SAH and EPO (wide_metrics.h), `inner` its wide
  // nodes, `nodes` those and its leaves, and the wide kernel's counts.
  TreeMeasurement measure(const WideBvh& wide) const;
  Heatmap heatmap(const Bvh& bvh, int width, int height) const;
  Heatmap heatmap(const WideBvh& wide, int width, int height) const;

 private:
  template <typename Layout>
  Heatmap heatmap_of(const Layout& layout, int width, int height) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The ray sets a SceneBench of these arguments uses, generated (or found intact) and saved under
// `ray_dir` without tracing them: what a plan prepares once per scene for its cells. Returns
// SceneBench::notes().
std::vector<std::string> save_scene_rays(const Scene& scene, const std::vector<RaySetEntry>& rays,
                                         const std::string& camera, const std::string& ray_dir);

}  // namespace epobvh
