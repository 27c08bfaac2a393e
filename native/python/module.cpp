// The private compiled module walktune._native. Bindings are thin: one Bind<Area> per file, type
// conversion and exception translation only; the logic lives in the core.
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "bindings.h"

namespace py = pybind11;

PYBIND11_MODULE(_native, m) {
  m.doc() = "walktune native core (C++): BVH, skeleton, gait, procedure, tuner, library, path walk";
  m.attr("PYTHON_VERSION") = WALKTUNE_MODULE_PYTHON;
  m.attr("__version__") = WALKTUNE_VERSION;
  m.attr("PYBIND11_VERSION") = std::to_string(PYBIND11_VERSION_MAJOR) + "." +
                               std::to_string(PYBIND11_VERSION_MINOR) + "." + std::to_string(PYBIND11_VERSION_PATCH);
  // The loader checks that an array made the way the bindings make theirs reads back: a pybind11 older
  // than 2.12 misreads NumPy 2's array descriptors and returns arrays of the first value repeated.
  m.def("_array_self_check", [] {
    const double values[3] = {1.0, 2.0, 3.0};
    return py::array_t<double>(3, values);
  });
  walktune::python::BindErrors(m);
  walktune::python::BindBvh(m);
  walktune::python::BindSkeleton(m);
  walktune::python::BindGait(m);
  walktune::python::BindProcedure(m);
  walktune::python::BindTuner(m);
  walktune::python::BindLibrary(m);
  walktune::python::BindBoneBasis(m);
  walktune::python::BindPath(m);
}
