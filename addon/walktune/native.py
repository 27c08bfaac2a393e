"""Loads the compiled core (``walktune._native``) with a readable error when it cannot be used.

A module compiled for another Python minor version fails to import with an obscure message (or not at
all, when the ABI tag differs), so the version recorded at build time is compared first.
"""

import sys

_HINT = (
    "Build it with the project's setup script (scripts/setup.sh), which builds for the Python "
    "that Blender embeds."
)


class NativeModuleError(ImportError):
    """The compiled module is missing, was built for another Python, or cannot read this NumPy's arrays."""


def _load():
    try:
        from . import _build_info
    except ImportError:
        raise NativeModuleError(
            "walktune's native module is not built (addon/walktune/_build_info.py is missing). " + _HINT
        ) from None
    built = tuple(int(x) for x in _build_info.PYTHON_VERSION.split(".")[:2])
    running = sys.version_info[:2]
    if built != running:
        raise NativeModuleError(
            "walktune's native module was built for Python %s (%s) but this is Python %d.%d.%d (%s). %s"
            % (_build_info.PYTHON_VERSION, _build_info.PYTHON_EXECUTABLE, *sys.version_info[:3],
               sys.executable, _HINT)
        )
    try:
        from . import _native
    except ImportError as exc:
        raise NativeModuleError("walktune's native module failed to load: %s. %s" % (exc, _HINT)) from None
    _check_arrays(_native)
    return _native


def _check_arrays(module):
    # A module built with a pybind11 that predates NumPy 2 (2.12) loads under NumPy 2 but returns arrays
    # of their first value repeated: refused here rather than computing with them.
    import numpy

    got = [float(v) for v in module._array_self_check()]
    if got != [1.0, 2.0, 3.0]:
        raise NativeModuleError(
            "walktune's native module returns wrong arrays with NumPy %s (an array of 1, 2, 3 reads back as "
            "%s): it was built with pybind11 %s, which cannot read NumPy 2's arrays before pybind11 2.12. "
            "Use it with NumPy 1.x, or rebuild it with pybind11 2.12 or later." % (numpy.__version__, got,
                                                                                  module.PYBIND11_VERSION))


_native = _load()
