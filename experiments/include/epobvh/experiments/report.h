#pragma once
// The report of a finished run: alpha fitted per scene and ray type (fit/fit.h) into
// RESULTS_DIR/fit.csv and fit.json, then the Markdown report, the LaTeX (booktabs) tables and the
// matplotlib plots written by experiments/report/report.py into RESULTS_DIR/report/.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace epobvh {

// Fits m_mean ≈ k * ((1 - alpha) * SAH + alpha * EPO) (and the model with an intercept) for every
// (scene, rays) group of the results rows; a group the model cannot be fitted to gets a row whose
// "note" says why. One object per group, in the order the groups first appear.
nlohmann::ordered_json fit_groups(const nlohmann::ordered_json& rows);

// Per (scene, ray type) and population (populations.h): p against SAH alone by leave-one-out,
// and what each candidate extra term adds (partial R², ΔAICc, LOO); the report's
// populations.csv and terms.csv.
struct PopulationTables {
  nlohmann::ordered_json populations, terms;
};
PopulationTables population_tables(const nlohmann::ordered_json& rows);

struct ReportOptions {
  std::string python = "/usr/bin/python3";  // Debian's, with python3-matplotlib and python3-pandas
  std::string script;  // "": $EPOBVH_REPORT_SCRIPT, else the source tree's, else the installed one
};

// Writes fit.csv and fit.json, runs the report script and returns the path of report.md. Throws
// InputError when the folder holds no results, or when Python, matplotlib or pandas is missing
// (saying how to install them).
std::string write_report(const std::string& results_dir, const ReportOptions& options = {});

}  // namespace epobvh
