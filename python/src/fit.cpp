// Fitting alpha (and k, and an intercept) to a population of trees: columns of SAH, EPO and
// measured cost, as numpy arrays or a DataFrame's columns.

#include "epobvh/fit/fit.h"

#include <fmt/format.h>
#include <pybind11/stl.h>

#include <optional>

#include "bindings.h"
#include "epobvh/core/error.h"
#include "epobvh/fit/fit_csv.h"

namespace epobvh::python {

namespace {

using Column = py::array_t<double, py::array::c_style | py::array::forcecast>;

FitLoss loss_named(const std::string& s) {
  for (FitLoss l : {FitLoss::none, FitLoss::huber, FitLoss::cauchy})
    if (s == to_string(l)) return l;
  throw InputError(fmt::format("loss {}: must be none, huber or cauchy", s));
}

FitOptions options_of(const std::string& loss, double loss_scale, bool intercept,
                      bool leave_one_out) {
  return {loss_named(loss), loss_scale, intercept, leave_one_out};
}

FitResult fit_columns(const py::object& sah, const py::object& epo, const py::object& m,
                      const py::object& weight, const std::string& loss, double loss_scale,
                      bool intercept, bool leave_one_out) {
  const Column s = Column::ensure(sah), e = Column::ensure(epo), c = Column::ensure(m);
  const std::optional<Column> w =
      weight.is_none() ? std::nullopt : std::optional(Column::ensure(weight));
  const auto bad = [&](const Column& col) { return !col || col.size() != s.size(); };
  if (!s || bad(e) || bad(c) || (w && bad(*w)))
    throw InputError("sah, epo, m (and weight): expected numeric columns of one length");
  const py::ssize_t n = s.size();
  std::vector<FitRow> rows(n);
  for (py::ssize_t i = 0; i < n; ++i)
    rows[i] = {s.data()[i], e.data()[i], c.data()[i], w ? w->data()[i] : 1.0,
               fmt::format("row {}", i)};
  const FitOptions options = options_of(loss, loss_scale, intercept, leave_one_out);
  py::gil_scoped_release release;
  return fit_alpha(rows, options);
}

// The population of one scene and ray type of a results CSV, as `epobvh fit --scene --rays`.
FitResult fit_file(const std::string& path, const std::string& scene, const std::string& rays,
                   const std::string& ray_seed, const std::string& loss, double loss_scale,
                   bool intercept, bool leave_one_out) {
  const FitOptions options = options_of(loss, loss_scale, intercept, leave_one_out);
  py::gil_scoped_release release;
  return fit_alpha(read_fit_rows_csv(path, scene, rays, FitTarget::counts, {}, ray_seed), options);
}

}  // namespace

void bind_fit(py::module_& m) {
  py::class_<Correlation>(m, "Correlation")
      .def_readonly("pearson", &Correlation::pearson)
      .def_readonly("spearman", &Correlation::spearman);
  py::class_<ModelFit>(m, "ModelFit", "One model: m = k p, or m = c0 + k p (docs/fit.md)")
      .def_readonly("intercept", &ModelFit::intercept)
      .def_readonly("parameters", &ModelFit::parameters)
      .def_readonly("alpha", &ModelFit::alpha)
      .def_readonly("k", &ModelFit::k)
      .def_readonly("c0", &ModelFit::c0)
      .def_readonly("alpha_se", &ModelFit::alpha_se)
      .def_readonly("k_se", &ModelFit::k_se)
      .def_readonly("c0_se", &ModelFit::c0_se)
      .def_readonly("alpha_at_bound", &ModelFit::alpha_at_bound)
      .def_readonly("k_at_bound", &ModelFit::k_at_bound)
      .def_readonly("ssr", &ModelFit::ssr)
      .def_readonly("sigma", &ModelFit::sigma)
      .def_readonly("r2", &ModelFit::r2)
      .def_readonly("adjusted_r2", &ModelFit::adjusted_r2)
      .def_readonly("aicc", &ModelFit::aicc)
      .def_readonly("bic", &ModelFit::bic)
      .def_readonly("predictor", &ModelFit::predictor)
      .def_readonly("loo_rmse", &ModelFit::loo_rmse)
      .def_readonly("loo_mean_relative_error", &ModelFit::loo_mean_relative_error);
  py::class_<FitResult>(m, "FitResult")
      .def_readonly("rows", &FitResult::rows)
      .def_readonly("sah", &FitResult::sah)
      .def_readonly("epo", &FitResult::epo)
      .def_readonly("proportional", &FitResult::proportional)
      .def_property_readonly("intercept",
                             [](const FitResult& f) -> std::optional<ModelFit> {
                               if (!f.has_intercept_model) return std::nullopt;
                               return f.intercept;
                             })
      .def_readonly("delta_aicc", &FitResult::delta_aicc)
      .def_readonly("intercept_preferred", &FitResult::intercept_preferred)
      .def_readonly("preference", &FitResult::preference)
      .def("__str__", &fit_report_text);
  m.def("fit", &fit_columns, py::arg("sah"), py::arg("epo"), py::arg("m"),
        py::arg("weight") = py::none(), py::kw_only(), py::arg("loss") = "none",
        py::arg("loss_scale") = 0.0, py::arg("intercept") = true, py::arg("leave_one_out") = true,
        "Fits alpha to columns of SAH, EPO and measured cost per ray (fit_alpha, docs/fit.md)");
  m.def("fit_csv", &fit_file, py::arg("path"), py::arg("scene"), py::arg("rays"), py::kw_only(),
        py::arg("ray_seed") = "", py::arg("loss") = "none", py::arg("loss_scale") = 0.0,
        py::arg("intercept") = true, py::arg("leave_one_out") = true,
        "Fits alpha to the rows of one scene and ray set (type, and seed when the file holds "
        "several) of a results CSV (docs/fit.md)");
}

}  // namespace epobvh::python
