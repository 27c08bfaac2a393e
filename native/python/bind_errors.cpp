#include "bindings.h"

namespace walktune::python {

// Placeholder until this area's bindings land; registers nothing.
void BindErrors(pybind11::module_& m) {}

}  // namespace walktune::python
