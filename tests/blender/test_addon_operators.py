"""The add-on's operators end to end in blender -b: import, tune (small budget), cancel keeping the best
so far, preview beside the MoCap Action, library add/build/save/load, and save + reopen of the file.

The core of these tests needs no shared MoCap: the clips are the procedure's own walks on the
project's CMU-like skeleton (tests/data/bvh/skeletons/cmu_like.bvh), written by the native synthesiser
with two step lengths so that a library of their cycles spans an area.
"""

import json
import os

import bpy
import numpy as np
import pytest
from mathutils import Matrix

import support
from walktune.blender import fcurves, library_store, preferences, preview_place, tune_job, tune_ops, tuned_sets

SKELETON = os.path.join(support.REPO_ROOT, "tests", "data", "bvh", "skeletons", "cmu_like.bvh")
BUDGET = 600  # Small: each tune takes a fraction of a second, enough to lower the error.


WALK_SPECS = ((0.55, 0.09), (0.75, 0.13))  # (step length m, step height m) of the fixture walks.


def write_walks(folder, specs=WALK_SPECS, cycles=4):
    """Synthetic walks (BVH files in `folder`) on the CMU-like skeleton, one per (length, height)."""
    from walktune.cli.common import load_clip
    from walktune.native import _native

    clip = load_clip(SKELETON)
    names = [r["name"] for r in _native.param_table()]
    leg = _native.leg_length(clip)
    paths = []
    for k, (length_m, height_m) in enumerate(specs):
        values = _native.default_params().copy()
        values[names.index("step_length")] = length_m / leg
        values[names.index("step_height")] = height_m / leg
        walk = _native.synthesize(clip, values, cycles, 33, 30.0)
        path = os.path.join(str(folder), "walk_%d.bvh" % k)
        _native.write_bvh(walk.raw, path)
        paths.append(path)
    return paths


@pytest.fixture(scope="module")
def walk_clips(tmp_path_factory):
    """Two synthetic walks (4 cycles each) with different step lengths and heights."""
    return write_walks(tmp_path_factory.mktemp("walks"))


def _import(path):
    return support.walktune_import(path, scale=0.0)


def test_preferences_register_with_the_package_name():
    assert preferences.WalktunePreferences.bl_idname == "walktune"
    prefs = preferences.get(bpy.context)
    assert prefs.budget > 0 and prefs.threads >= 1


def test_tune_stores_a_fitted_set_on_the_armature(walk_clips):
    obj = _import(walk_clips[0])
    cycles = json.loads(obj["walktune_clip"])["gait"]["cycles"]
    assert len(cycles) >= 2
    before = tune_job.TuneJob(tune_job.load_source_clip(json.loads(obj["walktune_clip"])), 1, 1, 1, 1, "x")
    start_mpjpe = before.objective.report()["mpjpe_m"]
    assert bpy.ops.walktune.tune(cycle=1, budget=BUDGET, seed=3, threads=2) == {'FINISHED'}
    (entry,) = tuned_sets.load(obj)
    fit = entry["params"]["fit"]
    assert entry["cycle"] == 1 and entry["stop"] == "budget"
    assert fit["evaluations"] >= BUDGET and fit["seed"] == 3
    assert 0.0 < fit["mpjpe_m"] < start_mpjpe, "tuning did not improve on the default parameters"
    assert fit["max_joint_error_m"] >= fit["mpjpe_m"]
    assert entry["worst_joint"] in [b.name for b in obj.data.bones]
    assert entry["params"]["provenance"]["clip"] == "walk_0.bvh"


def test_tune_reports_a_clear_error_for_a_missing_cycle(walk_clips):
    _import(walk_clips[0])
    with pytest.raises(RuntimeError, match="there is no cycle 99"):
        bpy.ops.walktune.tune(cycle=99, budget=BUDGET)


def test_tune_reports_a_moved_clip(walk_clips, tmp_path):
    moved = str(tmp_path / "moved.bvh")
    with open(walk_clips[0]) as src, open(moved, "w") as dst:
        dst.write(src.read())
    _import(moved)
    os.remove(moved)
    with pytest.raises(RuntimeError, match="re-import it"):
        bpy.ops.walktune.tune(budget=BUDGET)


def test_cancelled_worker_keeps_the_best_set_so_far(walk_clips):
    obj = _import(walk_clips[0])
    info = json.loads(obj["walktune_clip"])
    # What the modal operator does on Esc: its worker thread runs, the cancel flag is set, and the
    # result is stored from the main thread when the thread ends.
    job = tune_job.TuneJob(tune_job.load_source_clip(info), -1, 10_000_000, 1, 2, info["name"])
    reported = []
    job.add_listener(lambda p: (reported.append(p), job.cancel()))
    job.start()
    job.join(timeout=60)
    assert not job.is_alive(), "the cancelled anneal did not stop"
    assert job.error is None, job.error
    assert reported, "the worker reported no progress before stopping"
    entry = tune_ops._store(obj, job)
    assert entry["stop"] == "cancelled"
    stored = tuned_sets.find(obj, -1)
    assert stored["stop"] == "cancelled"
    assert 0 < stored["params"]["fit"]["evaluations"] < 10_000_000
    assert stored["params"]["fit"]["mpjpe_m"] > 0.0


def test_cancel_button_sets_the_running_tune_s_flag(walk_clips):
    obj = _import(walk_clips[0])
    job = tune_job.TuneJob(tune_job.load_source_clip(json.loads(obj["walktune_clip"])), -1, 100, 1, 1, "walk")
    assert not bpy.ops.walktune.tune_cancel.poll(), "Cancel must be greyed out when nothing runs"
    tune_ops.RUNNING.update({"armature": obj.name, "cycle": job.cycle, "index": 1, "count": 1, "job": job})
    try:
        assert bpy.ops.walktune.tune_cancel() == {'FINISHED'}
    finally:
        tune_ops.RUNNING.clear()
    assert job.cancelled


def test_preview_adds_an_action_beside_the_mocap_one(walk_clips):
    obj = _import(walk_clips[0])
    mocap = obj.animation_data.action
    assert bpy.ops.walktune.tune(cycle=1, budget=BUDGET) == {'FINISHED'}
    assert bpy.ops.walktune.preview(cycles=2) == {'FINISHED'}
    preview = obj.animation_data.action
    assert preview is not None and preview != mocap
    assert mocap.name in bpy.data.actions, "the MoCap Action was removed"
    assert preview.name == tune_ops.preview_action(obj).name
    # Two cycles of 33-ish frames, keyed on every frame.
    frames = sorted({k.co[0] for fc in fcurves.action_fcurves(obj) for k in fc.keyframe_points})
    assert len(frames) >= 2 * 16
    hips = obj.pose.bones[0]
    bpy.context.scene.frame_set(int(frames[0]))
    start = hips.matrix.translation.copy()
    bpy.context.scene.frame_set(int(frames[-1]))
    assert (hips.matrix.translation - start).length > 0.5, "the previewed walk does not move forward"

    # The keys reproduce the synthesised walk joint for joint (what the core's FK gives).
    from walktune.io import params_file
    from walktune.native import _native

    info = json.loads(obj["walktune_clip"])
    entry = tuned_sets.find(obj, 1)
    prov = entry["params"]["provenance"]
    source = tune_job.load_source_clip(info)
    walk = _native.synthesize(source, params_file.params_vector(entry["params"]), 2,
                              prov["cycle_end_frame"] - prov["cycle_start_frame"], info["fps"])
    # Placed over the MoCap: one turn about Z and one shift for the whole walk.
    pelvis = _native.map_roles(list(source.joint_names), list(source.parents))["pelvis"]
    placed = preview_place.placed_walk(walk, source, prov["cycle_start_frame"], prov["cycle_end_frame"], pelvis)
    turn = np.array(Matrix.Rotation(placed.yaw_rad, 3, 'Z'))
    positions = walk.model_positions()
    shift = placed.translations[0, 0] - turn @ positions[0, 0]
    expected = positions @ turn.T + shift
    check_frames = [0, walk.frame_count // 3, walk.frame_count - 1]
    heads = support.world_heads([obj], [int(frames[0]) + f for f in check_frames], list(walk.joint_names))[obj.name]
    assert abs(heads - expected[check_frames]).max() < 1e-4

    actions_before = len(bpy.data.actions)
    assert bpy.ops.walktune.preview(cycles=3) == {'FINISHED'}
    assert len(bpy.data.actions) == actions_before, "re-previewing must replace the old preview"
    assert bpy.ops.walktune.show_action(which='MOCAP') == {'FINISHED'}
    assert obj.animation_data.action == mocap
    assert bpy.ops.walktune.show_action(which='PREVIEW') == {'FINISHED'}
    assert obj.animation_data.action == tune_ops.preview_action(obj)


def _hips_travel(obj, action, first, last):
    """(x, y) the armature's root bone moves, in world space, from frame `first` to `last` of `action`."""
    fcurves.assign_action(obj, action)
    scene = bpy.context.scene
    heads = []
    for frame in (first, last):
        scene.frame_set(frame)
        heads.append(obj.matrix_world @ obj.pose.bones[0].head)
    return np.array((heads[1] - heads[0])[:2]), np.array(heads[0][:2])


def test_preview_walks_over_the_mocap_its_way_within_the_scene_range():
    # CMU 07_01's hips travel towards -Y; the procedure on its own walks from the origin towards +Y.
    obj = _import(support.shared_clip("cmu_07_01_walk.bvh"))
    mocap = obj.animation_data.action
    scene = bpy.context.scene
    assert bpy.ops.walktune.tune(cycle=-1, budget=200) == {'FINISHED'}
    assert bpy.ops.walktune.preview(cycles=6) == {'FINISHED'}
    preview = tune_ops.preview_action(obj)
    first, last = (int(round(f)) for f in preview.frame_range)
    assert scene.frame_start <= first and scene.frame_end >= last, (scene.frame_start, scene.frame_end, first, last)

    mocap_first, mocap_last = (int(round(f)) for f in mocap.frame_range)
    mocap_travel, mocap_start = _hips_travel(obj, mocap, mocap_first, mocap_last)
    preview_travel, preview_start = _hips_travel(obj, preview, first, last)
    assert np.linalg.norm(mocap_travel) > 1.0 and np.linalg.norm(preview_travel) > 1.0
    cosine = mocap_travel @ preview_travel / np.linalg.norm(mocap_travel) / np.linalg.norm(preview_travel)
    assert cosine > 0.9, (mocap_travel, preview_travel)
    assert np.linalg.norm(preview_start - mocap_start) < 0.05, "the preview does not start where the MoCap does"


def test_preview_without_a_tuned_set_is_refused(walk_clips):
    _import(walk_clips[0])
    with pytest.raises(RuntimeError, match="run Tune first"):
        bpy.ops.walktune.preview()


def test_library_build_save_load_and_reopen(walk_clips, tmp_path):
    names = []
    for path in walk_clips:
        obj = _import(path)
        names.append(obj.name)
        assert bpy.ops.walktune.tune(all_cycles=True, budget=300, threads=2) == {'FINISHED'}
        assert len(tuned_sets.load(obj)) >= 2
    assert bpy.ops.walktune.build_library() == {'FINISHED'}
    scene = bpy.context.scene
    doc = library_store.document(scene)
    count, lengths, heights = library_store.summary(doc)
    expected = sum(len(tuned_sets.load(bpy.data.objects[n])) for n in names)
    assert count == expected
    assert lengths[0] < 0.65 < lengths[1], "the two walks' step lengths should bracket 0.65 m"
    # A sample sits at its tuned set's own step length and height (a 300-evaluation tune may leave the
    # step height at its default, so the two walks need not differ in it).
    for sample in doc["samples"]:
        leg = sample["provenance"]["leg_length_m"]
        assert sample["coordinates"]["step_height_m"] == pytest.approx(sample["parameters"]["step_height"] * leg)
    assert 0.0 < heights[0] <= heights[1]

    out = str(tmp_path / "lib.json")
    assert bpy.ops.walktune.save_library(filepath=out) == {'FINISHED'}
    from walktune.io.library_file import load_library

    library = load_library(out)
    assert len(library.samples) == count
    answer = library.query(0.65 / library.median_leg_length_m(), 0.11 / library.median_leg_length_m())
    assert len(answer["parameters"]) == 194

    blend = str(tmp_path / "scene.blend")
    stored_sets = {n: tuned_sets.load(bpy.data.objects[n]) for n in names}
    bpy.ops.wm.save_as_mainfile(filepath=blend)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    assert library_store.document(bpy.context.scene) is None
    bpy.ops.wm.open_mainfile(filepath=blend)
    assert library_store.document(bpy.context.scene) == doc
    for name in names:
        assert tuned_sets.load(bpy.data.objects[name]) == stored_sets[name]

    bpy.ops.wm.read_factory_settings(use_empty=True)
    assert bpy.ops.walktune.load_library(filepath=out) == {'FINISHED'}
    assert library_store.summary(library_store.document(bpy.context.scene))[0] == count


def test_add_to_library_replaces_a_retuned_cycle(walk_clips):
    _import(walk_clips[1])
    assert bpy.ops.walktune.tune(cycle=0, budget=300) == {'FINISHED'}
    assert bpy.ops.walktune.tune(cycle=1, budget=300) == {'FINISHED'}
    assert bpy.ops.walktune.add_to_library() == {'FINISHED'}
    assert library_store.summary(library_store.document(bpy.context.scene))[0] == 2
    assert bpy.ops.walktune.tune(cycle=1, budget=300, seed=7) == {'FINISHED'}
    assert bpy.ops.walktune.add_to_library() == {'FINISHED'}
    doc = library_store.document(bpy.context.scene)
    assert library_store.summary(doc)[0] == 2
    seeds = sorted(s["fit"]["seed"] for s in doc["samples"])
    assert seeds == [1, 7]


def test_load_library_names_the_bad_field(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"format": "walktune.library", "version": 1, "parameter_names": []}))
    with pytest.raises(RuntimeError, match="parameter_names"):
        bpy.ops.walktune.load_library(filepath=str(bad))


def test_tuned_sets_property_errors_name_the_field(walk_clips):
    obj = _import(walk_clips[0])
    obj[tuned_sets.PROPERTY] = json.dumps({"format": tuned_sets.FORMAT, "version": 1, "sets": [{"cycle": 0}]})
    with pytest.raises(tuned_sets.TunedSetsError, match=r"sets\[0\]"):
        tuned_sets.load(obj)
    with pytest.raises(RuntimeError, match=r"sets\[0\]"):
        bpy.ops.walktune.add_to_library()
