#pragma once

#include <pybind11/pybind11.h>

#include "walktune/skeleton/clip_import.h"
#include "walktune/skeleton/roles.h"

namespace walktune::python {

// The role dictionaries of the Python API, one shape wherever roles are returned (bind_skeleton.cpp).
pybind11::dict LimbDict(const LimbRoles& limb);
pybind11::dict RoleMapToDict(const RoleMap& roles);

// The Clip argument of a binding (a walktune._native.Clip), or a TypeError naming the function.
const ImportedClip& ClipOf(const pybind11::object& clip, const char* what);

// One function per area, each in its own bind_<area>.cpp.
void BindErrors(pybind11::module_& m);
void BindBvh(pybind11::module_& m);
void BindSkeleton(pybind11::module_& m);
void BindGait(pybind11::module_& m);
void BindProcedure(pybind11::module_& m);
void BindTuner(pybind11::module_& m);
void BindLibrary(pybind11::module_& m);
void BindBoneBasis(pybind11::module_& m);
void BindPath(pybind11::module_& m);

}  // namespace walktune::python
