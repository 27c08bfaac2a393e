"""Runs the Blender-side tests inside Blender:

    blender -b --factory-startup --python-exit-code 1 --python tests/blender/run.py -- tests/blender -q

or in a Python with the bpy module (Blender 4.5, 5.0 as a wheel):

    PYTHONPATH=addon build/bpy-4.5/bin/python tests/blender/run.py -- tests/blender -q

Everything after "--" goes to pytest; the process exits with pytest's exit code.
"""

import os
import sys

import pytest


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    return int(pytest.main(argv))


def exit_now(code):
    """Exits with `code`. On the bpy module, without Python's shut-down: with add-on classes still
    registered (Rigify's panels, the tests' own) the 4.5 module hangs in it and 4.2 crashes; pytest
    has reported and every file is closed by then."""
    import bpy

    if bpy.app.binary_path:
        sys.exit(code)
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


if __name__ == "__main__":
    exit_now(main())
