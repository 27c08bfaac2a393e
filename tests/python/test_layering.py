"""Layering rule: everything under addon/walktune except the Blender layer (blender/, batch.py) imports in
plain Python with bpy absent, and none of it imports bpy."""

import os

from conftest import ADDON_DIR, run_python

# Refuses bpy (and its companions) on import and records any attempt, then imports every module.
_CHECK = r'''
import importlib, importlib.abc, os, sys, json

attempts = []

class NoBlender(importlib.abc.MetaPathFinder):
    def find_spec(self, fullname, path=None, target=None):
        if fullname.split(".")[0] in ("bpy", "bmesh", "mathutils", "bpy_extras", "gpu", "blf", "bgl"):
            attempts.append((fullname, current[0]))
            raise ImportError("bpy is not available here (layering test)")
        return None

sys.meta_path.insert(0, NoBlender())
current = [None]
import walktune
root = os.path.dirname(walktune.__file__)
# Module names from the files, not pkgutil.walk_packages: walking imports packages, blender/ included.
names = ["walktune"]
for folder, dirs, files in os.walk(root):
    rel = os.path.relpath(folder, root)
    parts = [] if rel == "." else rel.split(os.sep)
    dirs[:] = sorted(d for d in dirs if d != "__pycache__" and not (not parts and d == "blender")
                     and os.path.isfile(os.path.join(folder, d, "__init__.py")))
    for f in sorted(files):
        if not f.endswith(".py") or (not parts and f == "batch.py"):
            continue
        stem = f[:-3]
        module = ".".join(["walktune"] + parts + ([] if stem == "__init__" else [stem]))
        if module not in names:
            names.append(module)
failures = {}
for name in names:
    current[0] = name
    try:
        importlib.import_module(name)
    except BaseException as exc:
        failures[name] = "%s: %s" % (type(exc).__name__, exc)
loaded_blender = sorted(m for m in sys.modules
                        if m.split(".")[0] in ("bpy", "bmesh", "mathutils", "bpy_extras"))
print(json.dumps({"names": names, "failures": failures, "attempts": attempts, "loaded": loaded_blender}))
'''


def test_bpy_free_modules_import_without_bpy():
    import json

    result = run_python(_CHECK)
    assert result.returncode == 0, result.stderr
    outcome = json.loads(result.stdout.strip().splitlines()[-1])
    assert "walktune.cli.main" in outcome["names"] and "walktune.io.atomic" in outcome["names"]
    assert outcome["failures"] == {}, outcome["failures"]
    assert outcome["attempts"] == [], "modules tried to import Blender: %s" % outcome["attempts"]
    assert outcome["loaded"] == []


def test_blender_layer_is_excluded_by_folder_not_by_accident():
    # The rule names the folder; if the Blender layer exists it must be the only place bpy is used.
    walktune_dir = os.path.join(ADDON_DIR, "walktune")
    offenders = []
    for folder, dirs, files in os.walk(walktune_dir):
        rel = os.path.relpath(folder, walktune_dir)
        if rel.split(os.sep)[0] in ("blender", "__pycache__"):
            continue
        for f in files:
            if not f.endswith(".py") or (rel == "." and f == "batch.py"):
                continue
            with open(os.path.join(folder, f), encoding="utf-8") as fh:
                for n, line in enumerate(fh, 1):
                    stripped = line.strip()
                    if stripped.startswith(("import bpy", "from bpy")) and not line.startswith((" ", "\t")):
                        offenders.append("%s:%d" % (os.path.join(rel, f), n))
    assert offenders == [], "module-level bpy imports outside blender/: %s" % offenders
