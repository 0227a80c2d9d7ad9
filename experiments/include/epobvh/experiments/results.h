#pragma once
// The tidy results: one row per scene x tree x ray type with every metric, measured cost, LCV,
// Embree agreement and the build, EPO and trace times. docs/experiments.md lists the columns.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "epobvh/experiments/config.h"
#include "epobvh/experiments/measure.h"

namespace epobvh {

// The columns, in the order of the CSV, the JSON and the cells' rows.
const std::vector<std::string>& result_columns();

// The columns that are times: they differ between runs, everything else is the same bits.
bool is_timing_column(const std::string& column);

// The rows of one cell (one per ray set), each an object with result_columns() in order.
nlohmann::ordered_json result_rows(const SceneEntry& scene, const Scene& loaded,
                                   const TreeSpec& tree, double build_seconds,
                                   const TreeMeasurement& m);

// Writes the rows (an array of row objects) as CSV with a header line and as a JSON array; both
// through a temporary file and a rename, so a reader never sees half a file.
void write_results_csv(const std::string& path, const nlohmann::ordered_json& rows);
void write_results_json(const std::string& path, const nlohmann::ordered_json& rows);

// A number, or null (an empty CSV field) where it is NaN or infinite: a standard error on a bound,
// a mean over no rays, a set that was not timed.
nlohmann::ordered_json finite_or_null(double x);

// Writes `rows` (objects) as CSV with the given columns; a missing or null value is an empty field.
void write_csv(const std::string& path, const std::vector<std::string>& columns,
               const nlohmann::ordered_json& rows);

// Writes `text` to `path` atomically: a temporary file in the same folder, then a rename.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace epobvh
