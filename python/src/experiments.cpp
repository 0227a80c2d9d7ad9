// Batch experiments: the submodule `experiment`, run and report as `epobvh experiment` does them.

#include <pybind11/stl.h>

#include "bindings.h"
#include "epobvh/experiments/report.h"
#include "epobvh/experiments/run.h"

namespace epobvh::python {

namespace {

py::dict run(const std::string& config, const std::optional<std::string>& out, int threads,
             bool force, bool save_rays, bool progress) {
  RunSummary s;
  {
    py::gil_scoped_release release;
    s = run_experiment(config, out.value_or(default_out_dir(config)),
                       {threads, progress ? stderr : nullptr, save_rays, force});
  }
  return py::dict(py::arg("cells") = s.cells, py::arg("computed") = s.computed,
                  py::arg("skipped") = s.skipped, py::arg("rows") = s.rows,
                  py::arg("seconds") = s.seconds, py::arg("results_csv") = s.results_csv,
                  py::arg("results_json") = s.results_json);
}

}  // namespace

void bind_experiments(py::module_& m) {
  py::module_ e = m.def_submodule("experiment", "Batch experiments (docs/experiments.md)");
  e.def("run", &run, py::arg("config"), py::arg("out") = py::none(), py::kw_only(),
        py::arg("threads") = 0, py::arg("force") = false, py::arg("save_rays") = true,
        py::arg("progress") = false,
        "Runs (or resumes) a config's cells into OUT (default out/<config stem>); a summary dict");
  e.def(
      "report", [](const std::string& dir) { return write_report(dir); }, py::arg("results_dir"),
      py::call_guard<py::gil_scoped_release>(),
      "Fits alpha per scene and ray type and writes the report; the path of report.md");
}

}  // namespace epobvh::python
