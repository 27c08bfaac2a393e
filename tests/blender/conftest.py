"""Registers the add-on once (from this repository's addon/ folder) and gives every test an empty file."""

import os
import sys

import bpy
import pytest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import support  # noqa: E402  (needs the path above)

if support.ADDON_DIR not in sys.path:
    sys.path.insert(0, support.ADDON_DIR)


@pytest.fixture(scope="session", autouse=True)
def walktune_addon():
    import walktune

    assert os.path.dirname(os.path.abspath(walktune.__file__)) == os.path.join(support.ADDON_DIR, "walktune"), (
        "imported walktune from %s, not from this repository" % walktune.__file__)
    walktune.register()
    yield walktune
    walktune.unregister()


@pytest.fixture(autouse=True)
def empty_file(walktune_addon):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    yield
    bpy.ops.wm.read_factory_settings(use_empty=True)
