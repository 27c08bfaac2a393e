"""The batch commands tune and library, and chains of commands, each run as one Blender process."""

import os

import bpy

import support
from test_addon_operators import write_walks
from walktune.blender import clip_info, library_store, tuned_sets

def _batch(*args, timeout=300):
    return support.batch(*args, timeout=timeout)


def _check_pipeline_result(result, clips, lib, blend, cycles_each):
    assert result.returncode == 0, result.stdout + result.stderr
    out = result.stdout
    assert out.count("walktune import: armature") == len(clips)
    assert "evaluations" in out and "walktune tune:" in out
    assert "walktune library: " in out and os.path.isfile(lib)
    assert "walktune library: saved" in out
    bpy.ops.wm.open_mainfile(filepath=blend)
    armatures = [o for o in bpy.data.objects if clip_info.load(o)]
    assert len(armatures) == len(clips)
    sets = sum(len(tuned_sets.load(o)) for o in armatures)
    assert all(len(tuned_sets.load(o)) == cycles_each(o) for o in armatures)
    count, lengths, _ = library_store.summary(library_store.document(bpy.context.scene))
    assert count == sets
    from walktune.io.library_file import load_library

    assert len(load_library(lib).samples) == count
    return lengths


def test_chain_imports_tunes_and_builds_a_library_for_three_clips(tmp_path):
    clips = write_walks(tmp_path, ((0.5, 0.08), (0.65, 0.11), (0.8, 0.14)), cycles=3)
    lib, blend = str(tmp_path / "lib.json"), str(tmp_path / "out.blend")
    args = []
    for clip in clips:
        args += ["import", clip]
    args += ["tune", "--all", "--budget", "300", "--threads", "2",
             "library", "build", "-o", lib, "--save", blend]
    result = _batch(*args)
    lengths = _check_pipeline_result(result, clips, lib, blend, lambda o: 1)
    assert lengths[0] < 0.6 < 0.7 < lengths[1]


def test_chain_on_shared_mocap_clips(tmp_path):
    clips = [support.shared_clip(name) for name in
             ("cmu_07_01_walk.bvh", "cmu_08_04_slow_walk.bvh", "cmu_07_12_brisk_walk.bvh")]
    lib, blend = str(tmp_path / "lib.json"), str(tmp_path / "cmu.blend")
    args = []
    for clip in clips:
        args += ["import", clip]
    args += ["tune", "--all", "--all-cycles", "--budget", "200", "library", "build", "-o", lib, "--save", blend]
    result = _batch(*args)

    def cycle_count(obj):
        return len(clip_info.load(obj)["gait"]["cycles"])

    _check_pipeline_result(result, clips, lib, blend, cycle_count)


def test_chain_arguments_are_all_checked_before_anything_runs(tmp_path):
    clip = write_walks(tmp_path, ((0.6, 0.1),), cycles=2)[0]
    out = tmp_path / "never.blend"
    result = _batch("import", clip, "--save", str(out), "tune", "--budget", "-5")
    assert result.returncode == 2
    assert "--budget -5 must be positive" in result.stderr
    assert not out.exists(), "the import ran although a later command's arguments were bad"


def test_tune_without_an_armature_fails_with_one_line():
    result = _batch("tune", "--budget", "100")
    assert result.returncode == 1
    # The factory scene's active object is its cube.
    assert "walktune tune: 'Cube' is a mesh, not an armature" in result.stderr


def test_library_load_of_a_bad_file_names_the_field(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "walktune.library", "version": 1}')
    result = _batch("library", "load", str(bad))
    assert result.returncode == 1
    assert "parameter_names" in result.stderr
