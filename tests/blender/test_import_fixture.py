"""walktune.import_bvh on the hand-written fixture: structure, keys, scene settings, stored info."""

import bpy
import numpy as np
import pytest

import support
from walktune.blender import clip_info, fcurves

FIXTURE = support.data_file("tiny_chain.bvh")
JOINTS = ["root", "spine", "head", "arm", "hand", "hipjoint", "leg"]


def test_import_builds_one_bone_per_joint_and_keys_every_frame():
    obj = support.walktune_import(FIXTURE, scale=0.1)
    assert obj.type == 'ARMATURE'
    assert [b.name for b in obj.data.bones] == JOINTS or sorted(b.name for b in obj.data.bones) == sorted(JOINTS)
    assert obj.data.bones["leg"].parent.name == "hipjoint"
    assert obj.data.bones["hand"].parent.name == "arm"
    curves = fcurves.action_fcurves(obj)
    paths = {(c.data_path, c.array_index) for c in curves}
    # Location only where the file has position channels (root and arm), rotation everywhere.
    located = {p.split('"')[1] for p, _ in paths if p.endswith(".location")}
    assert located == {"root", "arm"}
    assert len(curves) == 2 * 3 + len(JOINTS) * 3
    for curve in curves:
        assert len(curve.keyframe_points) == 6
        frames = [k.co[0] for k in curve.keyframe_points]
        assert frames == [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
        assert {k.interpolation for k in curve.keyframe_points} == {'LINEAR'}
        assert curve.group is not None and curve.group.name == curve.data_path.split('"')[1]


def test_native_rotation_mode_follows_each_joint_channel_order():
    obj = support.walktune_import(FIXTURE, scale=0.1, rotate_mode='NATIVE')
    modes = {b.name: b.rotation_mode for b in obj.pose.bones}
    # BVH lists the outermost rotation first; Blender names a mode by the axis applied first.
    assert modes == {"root": "YXZ", "spine": "ZYX", "head": "XZY", "arm": "YXZ", "hand": "XYZ",
                     "hipjoint": "XYZ", "leg": "XYZ"}


def test_scene_rate_range_and_start_frame():
    scene = bpy.context.scene
    obj = support.walktune_import(FIXTURE, scale=0.1, frame_start=10)
    # Frame Time 0.0333333 is 30 fps written with 7 decimals: an integer rate, fps_base 1.
    assert (scene.render.fps, scene.render.fps_base) == (30, 1.0)
    assert (scene.frame_start, scene.frame_end) == (10, 15)
    frames = sorted({k.co[0] for c in fcurves.action_fcurves(obj) for k in c.keyframe_points})
    assert frames == [10.0, 11.0, 12.0, 13.0, 14.0, 15.0]


def test_scene_settings_left_alone_when_not_asked():
    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = 24, 1.0
    scene.frame_start, scene.frame_end = 1, 250
    support.walktune_import(FIXTURE, scale=0.1, update_scene_fps=False, update_scene_duration=False)
    assert (scene.render.fps, scene.render.fps_base, scene.frame_start, scene.frame_end) == (24, 1.0, 1, 250)


def test_fps_scale_spaces_keys_at_the_scene_rate():
    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = 60, 1.0
    obj = support.walktune_import(FIXTURE, scale=0.1, update_scene_fps=False, use_fps_scale=True)
    frames = [k.co[0] for k in fcurves.action_fcurves(obj)[0].keyframe_points]
    np.testing.assert_allclose(frames, 1.0 + np.arange(6) * 60 * 0.0333333, rtol=0, atol=1e-4)


@pytest.mark.parametrize("rotate_mode", ["NATIVE", "QUATERNION", "XYZ", "ZXY"])
@pytest.mark.parametrize("axes", [("-Z", "Y"), ("Y", "Z"), ("X", "-Y")])
def test_fixture_joint_positions_equal_the_bundled_importer(rotate_mode, axes):
    forward, up = axes
    ours = support.walktune_import(FIXTURE, scale=0.1, axis_forward=forward, axis_up=up, rotate_mode=rotate_mode)
    theirs = support.bundled_import(FIXTURE, 0.1, axis_forward=forward, axis_up=up, rotate_mode=rotate_mode)
    heads = support.world_heads([ours, theirs], range(1, 7), JOINTS)
    np.testing.assert_allclose(heads[ours.name], heads[theirs.name], rtol=0, atol=1e-5)
    # Same rest armature too (heads, tails), so the two are comparable bone for bone.
    for name in JOINTS:
        a, b = ours.data.bones[name], theirs.data.bones[name]
        np.testing.assert_allclose(ours.matrix_world @ a.head_local, theirs.matrix_world @ b.head_local, atol=1e-6)
        np.testing.assert_allclose(ours.matrix_world @ a.tail_local, theirs.matrix_world @ b.tail_local, atol=1e-6)


def test_euler_curves_do_not_jump_a_full_turn():
    obj = support.walktune_import(FIXTURE, scale=0.1, rotate_mode='XYZ')
    for curve in fcurves.action_fcurves(obj):
        if curve.data_path.endswith("rotation_euler"):
            values = np.array([k.co[1] for k in curve.keyframe_points])
            assert np.all(np.abs(np.diff(values)) < np.pi), curve.data_path


def test_stored_info_without_gait_analysis():
    obj = support.walktune_import(FIXTURE, scale=0.1)
    info = clip_info.load(obj)
    assert info is not None
    assert info["source"] == FIXTURE
    assert info["unit_scale"] == pytest.approx(0.1)
    assert info["unit_detected"] is False
    assert info["frame_count"] == 6 and info["joint_count"] == 7
    # A chain with no recognisable legs imports, but says why there is no analysis.
    assert info["gait"] is None
    assert info["gait_error"]


def test_import_selects_and_activates_the_armature():
    bpy.ops.object.empty_add()
    other = bpy.context.active_object
    obj = support.walktune_import(FIXTURE, scale=0.1)
    assert bpy.context.view_layer.objects.active == obj
    assert obj.select_get() and not other.select_get()


def test_undo_step_and_options_are_declared():
    from walktune.blender.import_bvh import WALKTUNE_OT_import_bvh as op

    assert op.bl_options == {'REGISTER', 'UNDO'}
    assert op.bl_label and op.bl_description
    props = bpy.ops.walktune.import_bvh.get_rna_type().properties
    for name in ("unit", "scale", "axis_forward", "axis_up", "rotate_mode", "frame_start", "use_fps_scale",
                 "update_scene_fps", "update_scene_duration"):
        assert props[name].description, name
    assert props["axis_forward"].default == "AUTO" and props["axis_up"].default == "AUTO"


def test_a_z_up_centimetre_file_with_a_folded_rest_imports_with_the_detected_axes():
    import os

    path = os.path.join(support.REPO_ROOT, "tests", "data", "bvh", "layouts", "walk_cm_z_up_folded.bvh")
    obj = support.walktune_import(path)
    info = clip_info.load(obj)
    assert (info["unit_scale"], info["unit_rule"], info["axis_up"], info["axis_forward"]) == (0.01, "leg", "Z", "Y")
    assert info["unit_detected"] is True and info["axis_up_detected"] is True
    assert len(info["gait"]["steps"]) == 4
    assert clip_info.units_summary(info) == "0.01 m per unit (from the leg bones), up Z (detected)"
    # An explicit up axis wins (here a wrong one: the gait is then not that of a walk).
    obj = support.walktune_import(path, axis_up="Y", axis_forward="-Z")
    info = clip_info.load(obj)
    assert (info["axis_up"], info["axis_forward"], info["axis_up_detected"]) == ("Y", "-Z", False)
    # A unit picked from the Unit menu is used as given, not detected.
    obj = support.walktune_import(path, unit='CENTIMETRE')
    info = clip_info.load(obj)
    assert (info["unit_scale"], info["unit_detected"]) == (0.01, False)
