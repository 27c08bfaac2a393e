"""rigify_rig: the ORG- skeleton of a generated Rigify rig, and control keys that replay a walk on it.

The keys are checked the way an animator would see them: baked into an Action, played frame by frame,
and the evaluated ORG- and DEF- bones (through the object's matrix_world) compared with the walk.
"""

import time

import bpy
import numpy as np
import pytest
from mathutils import Matrix

import rigify_fixture
import support
from walktune import path_walk, walk_checks
from walktune.blender import rigify_rig, walk_bake
from walktune.blender.rig_skeleton import KIND_RIGIFY_GENERATED, RigError
from walktune.native import _native
from walktune.rotations import quaternions_to_matrices

# Acceptance: feet within 1 cm; the solve is exact up to Blender's single precision, so every mapped
# bone is held to a tenth of a millimetre and a thousandth of a radian.
FEET_M = 0.01
MAPPED_M = 1e-4
MAPPED_RAD = 1e-3


@pytest.fixture
def generated(tmp_path_factory):
    return rigify_fixture.generated_rig(tmp_path_factory.getbasetemp())


def _mapped(roles):
    joints = [roles["pelvis"], *roles["spine"], *roles["neck"], roles["head"]]
    for side in ("left", "right"):
        joints += [roles[side][r] for r in ("hip", "knee", "ankle", "toe", "clavicle", "shoulder", "elbow", "wrist")]
    return joints


def _feet(roles):
    return [roles[side][r] for side in ("left", "right") for r in ("ankle", "toe")]


def _evaluated(obj, skeleton, frames, prefix="ORG-"):
    """(F, J, 3) world heads and (F, J, 3, 3) world rotations of the bones standing for the mapped joints."""
    scene = bpy.context.scene
    joints = _mapped(skeleton.roles)
    names = [prefix + skeleton.bone_names[j][len("ORG-"):] for j in joints]
    heads = np.empty((len(frames), len(joints), 3))
    rotations = np.empty((len(frames), len(joints), 3, 3))
    for row, frame in enumerate(frames):
        scene.frame_set(frame)
        world = obj.matrix_world
        for k, name in enumerate(names):
            m = world @ obj.pose.bones[name].matrix
            heads[row, k] = m.translation
            rotations[row, k] = np.array(m.to_3x3().normalized())
    return joints, heads, rotations


def _world_targets(obj, walk_clip, joints):
    positions, rotations = walk_clip.model_transforms()
    world = np.array(obj.matrix_world)
    heads = positions[:, joints] @ world[:3, :3].T + world[:3, 3]
    rot = np.linalg.svd(world[:3, :3])
    rotation = rot[0] @ rot[2]
    return heads, rotation @ quaternions_to_matrices(rotations[:, joints])


def _angle(a, b):
    # From the chord, not the trace: arccos near 1 would turn single-precision noise into 1e-4 rad.
    chord = np.linalg.norm(a - b, axis=(-2, -1)) / (2.0 * np.sqrt(2.0))
    return 2.0 * np.arcsin(np.clip(chord, 0.0, 1.0))


def test_generated_rigs_are_told_from_metarigs_and_plain_armatures(generated):
    obj, metarig = generated
    assert rigify_rig.is_generated_rigify(obj)
    assert not rigify_rig.is_generated_rigify(metarig)
    plain = bpy.data.objects.new("plain", bpy.data.armatures.new("plain"))
    assert not rigify_rig.is_generated_rigify(plain)
    # Without the rig_id Rigify stamps on the data, the root and torso controls still tell it.
    del obj.data["rig_id"]
    assert rigify_rig.is_generated_rigify(obj)


def test_walk_skeleton_is_the_org_bones_in_the_metarigs_hierarchy(generated):
    obj, metarig = generated
    skeleton = rigify_rig.walk_skeleton(obj)
    assert skeleton.kind == KIND_RIGIFY_GENERATED and skeleton.preset == "rigify_generated"
    assert skeleton.roles["complete"]
    names = skeleton.bone_names
    assert sorted(names) == sorted(b.name for b in obj.data.bones if b.name.startswith("ORG-"))
    assert names == list(skeleton.clip.joint_names)
    face = metarig.data.bones["face"]
    for j, par in enumerate(skeleton.clip.parents):
        assert par < j
        meta = metarig.data.bones[names[j][len("ORG-"):]]
        # Rigify's face rig keeps its bones under ORG-face, not the metarig's chains inside the face.
        if meta != face and face in meta.parent_recursive:
            assert "ORG-face" in [names[a] for a in _ancestors(skeleton.clip.parents, j)]
            continue
        assert (names[par] if par >= 0 else None) == ("ORG-" + meta.parent.name if meta.parent else None), names[j]
    for role, name in (("pelvis", "ORG-spine"), ("head", "ORG-spine.006")):
        assert names[skeleton.roles[role]] == name
    assert names[skeleton.roles["left"]["ankle"]] == "ORG-foot.L"
    assert names[skeleton.roles["right"]["wrist"]] == "ORG-hand.R"
    positions, rotations = skeleton.clip.model_transforms()
    for j, name in enumerate(names):
        bone = obj.data.bones[name]
        np.testing.assert_allclose(positions[0, j], bone.head_local, atol=1e-5)
        np.testing.assert_allclose(quaternions_to_matrices(rotations[0, j]),
                                   np.array(bone.matrix_local.to_3x3()), atol=1e-5)


def _ancestors(parents, j):
    out = []
    while parents[j] >= 0:
        j = parents[j]
        out.append(j)
    return out


def test_walk_skeleton_names_the_rig_and_what_is_missing(generated):
    obj, _ = generated
    plain = support.armature("plain", [("bone", (0, 0, 0), (0, 0, 1), None)])
    with pytest.raises(RigError, match="'plain' is not a rig generated by Rigify"):
        rigify_rig.walk_skeleton(plain)
    obj.data.bones["ORG-foot.L"].name = "ORG-heel_stand_in.L"
    with pytest.raises(RigError, match=r"armature 'rig'.*ankle\.L"):
        rigify_rig.walk_skeleton(obj)


def test_keys_on_the_controls_replay_a_straight_walk_exactly_and_leave_the_rig_as_it_was(generated):
    obj, _ = generated
    obj.matrix_world = Matrix.Translation((1.0, -2.0, 0.25)) @ Matrix.Rotation(0.4, 4, 'Z')
    skeleton = rigify_rig.walk_skeleton(obj)
    walk_clip = _native.synthesize(skeleton.clip, _native.default_params(), 2, 60, 30.0)
    # The user's own pose and action must neither leak into the solve nor be lost by it.
    user_action = bpy.data.actions.new("user_action")
    obj.animation_data_create().action = user_action
    obj.pose.bones["torso"].location = (0.0, 0.1, 0.0)
    obj.pose.bones["torso"].keyframe_insert("location", frame=1)
    obj.pose.bones["thigh_fk.L"].rotation_quaternion = (0.9, 0.3, 0.0, 0.0)
    before = _pose_snapshot(obj)

    frames = []
    started = time.perf_counter()
    channels = rigify_rig.control_channels(obj, walk_clip, skeleton, progress=lambda done, total: frames.append(
        (done, total)))
    seconds = time.perf_counter() - started
    assert frames[-1] == (walk_clip.frame_count, walk_clip.frame_count)
    assert _pose_snapshot(obj) == before
    assert obj.animation_data.action == user_action
    assert obj.pose.bones["thigh_parent.L"]["IK_FK"] == 0.0

    paths = {path: (count, group, values) for path, count, group, values in channels}
    for name in ("thigh_parent.L", "thigh_parent.R", "upper_arm_parent.L", "upper_arm_parent.R"):
        count, group, values = paths['pose.bones["%s"]["IK_FK"]' % name]
        assert count == 1 and group == name and np.all(values == 1.0)
    for name in ("torso", "thigh_fk.L", "shin_fk.R", "foot_fk.L", "toe_fk.R", "upper_arm_fk.L", "hand_fk.R",
                 "shoulder.L", "neck", "head", "spine_fk.001", "tweak_spine.002"):
        assert any(path.startswith('pose.bones["%s"].rotation' % name) for path in paths), name
    for name in ("hips", "chest"):
        np.testing.assert_allclose(paths['pose.bones["%s"].rotation_quaternion' % name][2], [[1, 0, 0, 0]] * 120)
    # The walk's root motion is carried by the torso.
    torso = paths['pose.bones["torso"].location'][2]
    assert np.ptp(torso[:, 1]) > 1.0

    walk_bake.apply_channels(obj, channels, frame_start=1, kind=KIND_RIGIFY_GENERATED)
    measured = _compare(obj, skeleton, walk_clip)
    print("\nrigify straight walk: %d frames, control_channels %.1f ms/frame; max error ORG %.2g m, DEF %.2g m, "
          "feet %.2g m, rotation %.2g rad" % (walk_clip.frame_count, 1000 * seconds / walk_clip.frame_count,
                                             measured["org_m"], measured["def_m"], measured["feet_m"],
                                             measured["rotation_rad"]))
    assert measured["feet_m"] < FEET_M
    assert measured["org_m"] < MAPPED_M and measured["def_m"] < MAPPED_M
    assert measured["rotation_rad"] < MAPPED_RAD


def _compare(obj, skeleton, walk_clip):
    frames = list(range(1, walk_clip.frame_count + 1))
    joints, org_heads, org_rot = _evaluated(obj, skeleton, frames)
    _, def_heads, _ = _evaluated(obj, skeleton, frames, prefix="DEF-")
    target_heads, target_rot = _world_targets(obj, walk_clip, joints)
    org_error = np.linalg.norm(org_heads - target_heads, axis=-1)
    def_error = np.linalg.norm(def_heads - target_heads, axis=-1)
    feet = [joints.index(j) for j in _feet(skeleton.roles)]
    return {"org_m": org_error.max(), "def_m": def_error.max(), "rotation_rad": _angle(org_rot, target_rot).max(),
            "feet_m": max(org_error[:, feet].max(), def_error[:, feet].max()), "org_heads": org_heads,
            "joints": joints}


def test_the_solve_follows_the_rigs_own_settings(generated):
    # Rigify's follow options change what the mechanism does; the probes find it out.
    obj, _ = generated
    obj.pose.bones["torso"]["head_follow"] = 1.0
    obj.pose.bones["torso"]["neck_follow"] = 0.2
    obj.pose.bones["thigh_parent.L"]["FK_limb_follow"] = 1.0
    obj.pose.bones["upper_arm_parent.R"]["FK_limb_follow"] = 0.5
    skeleton = rigify_rig.walk_skeleton(obj)
    walk_clip = _native.synthesize(skeleton.clip, _native.default_params(), 1, 30, 30.0)
    walk_bake.bake_walk(obj, walk_clip, skeleton, frame_start=1)
    measured = _compare(obj, skeleton, walk_clip)
    assert measured["org_m"] < MAPPED_M and measured["def_m"] < MAPPED_M
    assert measured["rotation_rad"] < MAPPED_RAD


def test_a_control_that_does_not_carry_its_bone_is_named(generated):
    obj, _ = generated
    skeleton = rigify_rig.walk_skeleton(obj)
    walk_clip = _native.synthesize(skeleton.clip, _native.default_params(), 1, 30, 30.0)
    pinned = obj.pose.bones["ORG-thigh.L"].constraints.new('COPY_LOCATION')
    pinned.target, pinned.subtarget = obj, "root"
    with pytest.raises(RigError, match=r"'rig': bone 'ORG-thigh\.L' does not follow control 'thigh_fk\.L'"):
        rigify_rig.control_channels(obj, walk_clip, skeleton)
    obj.pose.bones["ORG-thigh.L"].constraints.remove(pinned)
    bpy.context.scene.collection.objects.unlink(obj)
    with pytest.raises(RigError, match="'rig' is not in the active view layer"):
        rigify_rig.control_channels(obj, walk_clip, skeleton)


def _pose_snapshot(obj):
    return [(pb.name, tuple(round(v, 6) for v in (*pb.location, *pb.rotation_quaternion, *pb.rotation_euler,
                                                   *pb.scale)))
            for pb in obj.pose.bones]


def test_a_path_walk_baked_on_the_rig_keeps_its_feet_on_the_footprints(generated):
    obj, _ = generated
    skeleton = rigify_rig.walk_skeleton(obj)
    points = [[0.0, 0.0, 0.0], [0.0, 1.5, 0.0], [0.6, 3.0, 0.0]]
    segments = [{"start_m": 0.0, "step_length_m": 0.6, "step_height_m": 0.06, "rise_m": 0.0},
                {"start_m": 1.5, "step_length_m": 0.45, "step_height_m": 0.15, "rise_m": 0.0}]
    result = path_walk.walk(skeleton.clip, points, segments, preset=skeleton.preset)
    walk_clip = result["clip"]
    report = walk_bake.bake_walk(obj, walk_clip, skeleton, frame_start=1)
    assert report.frames == walk_clip.frame_count
    measured = _compare(obj, skeleton, walk_clip)
    print("\nrigify path walk: %d frames; max error ORG %.2g m, DEF %.2g m, feet %.2g m" % (
        walk_clip.frame_count, measured["org_m"], measured["def_m"], measured["feet_m"]))
    assert measured["feet_m"] < FEET_M and measured["org_m"] < MAPPED_M and measured["def_m"] < MAPPED_M
    # The acceptance metrics, on the evaluated bones (armature space at the identity object transform).
    index = {j: k for k, j in enumerate(measured["joints"])}
    heads = measured["org_heads"]
    roles = skeleton.roles
    tracks = {foot: {joint: heads[:, index[roles[side][joint]]] for joint in ("ankle", "toe")}
              for foot, side in (("L", "left"), ("R", "right"))}
    assert walk_checks.failures(walk_checks.measure(tracks, result)) == []
