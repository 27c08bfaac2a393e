"""The loader (walktune/native.py) refuses a module built for another Python with a message naming both,
and a module whose arrays read back wrong (a pybind11 older than 2.12 under NumPy 2) naming the versions."""

import sys

from conftest import run_python

_LOAD = r'''
try:
    import walktune.native
except ImportError as exc:
    print(type(exc).__name__)
    print(exc)
else:
    print("loaded")
'''


def _load_after(setup):
    """(kind, message) of loading walktune.native in a fresh Python after `setup` ran there: the error's
    class name and text, or "loaded"."""
    result = run_python(setup + _LOAD)
    assert result.returncode == 0, result.stderr
    kind, message = result.stdout.split("\n", 1)
    return kind, message


def test_version_mismatch_message_names_both_versions():
    kind, message = _load_after("import walktune._build_info as info\ninfo.PYTHON_VERSION = \"2.7.18\"\n")
    assert kind == "NativeModuleError"
    assert "2.7.18" in message
    assert "%d.%d.%d" % sys.version_info[:3] in message


def test_matching_version_loads():
    result = run_python("from walktune.native import _native; print(_native.PYTHON_VERSION)")
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip().startswith("%d.%d" % sys.version_info[:2])


def test_a_module_whose_arrays_read_back_wrong_is_refused():
    import numpy

    from walktune.native import _native

    # What pybind11 2.10 under NumPy 2 returns.
    kind, message = _load_after("import walktune._native as raw\nraw._array_self_check = lambda: [1.0, 1.0, 1.0]\n")
    assert kind == "NativeModuleError", (kind, message)
    assert "NumPy %s" % numpy.__version__ in message and "pybind11 %s" % _native.PYBIND11_VERSION in message
    assert "[1.0, 1.0, 1.0]" in message


def test_the_built_module_reads_its_arrays_back():
    from walktune.native import _native

    assert list(_native._array_self_check()) == [1.0, 2.0, 3.0]
