// The module's entry point: the exception mapping, then the classes and functions by topic.

#include <exception>

#include "bindings.h"
#include "epobvh/core/error.h"

PYBIND11_MODULE(_epobvh, m) {
  namespace py = pybind11;
  m.doc() = "EPO-aware BVH builders and metrics (docs/python.md)";
  // Bad input is the caller's: ValueError with the message the CLI prints. Other std exceptions
  // become RuntimeError through pybind11's own translation.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const epobvh::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  epobvh::python::bind_scene(m);
  epobvh::python::bind_tree(m);
  epobvh::python::bind_metrics(m);
  epobvh::python::bind_fit(m);
  epobvh::python::bind_experiments(m);
}
