// Scenes: loaded from files and builtin specs, or made from numpy arrays and checked as the
// loaders check a file's triangles (make_scene).

#include <fmt/format.h>
#include <pybind11/stl.h>

#include <optional>

#include "bindings.h"
#include "epobvh/core/builtin_scenes.h"
#include "epobvh/core/coordinate_range.h"
#include "epobvh/core/error.h"
#include "epobvh/core/scene_io.h"

namespace epobvh::python {

namespace {

using FloatRows = py::array_t<float, py::array::c_style | py::array::forcecast>;
using IndexRows = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

std::string shape_text(const py::array& a) {
  std::string s;
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return "(" + s + (a.ndim() == 1 ? ",)" : ")");
}

// An array of real numbers (or integers, for `integral`) of the given shape, -1 for any size.
void check_array(const py::array& a, const char* what, std::vector<py::ssize_t> shape,
                 bool integral) {
  const char kind = a.dtype().kind();
  const bool ok_kind =
      integral ? (kind == 'i' || kind == 'u') : (kind == 'f' || kind == 'i' || kind == 'u');
  if (!ok_kind)
    throw InputError(fmt::format("{}: expected an array of {}, got dtype {}", what,
                                 integral ? "integers" : "real numbers",
                                 std::string(py::str(a.dtype()))));
  bool ok_shape = a.ndim() == py::ssize_t(shape.size());
  for (std::size_t i = 0; ok_shape && i < shape.size(); ++i)
    ok_shape = shape[i] < 0 || a.shape(i) == shape[i];
  std::string want;
  for (std::size_t i = 0; i < shape.size(); ++i)
    want += (i ? ", " : "") + (shape[i] < 0 ? std::string("n") : std::to_string(shape[i]));
  if (!ok_shape)
    throw InputError(fmt::format("{}: expected an array of shape ({}), got shape {}", what, want,
                                 shape_text(a)));
}

Vec3f corner(const float* p) { return {p[0], p[1], p[2]}; }

// A NaN or infinite corner: an error here, where the loaders drop the triangle with a warning,
// since an array's values are the caller's own and a silent drop would renumber the triangles.
void check_finite(const Vec3f& v, const char* what, py::ssize_t row) {
  if (!is_finite(v))
    throw InputError(fmt::format("{}: row {} is not finite: {}", what, row, point_text(v)));
}

std::vector<Triangle> triangles_from(const py::array& soup) {
  check_array(soup, "triangles", {-1, 3, 3}, false);
  const FloatRows a = FloatRows::ensure(soup);
  std::vector<Triangle> tris(a.shape(0));
  const float* p = a.data();
  for (std::size_t i = 0; i < tris.size(); ++i, p += 9) {
    tris[i] = {corner(p), corner(p + 3), corner(p + 6)};
    for (int k = 0; k < 3; ++k) check_finite(tris[i][k], "triangles", py::ssize_t(i));
  }
  return tris;
}

std::vector<Triangle> triangles_from(const py::array& vertices, const py::array& indices) {
  check_array(vertices, "vertices", {-1, 3}, false);
  check_array(indices, "indices", {-1, 3}, true);
  const FloatRows v = FloatRows::ensure(vertices);
  const IndexRows f = IndexRows::ensure(indices);
  const py::ssize_t n = v.shape(0);
  for (py::ssize_t i = 0; i < n; ++i) check_finite(corner(v.data(i, 0)), "vertices", i);
  std::vector<Triangle> tris(f.shape(0));
  for (std::size_t i = 0; i < tris.size(); ++i) {
    Vec3f c[3];
    for (int k = 0; k < 3; ++k) {
      const std::int64_t j = f.at(i, k);
      if (j < 0 || j >= n)
        throw InputError(
            fmt::format("indices: row {} refers to vertex {}, outside [0, {})", i, j, n));
      c[k] = corner(v.data(j, 0));
    }
    tris[i] = {c[0], c[1], c[2]};
  }
  return tris;
}

Scene scene_from(const py::array& first, const std::optional<py::array>& indices, bool keep,
                 const std::string& name) {
  const std::vector<Triangle> tris =
      indices ? triangles_from(first, *indices) : triangles_from(first);
  py::gil_scoped_release release;
  return make_scene(name, tris, {keep});
}

}  // namespace

void bind_scene(py::module_& m) {
  py::class_<Scene>(m, "Scene", "Triangles (float32), with what loading them found")
      .def(py::init(&scene_from), py::arg("vertices"), py::arg("indices") = py::none(),
           py::kw_only(), py::arg("keep_degenerate") = false, py::arg("name") = "<array>")
      .def_readonly("name", &Scene::name)
      .def("__len__", [](const Scene& s) { return s.triangles.size(); })
      .def_property_readonly("triangles",
                             [](py::object self) {
                               const Scene& s = self.cast<const Scene&>();
                               return view(py::dtype::of<float>(),
                                           {py::ssize_t(s.triangles.size()), 3, 3},
                                           s.triangles.data(), self);
                             })
      .def_property_readonly("warnings", [](const Scene& s) { return s.report.warnings; })
      .def_property_readonly("dropped", [](const Scene& s) { return s.report.dropped; })
      .def_property_readonly("surface_area", [](const Scene& s) { return total_area(s.triangles); })
      .def_property_readonly("bounds",
                             [](const Scene& s) {
                               const Boxf b = summarize(s).bounds;
                               return py::make_tuple(py::make_tuple(b.lo.x, b.lo.y, b.lo.z),
                                                     py::make_tuple(b.hi.x, b.hi.y, b.hi.z));
                             })
      .def_property_readonly("fingerprint", [](const Scene& s) { return fingerprint(s.triangles); })
      .def(
          "save", [](const Scene& s, const std::string& path) { write_scene(path, s.triangles); },
          py::arg("path"), py::call_guard<py::gil_scoped_release>())
      .def("__repr__", [](const Scene& s) {
        return fmt::format("<epobvh.Scene '{}' with {} triangles>", s.name, s.triangles.size());
      });

  m.def(
      "load_scene", [](const std::string& spec, bool keep) { return load_scene(spec, {keep}); },
      py::arg("spec"), py::kw_only(), py::arg("keep_degenerate") = false,
      py::call_guard<py::gil_scoped_release>(),
      "A scene file (.obj, .ply, .gltf, .glb, optionally gzipped) or a builtin:KIND?tris=N&seed=S "
      "spec");
  m.def("builtin_scene_kinds", &builtin_scene_kinds);
}

}  // namespace epobvh::python
