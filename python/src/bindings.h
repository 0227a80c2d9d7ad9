#pragma once
// What the files of the module share: the classes it exposes and the conversions between numpy
// arrays, keyword arguments and the library's types.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "epobvh/core/bvh.h"
#include "epobvh/core/scene.h"
#include "epobvh/core/wide_bvh.h"

namespace epobvh::python {

namespace py = pybind11;

// A tree and what made it; `description` is the CLI's (describe(), option_table.h).
// With width=4 or 8 (or read from a wide .bvh file) `wide` is the tree the metrics measure, and
// `bvh` its binary expansion (expand_to_binary), as read_bvh() gives it for a wide file.
struct Tree {
  Bvh bvh;
  std::string builder;
  std::string description;
  std::uint64_t scene_fingerprint = 0;
  std::optional<WideBvh> wide;
};

// A read-only numpy view of the items of `dtype` at `data`, keeping `owner` alive.
py::array view(py::dtype dtype, std::vector<py::ssize_t> shape, const void* data, py::handle owner);

void bind_scene(py::module_& m);
void bind_tree(py::module_& m);
void bind_metrics(py::module_& m);
void bind_fit(py::module_& m);
void bind_experiments(py::module_& m);

}  // namespace epobvh::python
