#pragma once
// The JSON objects the subcommands write (keys documented in docs/cli.md).

#include <nlohmann/json.hpp>

#include "epobvh/builder/options.h"
#include "epobvh/core/scene.h"
#include "epobvh/metrics/predictor.h"
#include "epobvh/metrics/ray_stats.h"
#include "epobvh/metrics/sah.h"
#include "epobvh/metrics/wide_metrics.h"

namespace epobvh::cli {

nlohmann::json to_json(const Scene& scene, const SceneSummary& summary);
nlohmann::json to_json(const BuildOptions& o);
nlohmann::json to_json(const TreeStats& st);
// A wide tree's statistics, with its `width`.
nlohmann::json to_json(const WideTreeStats& st, std::uint32_t width);
nlohmann::json to_json(const WideEpoResult& epo);
nlohmann::json to_json(const EpoResult& epo);
// The tree's statistics with `epo`, `alpha`, `predictor` and the timings: `metrics`' object.
nlohmann::json to_json(const MetricsReport& r);
nlohmann::json to_json(const RayTypeStats& st);
nlohmann::json to_json(const std::vector<RayTypeStats>& sets);

// Writes `j` to `path` (pretty-printed); throws InputError when the file cannot be written.
void write_json(const std::string& path, const nlohmann::json& j);

}  // namespace epobvh::cli
