"""Runs the Blender-side tests inside Blender:

    blender -b --factory-startup --python-exit-code 1 --python tests/blender/run.py -- tests/blender -q

Everything after "--" goes to pytest; Blender exits with pytest's exit code.
"""

import sys

import pytest


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    return int(pytest.main(argv))


sys.exit(main())
