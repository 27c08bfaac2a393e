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
    """The compiled module is missing or was built for another Python."""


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
    return _native


_native = _load()
