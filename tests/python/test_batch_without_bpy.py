"""The batch command run by a Python that has neither Blender nor the bpy module: a clear message naming
both ways to run it, exit 2, no traceback."""

import importlib.util
import os
import subprocess
import sys

import pytest

from conftest import REPO_ROOT

BATCH = os.path.join(REPO_ROOT, "addon", "walktune", "batch.py")


@pytest.mark.skipif(importlib.util.find_spec("bpy") is not None,
                    reason="this Python has the bpy module, so the batch command runs in it")
def test_batch_without_blender_says_how_to_run_it():
    run = subprocess.run([sys.executable, BATCH, "bake", "--rig", "walker", "--path", "path"],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 2, run.stdout + run.stderr
    assert "Traceback" not in run.stderr, run.stderr
    assert "needs Blender or the bpy module" in run.stderr and "blender -b" in run.stderr, run.stderr
    assert run.stdout == ""
