"""walktune.import_bvh on real CMU clips from ../shared/mocap/ (skipped when that folder is absent)."""

import bpy
import numpy as np
import pytest

import support
from walktune.blender import clip_info, fcurves

EQUALITY_CLIPS = ["cmu_07_01_walk.bvh", "cmu_02_01_walk.bvh", "cmu_143_17_walk_up_stairs_and_over.bvh"]


@pytest.mark.parametrize("name", EQUALITY_CLIPS)
def test_joint_positions_equal_the_bundled_importer_on_every_frame(name):
    path = support.shared_clip(name)
    ours = support.walktune_import(path, scale=support.CMU_UNIT, rotate_mode='NATIVE')
    theirs = support.bundled_import(path, support.CMU_UNIT, rotate_mode='NATIVE')
    frame_count = clip_info.load(ours)["frame_count"]
    bones = [b.name for b in ours.pose.bones]
    heads = support.world_heads([ours, theirs], range(1, frame_count + 1), bones)
    error = np.abs(heads[ours.name] - heads[theirs.name]).max()
    assert error <= 1e-4, "%s: worst joint position difference %.3g m" % (name, error)


def test_quaternion_mode_equals_the_bundled_importer():
    path = support.shared_clip("cmu_07_01_walk.bvh")
    ours = support.walktune_import(path, scale=support.CMU_UNIT, rotate_mode='QUATERNION')
    theirs = support.bundled_import(path, support.CMU_UNIT, rotate_mode='QUATERNION')
    bones = [b.name for b in ours.pose.bones]
    frames = range(1, clip_info.load(ours)["frame_count"] + 1, 7)
    heads = support.world_heads([ours, theirs], frames, bones)
    assert np.abs(heads[ours.name] - heads[theirs.name]).max() <= 1e-4
    # Same bones (rest matrices, tails) and so the same keys, curve for curve. Except, from 4.5 on (the
    # versions tested after 3.4), where the bundled importer now ends a bone with several children at
    # its head plus the mean of their offsets, not at that mean alone: walktune keeps 3.4's rule on every
    # version, so a clip imports to the same armature everywhere (docs/addon.md). Those bones' rest
    # orientations and channels, and the channels of their children (relative to that rest), are
    # compared on 3.4 only.
    changed_rule = set()
    if bpy.app.version >= (4, 5, 0):
        changed_rule = {b.name for b in ours.data.bones if len(b.children) > 1}
        assert changed_rule, "the clip has no bone with several children"
    for name in bones:
        if name in changed_rule:
            continue
        np.testing.assert_allclose(np.array(ours.data.bones[name].matrix_local),
                                   np.array(theirs.data.bones[name].matrix_local), atol=1e-5)
        np.testing.assert_allclose(ours.data.bones[name].tail_local, theirs.data.bones[name].tail_local, atol=1e-5)

    def curves(obj):
        return {(c.data_path, c.array_index): c for c in fcurves.action_fcurves(obj)}

    ours_curves, theirs_curves = curves(ours), curves(theirs)
    assert set(ours_curves) == set(theirs_curves)
    collapsed = 0
    for key, curve in ours_curves.items():
        bone = ours.data.bones[key[0].split('"')[1]]
        if bone.name in changed_rule or (bone.parent is not None and bone.parent.name in changed_rule):
            continue
        theirs_keys = np.array([k.co for k in theirs_curves[key].keyframe_points])
        if len(curve.keyframe_points) == 1:
            # A still channel keyed once: the bundled importer's keys all hold that one value.
            collapsed += 1
            assert curve.keyframe_points[0].co[0] == theirs_keys[0, 0]
            np.testing.assert_allclose(theirs_keys[:, 1], curve.keyframe_points[0].co[1], atol=1e-5,
                                       err_msg=str(key))
            continue
        values = np.array([k.co for k in curve.keyframe_points])
        np.testing.assert_allclose(values, theirs_keys, atol=1e-5, err_msg=str(key))
    # The CMU clips hold some joints still (e.g. the zero-length hip joints): those are collapsed.
    assert 0 < collapsed < len(ours_curves)


def test_detected_unit_scale_and_gait_analysis_stored():
    scene = bpy.context.scene
    obj = support.walktune_import(support.shared_clip("cmu_07_01_walk.bvh"), scale=0.0)
    info = clip_info.load(obj)
    assert info["unit_detected"] is True
    assert info["unit_scale"] == pytest.approx(support.CMU_UNIT, rel=1e-3)
    assert info["frame_count"] == 317 and info["joint_count"] == 31
    # Frame Time 0.0083333: 120 fps exactly, not fps_base 0.999996.
    assert (scene.render.fps, scene.render.fps_base) == (120, 1.0)
    assert (scene.frame_start, scene.frame_end) == (1, 317)
    gait = info["gait"]
    assert gait is not None, info["gait_error"]
    assert len(gait["steps"]) >= 2
    for step in gait["steps"]:
        assert step["foot"] in ("L", "R")
        assert 0.2 < step["step_length_m"] < 1.2
    assert gait["roles"]["complete"] is True


def test_every_joint_keyed_on_every_frame():
    path = support.shared_clip("cmu_02_01_walk.bvh")
    obj = support.walktune_import(path, scale=support.CMU_UNIT, still_channels_one_key=False)
    curves = fcurves.action_fcurves(obj)
    # Hips: location and rotation; every other joint: rotation (31 joints, Euler).
    assert len(curves) == 3 + 31 * 3
    assert {len(c.keyframe_points) for c in curves} == {344}

    # By default a channel that never changes gets one key holding the same value on every frame.
    still = support.walktune_import(path, scale=support.CMU_UNIT)
    by_key = {(c.data_path, c.array_index): c for c in curves}
    counts = set()
    for curve in fcurves.action_fcurves(still):
        full = by_key[(curve.data_path, curve.array_index)]
        counts.add(len(curve.keyframe_points))
        if len(curve.keyframe_points) == 1:
            values = np.array([k.co[1] for k in full.keyframe_points])
            assert np.all(values == curve.keyframe_points[0].co[1])
            assert curve.evaluate(200.0) == values[199]
    assert counts == {1, 344}
