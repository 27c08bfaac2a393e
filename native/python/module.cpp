// The private compiled module walktune._native. Bindings are thin: one Bind<Area> per file, type
// conversion and exception translation only; the logic lives in the core.
#include <pybind11/pybind11.h>

#include "bindings.h"

namespace py = pybind11;

PYBIND11_MODULE(_native, m) {
  m.doc() = "walktune native core (C++): BVH, skeleton, gait, procedure, tuner, library, path walk";
  m.attr("PYTHON_VERSION") = WALKTUNE_MODULE_PYTHON;
  m.attr("__version__") = WALKTUNE_VERSION;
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
