"""The loader (walktune/native.py) refuses a module built for another Python with a message naming both,
and a module whose arrays read back wrong (a pybind11 older than 2.12 under NumPy 2) naming the versions."""

import sys

from conftest import run_python

_SIMULATE = r'''
import sys
import walktune._build_info as info
info.PYTHON_VERSION = "2.7.18"
try:
    import walktune.native
except ImportError as exc:
    print(type(exc).__name__)
    print(exc)
else:
    print("loaded")
'''


def test_version_mismatch_message_names_both_versions():
    result = run_python(_SIMULATE)
    assert result.returncode == 0, result.stderr
    kind, message = result.stdout.split("\n", 1)
    assert kind == "NativeModuleError"
    assert "2.7.18" in message
    assert "%d.%d.%d" % sys.version_info[:3] in message


def test_matching_version_loads():
    result = run_python("from walktune.native import _native; print(_native.PYTHON_VERSION)")
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip().startswith("%d.%d" % sys.version_info[:2])


_BROKEN_ARRAYS = r'''
import walktune._native as raw
raw._array_self_check = lambda: [1.0, 1.0, 1.0]  # what pybind11 2.10 under NumPy 2 returns
try:
    import walktune.native
except ImportError as exc:
    print(type(exc).__name__)
    print(exc)
else:
    print("loaded")
'''


def test_a_module_whose_arrays_read_back_wrong_is_refused():
    import numpy

    from walktune.native import _native

    result = run_python(_BROKEN_ARRAYS)
    assert result.returncode == 0, result.stderr
    kind, message = result.stdout.split("\n", 1)
    assert kind == "NativeModuleError", result.stdout
    assert "NumPy %s" % numpy.__version__ in message and "pybind11 %s" % _native.PYBIND11_VERSION in message
    assert "[1.0, 1.0, 1.0]" in message


def test_the_built_module_reads_its_arrays_back():
    from walktune.native import _native

    assert list(_native._array_self_check()) == [1.0, 2.0, 3.0]
