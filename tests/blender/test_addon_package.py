"""Packaging: the manifest, tools/make_addon_zip.py, and the zip installed as a real add-on whose
preferences are the operators' defaults."""

import os
import subprocess
import sys
import textwrap
import tomllib
import zipfile

import bpy

import blender_cli
import support
from test_addon_operators import write_walks

MANIFEST = os.path.join(support.ADDON_DIR, "walktune", "blender_manifest.toml")
MAKE_ZIP = os.path.join(support.REPO_ROOT, "tools", "make_addon_zip.py")


def test_manifest_has_the_extension_fields():
    with open(MANIFEST, "rb") as f:
        manifest = tomllib.load(f)
    import walktune

    assert manifest["schema_version"] == "1.0.0"
    assert manifest["id"] == "walktune" and manifest["type"] == "add-on"
    assert manifest["version"] == walktune.__version__ == ".".join(map(str, walktune.bl_info["version"]))
    assert manifest["blender_version_min"] == "4.2.0" and manifest["blender_version_max"] == "5.1.0"
    assert manifest["platforms"] == ["linux-x64"]
    assert manifest["license"] == ["SPDX:GPL-3.0-or-later"]
    assert manifest["permissions"]["files"]
    for key in ("name", "tagline", "maintainer"):
        assert manifest[key]
    assert len(manifest["tagline"]) <= 64 and not manifest["tagline"].endswith(".")


def test_zip_installs_as_an_addon_whose_preferences_are_the_defaults(tmp_path):
    out = tmp_path / "walktune-addon.zip"
    made = subprocess.run([sys.executable, MAKE_ZIP, "-o", str(out)], capture_output=True, text=True)
    assert made.returncode == 0, made.stderr
    with zipfile.ZipFile(out) as zf:
        names = zf.namelist()
        assert all(n.startswith("walktune/") for n in names)
        assert not [n for n in names if "__pycache__" in n or n.endswith(".pyc")]
        assert any(n.startswith("walktune/_native") and n.endswith(".so") for n in names)
        assert "walktune/blender_manifest.toml" in names and "walktune/blender/preferences.py" in names
        zf.extractall(tmp_path / "scripts" / "addons")
    assert not [p for p in os.listdir(tmp_path) if p.startswith(".walktune-addon-")], "temporary zip left behind"

    clip = write_walks(tmp_path, ((0.6, 0.1),), cycles=3)[0]
    script = textwrap.dedent("""
        import addon_utils, bpy, json, sys
        import walktune
        assert walktune.__file__.startswith(%(root)r), walktune.__file__
        addon_utils.enable("walktune", default_set=True, handle_error=None)
        prefs = bpy.context.preferences.addons["walktune"].preferences
        prefs.budget = 150
        prefs.threads = 1
        assert bpy.ops.walktune.import_bvh(filepath=%(clip)r) == {'FINISHED'}
        assert bpy.ops.walktune.tune(budget=0, threads=0) == {'FINISHED'}
        fit = json.loads(bpy.context.active_object["walktune_tuned"])["sets"][0]["params"]["fit"]
        print("FIT", json.dumps(fit))
    """) % {"root": str(tmp_path / "scripts"), "clip": clip}
    env = dict(os.environ, BLENDER_USER_SCRIPTS=str(tmp_path / "scripts"))
    env.pop("PYTHONPATH", None)  # walktune must come from the installed zip, not from addon/.
    run = subprocess.run(blender_cli.command("-b", "--factory-startup", "--python-exit-code", "1",
                                             "--python-expr", script), capture_output=True, text=True, env=env,
                         timeout=120)
    assert run.returncode == 0, run.stdout + run.stderr
    import json

    fit = json.loads(run.stdout.split("FIT ", 1)[1].splitlines()[0])
    assert fit["threads"] == 1
    assert 150 <= fit["evaluations"] < 1000, "the operator did not take its budget from the preferences"
