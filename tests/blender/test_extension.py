"""The Blender 4.2+ extension: tools/make_addon_zip.py --extension passes Blender's own validator, installs
from disk into a fresh user configuration and runs the README's batch chain (import, tune, library,
save) there, on three clips the project generates and on three CMU clips."""

import json
import os
import subprocess
import sys
import textwrap
import zipfile

import bpy
import pytest

import blender_cli
import support
from test_addon_operators import write_walks
from walktune.blender import clip_info, library_store, tuned_sets

MAKE_ZIP = os.path.join(support.REPO_ROOT, "tools", "make_addon_zip.py")
CMU_CLIPS = ("cmu_07_01_walk.bvh", "cmu_08_04_slow_walk.bvh", "cmu_07_12_brisk_walk.bvh")
REPOSITORY = "user_default"  # Blender's repository for packages installed from disk.

pytestmark = pytest.mark.skipif(bpy.app.version < (4, 2, 0), reason="Blender %s has no extensions (they came "
                                "in 4.2); the legacy zip is tested there" % bpy.app.version_string)


@pytest.fixture(scope="module")
def extension(tmp_path_factory):
    folder = tmp_path_factory.mktemp("extension")
    out = folder / "walktune-extension.zip"
    made = subprocess.run([sys.executable, MAKE_ZIP,
                           "--extension", "-o", str(out)], capture_output=True, text=True)
    assert made.returncode == 0, made.stdout + made.stderr
    return str(out)


def _validator():
    path = os.path.join(bpy.utils.system_resource('SCRIPTS'), "addons_core", "bl_pkg", "cli", "blender_ext.py")
    assert os.path.isfile(path), "Blender %s ships no extension validator at %s" % (bpy.app.version_string, path)
    return path


def test_the_extension_passes_blenders_validator(extension):
    with zipfile.ZipFile(extension) as zf:
        names = zf.namelist()
    assert "blender_manifest.toml" in names and "__init__.py" in names
    assert any(n.startswith("_native") and n.endswith(".so") for n in names)
    assert not [n for n in names if "__pycache__" in n or n.endswith(".pyc")]
    run = subprocess.run([sys.executable, _validator(), "validate", extension], capture_output=True, text=True,
                         timeout=120)
    assert run.returncode == 0 and "Success" in run.stdout, run.stdout + run.stderr


def test_the_validator_refuses_a_manifest_it_does_not_accept(extension, tmp_path):
    # The check has teeth: the same zip with an over-long permission reason fails validation.
    bad = tmp_path / "bad.zip"
    with zipfile.ZipFile(extension) as src, zipfile.ZipFile(bad, "w") as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "blender_manifest.toml":
                data = data.replace(b'files = "', b'files = "' + b"x" * 80)
            dst.writestr(item, data)
    run = subprocess.run([sys.executable, _validator(), "validate", str(bad)], capture_output=True, text=True,
                         timeout=120)
    assert run.returncode != 0 and "permissions" in run.stdout + run.stderr, run.stdout + run.stderr


def _child(user, *args, timeout=600):
    """A background Blender with its own user resources (config, scripts, extensions) in `user`."""
    env = dict(os.environ, BLENDER_USER_RESOURCES=str(user))
    for name in ("BLENDER_USER_CONFIG", "BLENDER_USER_SCRIPTS", "BLENDER_USER_EXTENSIONS", "BLENDER_USER_DATAFILES"):
        env.pop(name, None)
    env.pop("PYTHONPATH", None)  # The child must find walktune only as the installed extension.
    command = blender_cli.command("-b", "--python-exit-code", "1", *args)
    return subprocess.run(command, capture_output=True, text=True, timeout=timeout, cwd=str(user), env=env)


def _install(extension, user):
    script = textwrap.dedent("""
        import bpy, sys
        result = bpy.ops.extensions.package_install_files(filepath=%(zip)r, repo=%(repo)r, enable_on_install=True)
        assert result == {'FINISHED'}, result
        name = "bl_ext.%(repo)s.walktune"
        assert name in bpy.context.preferences.addons, sorted(bpy.context.preferences.addons.keys())
        assert name in sys.modules and sys.modules[name].__file__.startswith(%(user)r), sys.modules.get(name)
        bpy.ops.wm.save_userpref()
        print("INSTALLED", sys.modules[name].__file__)
    """) % {"zip": extension, "repo": REPOSITORY, "user": str(user)}
    run = _child(user, "--python-expr", script)
    assert run.returncode == 0 and "INSTALLED" in run.stdout, run.stdout + run.stderr
    package = os.path.dirname(run.stdout.split("INSTALLED ", 1)[1].splitlines()[0])
    assert os.path.isfile(os.path.join(package, "batch.py"))
    return package


def _chain_in_installed_extension(extension, tmp_path, clips, *tune_options):
    user = tmp_path / "user"
    user.mkdir()
    package = _install(extension, user)
    lib, blend = str(tmp_path / "lib.json"), str(tmp_path / "walks.blend")
    chain = []
    for clip in clips:
        chain += ["import", clip]
    chain += ["tune", "--all", *tune_options, "library", "build", "-o", lib, "--save", blend]
    # What a pipeline on this Blender runs: the installed add-on's batch.py, with the add-on enabled from
    # the user's preferences (package bl_ext.user_default.walktune) and no second copy imported.
    script = textwrap.dedent("""
        import importlib.util, sys
        name = "bl_ext.%(repo)s.walktune"
        assert name in sys.modules, "the installed extension is not enabled on start-up"
        spec = importlib.util.spec_from_file_location("walktune_batch", %(batch)r)
        batch = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(batch)
        code = batch.main(sys.argv)
        assert "walktune" not in sys.modules, "batch.py imported a second walktune beside " + name
        print("CHAIN EXIT", code)
        sys.exit(code)
    """) % {"repo": REPOSITORY, "batch": os.path.join(package, "batch.py")}
    run = _child(user, "--python-expr", script, "--", *chain, timeout=900)
    assert run.returncode == 0 and "CHAIN EXIT 0" in run.stdout, run.stdout + run.stderr
    assert run.stdout.count("walktune import: armature") == len(clips), run.stdout
    assert "walktune library: saved" in run.stdout and os.path.isfile(lib)
    bpy.ops.wm.open_mainfile(filepath=blend)
    armatures = [o for o in bpy.data.objects if clip_info.load(o)]
    assert len(armatures) == len(clips)
    sets = sum(len(tuned_sets.load(o)) for o in armatures)
    count, _lengths, _ = library_store.summary(library_store.document(bpy.context.scene))
    assert sets >= len(clips) and count == sets
    with open(lib) as f:
        assert len(json.load(f)["samples"]) == count
    return run


def test_the_installed_extension_runs_the_batch_chain_on_generated_clips(extension, tmp_path):
    clips = write_walks(tmp_path, ((0.5, 0.08), (0.65, 0.11), (0.8, 0.14)), cycles=3)
    _chain_in_installed_extension(extension, tmp_path, clips, "--budget", "300", "--threads", "2")


def test_the_installed_extension_runs_the_batch_chain_on_cmu_clips(extension, tmp_path):
    clips = [support.shared_clip(name) for name in CMU_CLIPS]
    _chain_in_installed_extension(extension, tmp_path, clips, "--all-cycles", "--budget", "200")
