"""walk_bake on an imported armature and on the Rigify human metarig: the evaluated bone heads follow the
walk, the rig's own action survives, re-baking replaces only walktune's curves, undo and NLA work."""

import os

import bpy
import numpy as np
import pytest

import support
from pose_reference import forward_kinematics
from walktune import path_walk
from walktune.blender import fcurves, rig_skeleton, walk_bake
from walktune.blender.walk_bake import BakeError
from walktune.native import _native
from walktune.rotations import matrices_to_quaternions, quaternion_multiply

CMU_LIKE = os.path.join(support.REPO_ROOT, "tests", "data", "bvh", "skeletons", "cmu_like.bvh")
TOLERANCE_M = 1e-4


def _walk(rig, cycles=2):
    """A walk on the rig's own skeleton along a straight path."""
    rest = rig.clip.model_positions()[0]
    leg = float(_native.leg_length(rig.clip))
    pelvis = rest[rig.roles["pelvis"]]
    ground = float(rest[:, 2].min())
    length = 1.5 * leg * cycles
    points = [[pelvis[0], pelvis[1], ground], [pelvis[0], pelvis[1] + length, ground]]
    segments = [{"start_m": 0.0, "step_length_m": 0.7 * leg, "step_height_m": 0.1 * leg, "rise_m": 0.0}]
    return path_walk.walk(rig.clip, points, segments, fps=30.0)["clip"]


def _metarig():
    bpy.ops.preferences.addon_enable(module="rigify")
    bpy.ops.object.armature_human_metarig_add()
    return bpy.context.active_object


def _assert_follows(obj, walk, rig, frame_start=1):
    frames = [frame_start + f for f in range(walk.frame_count)]
    heads = support.world_heads([obj], frames, rig.bone_names)[obj.name]
    world = np.array(obj.matrix_world)
    expected = walk.model_positions() @ world[:3, :3].T + world[:3, 3]
    error = np.abs(heads - expected).max()
    assert error <= TOLERANCE_M, "bone heads off the walk by %.3g m" % error


def _curve_snapshot(action):
    return {(c.data_path, c.array_index): [tuple(k.co) for k in c.keyframe_points]
            for c in fcurves.action_curves(action, _slot(action))}


def _slot(action):
    return action.slots[0] if fcurves.uses_slotted_actions() and len(action.slots) else None


def _paths(action):
    return [(c.data_path, c.array_index) for c in fcurves.action_curves(action, _slot(action))]


def test_imported_armature_follows_the_walk_and_its_own_action_survives():
    obj = support.walktune_import(CMU_LIKE)
    mocap = obj.animation_data.action
    before = _curve_snapshot(mocap)
    rig = rig_skeleton.rig_clip(obj)
    walk = _walk(rig)
    report = walk_bake.bake_walk(obj, walk, rig)

    action = obj.animation_data.action
    assert action.name == report.action_name == "%s_walktune_walk" % obj.name
    assert walk_bake.walk_action(obj) == action and action != mocap
    assert report.frames == walk.frame_count and (report.frame_start, report.frame_end) == (1, walk.frame_count)
    assert report.bones == len(rig.bone_names) and report.curves == len(_paths(action))
    assert report.kept_action == mocap.name and any(mocap.name in n for n in report.notes)
    _assert_follows(obj, walk, rig)
    # The user's action: still there, kept in the file, not a key changed.
    assert bpy.data.actions.get(mocap.name) == mocap and mocap.use_fake_user
    assert _curve_snapshot(mocap) == before
    # Location only where the walk moves a bone (the root).
    located = {walk_bake.bone_of_path(p) for p, _ in _paths(action) if p.endswith(".location")}
    assert located == {rig.bone_names[0]}


def test_rebake_replaces_only_what_walktune_baked():
    obj = support.walktune_import(CMU_LIKE)
    rig = rig_skeleton.rig_clip(obj)
    walk_bake.bake_walk(obj, _walk(rig, 2), rig)
    action = walk_bake.walk_action(obj)
    # The user adds curves of their own to walktune's action: a custom property, and a channel of a
    # baked bone that walktune does not key.
    writer = fcurves.ActionWriter(obj, action=action, assign=False)
    writer.add_curves('["user_prop"]', [1.0, 5.0], [[0.0], [1.0]], "User")
    writer.add_curves(fcurves.bone_path_prefix("Head") + ".scale", [1.0, 9.0], [[1, 1, 1], [1.2, 1.2, 1.2]], "Head")
    user_curves = {k: v for k, v in _curve_snapshot(action).items()
                   if k[0] == '["user_prop"]' or k[0].endswith('"Head"].scale')}
    assert len(user_curves) == 4

    walk = _walk(rig, 3)
    report = walk_bake.bake_walk(obj, walk, rig)
    assert walk_bake.walk_action(obj) == action and report.action_name == action.name
    assert report.replaced_curves == report.curves
    paths = _paths(action)
    assert len(paths) == len(set(paths)), "a re-bake left duplicate curves"
    snapshot = _curve_snapshot(action)
    assert {k: snapshot[k] for k in user_curves} == user_curves
    assert all(len(snapshot[k]) in (1, walk.frame_count) for k in snapshot if k not in user_curves)
    assert max(len(v) for v in snapshot.values()) == walk.frame_count
    assert len(bpy.data.actions) == 2   # the MoCap action and walktune's, no third
    _assert_follows(obj, walk, rig)


def test_remove_walk_gives_back_the_previous_action():
    obj = support.walktune_import(CMU_LIKE)
    mocap = obj.animation_data.action
    had_fake_user = mocap.use_fake_user
    rig = rig_skeleton.rig_clip(obj)
    report = walk_bake.bake_walk(obj, _walk(rig), rig)
    removed = walk_bake.remove_walk(obj)
    assert removed and removed.removed_action == report.action_name and removed.restored_action == mocap.name
    assert obj.animation_data.action == mocap and mocap.use_fake_user == had_fake_user
    assert bpy.data.actions.get(report.action_name) is None
    assert walk_bake.walk_action(obj) is None
    assert not walk_bake.remove_walk(obj)


def test_push_to_nla_puts_the_walk_on_its_own_track_and_a_rebake_can_take_it_back():
    obj = support.walktune_import(CMU_LIKE)
    mocap = obj.animation_data.action
    rig = rig_skeleton.rig_clip(obj)
    walk = _walk(rig)
    report = walk_bake.bake_walk(obj, walk, rig, frame_start=11, push_to_nla=True)
    anim = obj.animation_data
    assert report.pushed_to_nla and report.nla_track == "walktune"
    track = anim.nla_tracks["walktune"]
    assert [s.action for s in track.strips] == [walk_bake.walk_action(obj)]
    assert track.strips[0].frame_start == 11
    assert anim.action is None and mocap.use_fake_user
    _assert_follows(obj, walk, rig, frame_start=11)

    # Baking again onto the NLA replaces the strip; baking without it makes the walk active again.
    walk_bake.bake_walk(obj, walk, rig, frame_start=11, push_to_nla=True)
    assert len(anim.nla_tracks["walktune"].strips) == 1
    walk_bake.bake_walk(obj, walk, rig, frame_start=11)
    assert anim.nla_tracks.get("walktune") is None and anim.action == walk_bake.walk_action(obj)
    assert walk_bake.remove_walk(obj).restored_action == mocap.name


def test_rigify_metarig_follows_the_walk_in_every_rotation_mode():
    obj = _metarig()
    # The metarig's own bones use quaternions and YXZ Eulers; add axis-angle and a user action.
    obj.pose.bones["shin.L"].rotation_mode = 'AXIS_ANGLE'
    obj.pose.bones["upper_arm.R"].rotation_mode = 'ZXY'
    obj.pose.bones["spine.004"].keyframe_insert("rotation_quaternion", frame=1)
    user = obj.animation_data.action
    rig = rig_skeleton.rig_clip(obj)
    assert rig.preset == "rigify_metarig"
    walk = _walk(rig)
    report = walk_bake.bake_walk(obj, walk, rig)
    assert report.kept_action == user.name and bpy.data.actions.get(user.name) == user
    _assert_follows(obj, walk, rig)
    action = walk_bake.walk_action(obj)
    paths = {p for p, _ in _paths(action)}
    assert fcurves.bone_path_prefix("shin.L") + ".rotation_axis_angle" in paths
    assert fcurves.bone_path_prefix("upper_arm.R") + ".rotation_euler" in paths
    # Quaternion keys stay in one hemisphere from frame to frame (no flips through zero).
    for curve_set in _quaternion_tracks(action).values():
        q = np.array(curve_set)
        assert (np.einsum("fk,fk->f", q[1:], q[:-1]) > 0).all()


def _quaternion_tracks(action):
    tracks = {}
    for curve in fcurves.action_curves(action, _slot(action)):
        if curve.data_path.endswith("rotation_quaternion") and len(curve.keyframe_points) > 1:
            values = [k.co[1] for k in curve.keyframe_points]
            tracks.setdefault(curve.data_path, [None] * 4)[curve.array_index] = values
    return {p: list(zip(*v)) for p, v in tracks.items() if all(c is not None for c in v)}


class _MotionClip:
    """A clip-like object with arbitrary local motion on a rig skeleton (the core makes walks only)."""

    def __init__(self, rest, rotations, translations, fps=30.0):
        self.joint_names, self.parents = list(rest.joint_names), list(rest.parents)
        self.joint_count, self.frame_count, self.fps = rest.joint_count, rotations.shape[0], fps
        self.rest_translations, self.rest_rotations = rest.rest_translations, rest.rest_rotations
        self.rotations, self.translations = rotations, translations

    def model_transforms(self):
        local = quaternion_multiply(np.asarray(self.rest_rotations)[None], self.rotations)
        pos, rot = forward_kinematics(self.parents, self.translations, local)
        return pos, matrices_to_quaternions(rot)

    def model_positions(self):
        return self.model_transforms()[0]


def _random_motion(rig, moved, seed=7, frames=5):
    rng = np.random.default_rng(seed)
    q = rng.normal(size=(frames, rig.joint_count, 4))
    q /= np.linalg.norm(q, axis=2, keepdims=True)
    t = np.repeat(rig.clip.rest_translations[None], frames, axis=0)
    for name in moved:
        t[:, rig.joint_of(name)] += rng.normal(scale=0.05, size=(frames, 3))
    return _MotionClip(rig.clip, q, t)


def test_bones_without_inherited_rotation_or_local_location_still_land_on_the_walk():
    obj = support.walktune_import(CMU_LIKE)
    bones = obj.data.bones
    bones["Spine"].use_inherit_rotation = False
    bones["Neck"].use_inherit_rotation = False
    bones["Hips"].use_local_location = False
    bones["LHipJoint"].use_local_location = False
    bones["LeftShoulder"].use_inherit_rotation = False
    bones["LeftShoulder"].use_local_location = False
    rig = rig_skeleton.rig_clip(obj)
    walk = _random_motion(rig, ["Hips", "LHipJoint", "LeftShoulder", "Neck", "RHipJoint"])
    report = walk_bake.bake_walk(obj, walk, rig)
    assert not report.warnings
    _assert_follows(obj, walk, rig)


def test_a_walk_moving_connected_bones_is_reported():
    obj = support.walktune_import(CMU_LIKE)
    assert obj.data.bones["LeftLeg"].use_connect
    rig = rig_skeleton.rig_clip(obj)
    report = walk_bake.bake_walk(obj, _random_motion(rig, ["LeftLeg"]), rig)
    assert any("connected" in w and "LeftLeg" in w for w in report.warnings)
    located = {walk_bake.bone_of_path(p) for p, _ in _paths(walk_bake.walk_action(obj)) if p.endswith(".location")}
    assert "LeftLeg" not in located


def test_undo_takes_the_bake_back():
    obj = support.walktune_import(CMU_LIKE)
    name, mocap_name = obj.name, obj.animation_data.action.name
    rig = rig_skeleton.rig_clip(obj)
    walk = _walk(rig)
    bpy.ops.ed.undo_push(message="before bake")
    walk_bake.bake_walk(obj, walk, rig)
    bpy.ops.ed.undo_push(message="bake")
    assert bpy.data.actions.get("%s_walktune_walk" % name) is not None
    assert bpy.ops.ed.undo() == {'FINISHED'}
    obj = bpy.data.objects[name]    # undo reloads the file's data: old references are gone
    assert obj.animation_data.action.name == mocap_name
    assert bpy.data.actions.get("%s_walktune_walk" % name) is None
    assert walk_bake.walk_action(obj) is None


def test_progress_runs_from_zero_to_one():
    obj = support.walktune_import(CMU_LIKE)
    rig = rig_skeleton.rig_clip(obj)
    seen = []
    walk_bake.bake_walk(obj, _walk(rig), rig, progress=seen.append)
    assert seen[0] == 0.0 and seen[-1] == 1.0 and seen == sorted(seen) and len(seen) > 10


def test_a_name_taken_by_a_user_action_is_not_overwritten():
    obj = support.walktune_import(CMU_LIKE)
    theirs = bpy.data.actions.new("%s_walktune_walk" % obj.name)
    theirs.use_fake_user = True
    rig = rig_skeleton.rig_clip(obj)
    report = walk_bake.bake_walk(obj, _walk(rig), rig)
    assert report.action_name != theirs.name and len(_paths(theirs)) == 0
    assert any(theirs.name in n for n in report.notes)


def test_a_duplicated_rig_bakes_into_its_own_action():
    obj = support.walktune_import(CMU_LIKE)
    rig = rig_skeleton.rig_clip(obj)
    walk_bake.bake_walk(obj, _walk(rig, 2), rig)
    original = walk_bake.walk_action(obj)
    before = _curve_snapshot(original)
    twin = obj.copy()   # carries the custom properties, walktune's pointer to its action included
    bpy.context.scene.collection.objects.link(twin)
    assert walk_bake.walk_action(twin) is None
    walk = _walk(rig_skeleton.rig_clip(twin), 3)
    report = walk_bake.bake_walk(twin, walk, rig_skeleton.rig_clip(twin))
    assert report.action_name != original.name and walk_bake.walk_action(obj) == original
    assert _curve_snapshot(original) == before
    _assert_follows(twin, walk, rig)
    # A renamed rig still owns its walk.
    obj.name = "renamed"
    assert walk_bake.walk_action(obj) == original


def test_walks_on_another_skeleton_and_bad_frames_are_refused():
    obj = support.walktune_import(CMU_LIKE)
    rig = rig_skeleton.rig_clip(obj)
    other = rig_skeleton.rig_clip(_metarig())
    with pytest.raises(BakeError, match="not on this rig's skeleton"):
        walk_bake.bake_walk(obj, _walk(other), rig)
    with pytest.raises(BakeError, match="frame_start"):
        walk_bake.bake_walk(obj, _walk(rig), rig, frame_start=float("nan"))
    assert walk_bake.walk_action(obj) is None
