// walktune::Error as the Python exception walktune._native.Error.
//
// The class is defined in Python source (a subclass of ValueError) rather than with
// py::register_exception, because a plain registered exception carries only its text: callers want
// .file, .line and .message to build their own messages, and the instance must survive pickling
// (worker processes re-raise it in the parent) with those attributes intact.
#include <pybind11/eval.h>
#include <pybind11/pybind11.h>

#include <exception>

#include "bindings.h"
#include "walktune/error.h"

namespace py = pybind11;

namespace walktune::python {
namespace {

constexpr const char* kErrorClassSource = R"PY(
class Error(ValueError):
    """Bad input to the walktune core (a malformed file, an invalid option, inconsistent data).

    str(e) is "file:line: message" (the parts that are known); .file (str, may be empty), .line
    (int, 1-based, 0 when unknown) and .message (str) give the parts.
    """

    def __init__(self, what="", file="", line=0, message=None):
        super().__init__(what)
        self.file = str(file)
        self.line = int(line)
        self.message = str(what) if message is None else str(message)

    def __reduce__(self):
        return (type(self), (str(self), self.file, self.line, self.message))
)PY";

// The class object, created once when the module is initialised. Leaked on purpose: the translator
// may run during interpreter shutdown, after module globals are gone.
PyObject* g_error_type = nullptr;

}  // namespace

void BindErrors(py::module_& m) {
  py::dict scope;
  scope["__builtins__"] = py::module_::import("builtins");
  scope["__name__"] = m.attr("__name__");
  py::exec(kErrorClassSource, scope);
  py::object error_type = scope["Error"];
  m.attr("Error") = error_type;
  g_error_type = error_type.release().ptr();

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const walktune::Error& e) {
      py::object type = py::reinterpret_borrow<py::object>(g_error_type);
      py::object instance = type(e.what(), e.file(), e.line(), e.message());
      PyErr_SetObject(g_error_type, instance.ptr());
    }
  });
}

}  // namespace walktune::python
