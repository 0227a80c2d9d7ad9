// Trees: built by name with the option table's keywords, viewed as numpy arrays, saved and read
// as .bvh files.

#include <fmt/format.h>
#include <pybind11/stl.h>

#include <algorithm>

#include "bindings.h"
#include "epobvh/builder/build.h"
#include "epobvh/builder/collapse.h"
#include "epobvh/builder/option_table.h"
#include "epobvh/core/bvh_io.h"
#include "epobvh/core/error.h"
#include "epobvh/core/validate.h"

namespace epobvh::python {

py::array view(py::dtype dtype, std::vector<py::ssize_t> shape, const void* data,
               py::handle owner) {
  py::array a(dtype, shape, data, owner);
  a.attr("flags").attr("writeable") = false;
  return a;
}

namespace {

// Python's bool before int: bool is an int subclass, and spatial_splits=1 is not a flag's value.
// Integers (numpy's too) too large for int64 are uint64, as a seed may be.
OptionValue option_value(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (PyIndex_Check(v.ptr())) {
    const py::int_ i(py::reinterpret_borrow<py::object>(v));
    if (i < py::int_(0) || i <= py::int_(INT64_MAX)) return i.cast<std::int64_t>();
    return i.cast<std::uint64_t>();
  }
  if (py::isinstance<py::float_>(v)) return v.cast<double>();
  return std::string(py::str(v));
}

// BvhNode's layout (bvh.h): 32 bytes, the box corners then the index and the count.
py::dtype node_dtype() {
  py::list fields;
  fields.append(py::make_tuple("lo", "<f4", py::make_tuple(3)));
  fields.append(py::make_tuple("hi", "<f4", py::make_tuple(3)));
  fields.append(py::make_tuple("index", "<u4"));
  fields.append(py::make_tuple("count", "<u4"));
  return py::dtype::from_args(fields);
}

// WideNode's layout (wide_bvh.h): 256 bytes, lo[3][8] and hi[3][8] (axis, slot), then child[8]
// and count[8]; slots past the tree's width are unused (child 0xffffffff, count 0).
py::dtype wide_node_dtype() {
  py::list fields;
  const auto slots = py::make_tuple(kMaxWidth);
  fields.append(py::make_tuple("lo", "<f4", py::make_tuple(3, kMaxWidth)));
  fields.append(py::make_tuple("hi", "<f4", py::make_tuple(3, kMaxWidth)));
  fields.append(py::make_tuple("child", "<u4", slots));
  fields.append(py::make_tuple("count", "<u4", slots));
  return py::dtype::from_args(fields);
}

// Build options from keyword arguments: each key a row of the option table, each value set as
// the CLI sets its flag's (BuildOption::set), then check()ed; an option that would not change
// the builder's tree is refused, as the CLI refuses it. InputError with the CLI's messages. An
// unknown builder is left to build(), whose message lists the valid ones.
BuildOptions build_options_from(const py::kwargs& kwargs, const std::string& builder) {
  BuildOptions o;
  std::vector<const BuildOption*> given;
  for (const auto& [key, value] : kwargs) {
    const std::string k = key.cast<std::string>();
    const BuildOption* row = find_build_option(k);
    if (!row)
      throw InputError(
          fmt::format("unknown option '{}'; valid options: {}", k, build_option_keys()));
    row->set(o, option_value(value));
    given.push_back(row);
  }
  check(o);
  const auto& known = builders();
  if (std::none_of(known.begin(), known.end(), [&](const auto& b) { return b.name == builder; }))
    return o;
  for (const BuildOption* row : given)
    if (const std::string why = unused_reason(*row, builder, o); !why.empty())
      throw row->error(row->text(o), why);
  return o;
}

Tree build_tree(const Scene& scene, const std::string& builder, const py::kwargs& kwargs) {
  const BuildOptions o = build_options_from(kwargs, builder);
  // What the CLI prints as a warning: options that cancel each other's effect.
  for (const std::string& w : option_conflicts(builder, o))
    if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) < 0) throw py::error_already_set();
  Tree t;
  {
    py::gil_scoped_release release;
    t.bvh = build(scene.triangles, builder, o);
    // A wide tree's binary view is its expansion, built or read: one tree, one `nodes`.
    if (o.width > 2) {
      t.wide = collapse(t.bvh, collapse_options(o));
      t.bvh = expand_to_binary(*t.wide).bvh;
    }
  }
  t.builder = builder;
  t.description = describe(builder, o);
  t.scene_fingerprint = fingerprint(scene.triangles);
  return t;
}

// A saved tree, checked as `metrics --bvh` checks it (check_bvh_for) when a scene is given.
Tree load_tree(const std::string& path, const Scene* scene) {
  BvhFile f = read_bvh(path);
  if (scene) check_bvh_for(f, path, *scene);
  Tree t{std::move(f.bvh), "", f.builder, f.scene_fingerprint, std::move(f.wide)};
  t.builder = t.description.substr(0, t.description.find(' '));
  return t;
}

py::list option_rows() {
  py::list rows;
  const BuildOptions defaults;
  for (const BuildOption& row : build_options())
    rows.append(py::dict(py::arg("key") = row.key, py::arg("flag") = row.flag(),
                         py::arg("default") = row.text(defaults),
                         py::arg("requirement") = row.requirement(),
                         py::arg("builders") = row.builders_text(), py::arg("help") = row.help));
  return rows;
}

}  // namespace

void bind_tree(py::module_& m) {
  py::class_<Tree>(m, "Tree",
                   "A binary BVH (nodes in depth-first order, the root first), or a BVH4/BVH8 "
                   "(width, wide_nodes) with its binary expansion as nodes")
      .def_readonly("builder", &Tree::builder)
      .def_readonly("description", &Tree::description)
      .def_readonly("scene_fingerprint", &Tree::scene_fingerprint)
      .def_property_readonly("triangle_count", [](const Tree& t) { return t.bvh.triangle_count; })
      .def("__len__", [](const Tree& t) { return t.bvh.nodes.size(); })
      .def_property_readonly("nodes",
                             [](py::object self) {
                               const Bvh& b = self.cast<const Tree&>().bvh;
                               return view(node_dtype(), {py::ssize_t(b.nodes.size())},
                                           b.nodes.data(), self);
                             })
      .def_property_readonly("refs",
                             [](py::object self) {
                               const Bvh& b = self.cast<const Tree&>().bvh;
                               return view(py::dtype::of<std::uint32_t>(),
                                           {py::ssize_t(b.refs.size())}, b.refs.data(), self);
                             })
      .def_property_readonly("width", [](const Tree& t) { return t.wide ? t.wide->width : 2u; })
      .def_property_readonly("wide_nodes",
                             [](py::object self) -> py::object {
                               const Tree& t = self.cast<const Tree&>();
                               if (!t.wide) return py::none();
                               return view(wide_node_dtype(), {py::ssize_t(t.wide->nodes.size())},
                                           t.wide->nodes.data(), self);
                             })
      .def_property_readonly("wide_refs",
                             [](py::object self) -> py::object {
                               const Tree& t = self.cast<const Tree&>();
                               if (!t.wide) return py::none();
                               return view(py::dtype::of<std::uint32_t>(),
                                           {py::ssize_t(t.wide->refs.size())}, t.wide->refs.data(),
                                           self);
                             })
      .def_property_readonly("wide_bounds",
                             [](const Tree& t) -> py::object {
                               if (!t.wide) return py::none();
                               const Boxf& b = t.wide->bounds;
                               return py::make_tuple(py::make_tuple(b.lo.x, b.lo.y, b.lo.z),
                                                     py::make_tuple(b.hi.x, b.hi.y, b.hi.z));
                             })
      .def_property_readonly(
          "topology_hash",
          [](const Tree& t) { return t.wide ? topology_hash(*t.wide) : topology_hash(t.bvh); })
      .def(
          "validate", [](const Tree& t, const Scene& s) { return validate(t.bvh, s.triangles); },
          py::arg("scene"))
      .def(
          "save",
          [](const Tree& t, const std::string& path) {
            write_bvh(path, {t.bvh, t.scene_fingerprint, t.description, t.wide});
          },
          py::arg("path"), py::call_guard<py::gil_scoped_release>())
      .def("__eq__",
           [](const Tree& a, const Tree& b) { return a.bvh == b.bvh && a.wide == b.wide; })
      .def("__repr__", [](const Tree& t) {
        return fmt::format("<epobvh.Tree '{}' with {} nodes>", t.description, t.bvh.nodes.size());
      });

  m.def("build", &build_tree, py::arg("scene"), py::arg("builder"),
        "Builds a tree; every build option (option_table.h) is a keyword");
  m.def("load_bvh", &load_tree, py::arg("path"), py::arg("scene") = nullptr,
        "Reads a .bvh file; with a scene, checks that the tree is its and valid");
  m.def("builders", [] {
    std::vector<std::pair<std::string, std::string>> v;
    for (const BuilderInfo& b : builders()) v.emplace_back(b.name, b.description);
    return v;
  });
  m.def("build_options", &option_rows, "The option table: key, flag, default, requirement, ...");
}

}  // namespace epobvh::python
