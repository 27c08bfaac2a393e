"""rig_skeleton: the walk skeleton of an existing armature (rest data, order, roles) and its errors."""

import os
import sys
import types

import bpy
import numpy as np
import pytest

import support
from walktune.blender import rig_skeleton
from walktune.rotations import quaternions_to_matrices
from walktune.blender.rig_skeleton import RigError, RigSkeleton

CMU_LIKE = os.path.join(support.REPO_ROOT, "tests", "data", "bvh", "skeletons", "cmu_like.bvh")
RIGIFY_MODULE = "walktune.blender.rigify_rig"


def _metarig():
    bpy.ops.preferences.addon_enable(module="rigify")
    bpy.ops.object.armature_human_metarig_add()
    return bpy.context.active_object


def _assert_rest_matches_bones(obj, rig):
    positions, rotations = rig.clip.model_transforms()
    for j, name in enumerate(rig.bone_names):
        bone = obj.data.bones[name]
        # Bone matrices are single precision; composing them down a long chain (the face) adds up.
        np.testing.assert_allclose(positions[0, j], bone.head_local, atol=1e-5)
        rest = np.array([[bone.matrix_local[r][c] for c in range(3)] for r in range(3)])
        np.testing.assert_allclose(quaternions_to_matrices(rotations[0, j]), rest, atol=1e-5)


def test_imported_armature_gives_its_bones_in_parents_first_order_with_rest_and_roles():
    obj = support.walktune_import(CMU_LIKE)
    rig = rig_skeleton.rig_clip(obj)
    assert rig.kind == rig_skeleton.KIND_ARMATURE and rig.object_name == obj.name
    assert sorted(rig.bone_names) == sorted(b.name for b in obj.data.bones)
    assert rig.bone_names == list(rig.clip.joint_names)
    for j, par in enumerate(rig.clip.parents):
        assert par < j
        bone = obj.data.bones[rig.bone_names[j]]
        assert (bone.parent.name if bone.parent else None) == (rig.bone_names[par] if par >= 0 else None)
    assert rig.roles["complete"] and rig.preset == rig.roles["preset"] == "cmu_cgspeed"
    assert rig.bone_names[rig.roles["left"]["ankle"]] == "LeftFoot"
    assert rig.joint_of("LeftFoot") == rig.roles["left"]["ankle"]
    _assert_rest_matches_bones(obj, rig)


def test_rigify_metarig_maps_with_its_preset_and_keeps_its_rest_orientations():
    obj = _metarig()
    rig = rig_skeleton.rig_clip(obj)
    assert rig.preset == "rigify_metarig" and rig.roles["complete"]
    assert rig.joint_count == len(obj.data.bones)
    _assert_rest_matches_bones(obj, rig)


def test_rest_translations_are_heads_in_the_parent_bone_frame():
    obj = support.walktune_import(CMU_LIKE)
    rig = rig_skeleton.rig_clip(obj)
    j = rig.joint_of("LeftLeg")
    par = rig.clip.parents[j]
    parent = obj.data.bones[rig.bone_names[par]]
    bone = obj.data.bones["LeftLeg"]
    expected = parent.matrix_local.to_3x3().transposed() @ (bone.head_local - parent.head_local)
    np.testing.assert_allclose(rig.clip.rest_translations[j], expected, atol=1e-6)


def test_parents_first_order_is_stable_and_puts_parents_first():
    def bone(name, parent=None):
        return types.SimpleNamespace(name=name, parent=parent)

    root = bone("root")
    spine = bone("spine", root)
    head = bone("head", spine)
    arm = bone("arm", spine)
    listed = [head, arm, root, spine]
    order = rig_skeleton.parents_first_order(listed)
    assert [listed[i].name for i in order] == ["root", "spine", "head", "arm"]
    already = [root, spine, head, arm]
    assert rig_skeleton.parents_first_order(already) == [0, 1, 2, 3]


def test_subset_skeleton_parents_each_bone_to_its_nearest_chosen_ancestor():
    obj = support.walktune_import(CMU_LIKE)
    names = ["Hips", "LeftUpLeg", "LeftFoot", "Spine"]
    with pytest.raises(RigError, match="closest"):
        rig_skeleton.skeleton_from_bones(obj, names)
    bones = obj.data.bones
    assert bones["LeftFoot"].parent.parent.name == "LeftUpLeg"  # LeftLeg in between is left out
    orig = rig_skeleton._native.map_roles
    try:
        rig_skeleton._native.map_roles = lambda n, p, preset="auto": {
            "preset": "test", "complete": True, "missing": []}
        rig = rig_skeleton.skeleton_from_bones(obj, names)
    finally:
        rig_skeleton._native.map_roles = orig
    foot = rig.joint_of("LeftFoot")
    assert rig.bone_names[rig.clip.parents[foot]] == "LeftUpLeg"
    _assert_rest_matches_bones(obj, rig)


def test_not_an_armature_is_refused_by_name():
    bpy.ops.mesh.primitive_cube_add()
    cube = bpy.context.active_object
    with pytest.raises(RigError, match=r"'Cube' is not an armature \(it is a mesh\)"):
        rig_skeleton.rig_clip(cube)
    with pytest.raises(RigError, match="no armature"):
        rig_skeleton.rig_clip(None)


def test_non_uniform_and_mirroring_scales_are_refused():
    obj = support.walktune_import(CMU_LIKE)
    obj.scale = (1.0, 2.0, 1.0)
    bpy.context.view_layer.update()
    with pytest.raises(RigError, match="non-uniform scale .*apply the scale"):
        rig_skeleton.rig_clip(obj)
    obj.scale = (-1.0, -1.0, -1.0)
    bpy.context.view_layer.update()
    with pytest.raises(RigError, match="mirroring"):
        rig_skeleton.rig_clip(obj)
    obj.scale = (2.0, 2.0, 2.0)
    bpy.context.view_layer.update()
    assert rig_skeleton.rig_clip(obj).roles["complete"]


def test_incomplete_roles_list_what_is_missing_and_the_presets_tried():
    obj = support.armature("Stick", [("hips", (0, 0, 1), (0, 0, 1.2), None),
                              ("thigh_l", (0.1, 0, 1), (0.1, 0, 0.5), "hips")])
    with pytest.raises(RigError) as caught:
        rig_skeleton.rig_clip(obj)
    text = str(caught.value)
    assert "'Stick'" in text and "tried" in text and "knee.L" in text
    for preset in rig_skeleton._native.role_presets():
        assert preset in text
    with pytest.raises(RigError, match=r"tried mixamo\)"):
        rig_skeleton.rig_clip(obj, preset="mixamo")
    with pytest.raises(RigError, match="unknown role preset 'nope'"):
        rig_skeleton.rig_clip(obj, preset="nope")


def test_edit_mode_is_refused():
    obj = support.walktune_import(CMU_LIKE)
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.mode_set(mode='EDIT')
    try:
        with pytest.raises(RigError, match="Edit Mode"):
            rig_skeleton.rig_clip(obj)
    finally:
        bpy.ops.object.mode_set(mode='OBJECT')


def test_constraints_are_reported_as_warnings():
    obj = support.walktune_import(CMU_LIKE)
    obj.pose.bones["LeftHand"].constraints.new('COPY_ROTATION')
    rig = rig_skeleton.rig_clip(obj)
    assert any("constraints" in w and "LeftHand" in w for w in rig.warnings)


def test_generated_rigify_rigs_go_to_rigify_rig_when_it_is_there(monkeypatch):
    obj = support.walktune_import(CMU_LIKE)
    handed = RigSkeleton(obj.name, rig_skeleton.rig_clip(obj).clip,
                         [b for b in rig_skeleton.rig_clip(obj).bone_names], {"complete": True},
                         "rigify_generated", kind=rig_skeleton.KIND_RIGIFY_GENERATED)
    fake = types.ModuleType(RIGIFY_MODULE)
    fake.is_generated_rigify = lambda o: o == obj
    fake.walk_skeleton = lambda o: handed
    monkeypatch.setitem(sys.modules, RIGIFY_MODULE, fake)
    assert rig_skeleton.rig_clip(obj) is handed
    # An explicit other preset reads the bones themselves.
    assert rig_skeleton.rig_clip(obj, preset="cmu_cgspeed").kind == rig_skeleton.KIND_ARMATURE
    fake.is_generated_rigify = lambda o: False
    assert rig_skeleton.rig_clip(obj).kind == rig_skeleton.KIND_ARMATURE


def test_everything_works_without_rigify_rig(monkeypatch):
    # None in sys.modules makes importing it fail as a missing module does.
    monkeypatch.setitem(sys.modules, RIGIFY_MODULE, None)
    assert rig_skeleton._rigify_module() is None
    obj = support.walktune_import(CMU_LIKE)
    assert rig_skeleton.rig_clip(obj).roles["complete"]
