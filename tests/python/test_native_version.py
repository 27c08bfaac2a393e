"""The loader (walktune/native.py) refuses a module built for another Python with a message naming both."""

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
