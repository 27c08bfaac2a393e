"""Where keys really go on the running Blender: an Action's slot and channelbag on 4.4+ (5.0 has no
Action.fcurves at all), Action.fcurves before 4.4. test_fcurves_slotted.py checks the same code
against stand-ins of the documented API; these run the real one."""

import os

import bpy

import support
from test_walk_bake import _walk
from walktune.blender import fcurves, rig_skeleton, walk_bake

CMU_LIKE = os.path.join(support.REPO_ROOT, "tests", "data", "bvh", "skeletons", "cmu_like.bvh")


def _keys_of(obj):
    """(slot or None, F-curves of the object's action), read through the API this Blender has."""
    anim = obj.animation_data
    action = anim.action
    if bpy.app.version < (4, 4, 0):
        assert not hasattr(anim, "action_slot")
        return None, list(action.fcurves)
    slot = anim.action_slot
    assert slot is not None, "%s animates %s through no slot" % (obj.name, action.name)
    assert slot.identifier == "OB" + obj.name and slot.target_id_type == 'OBJECT', slot.identifier
    bags = [strip.channelbag(slot) for layer in action.layers for strip in layer.strips]
    bags = [bag for bag in bags if bag is not None]
    assert len(bags) == 1, "%d channelbags for %s" % (len(bags), slot.identifier)
    return slot, list(bags[0].fcurves)


def test_this_blender_takes_the_action_path_it_has():
    assert fcurves.uses_slotted_actions() == (bpy.app.version >= (4, 4, 0))
    has_legacy_curves = "fcurves" in bpy.types.Action.bl_rna.properties
    assert has_legacy_curves == (bpy.app.version < (5, 0, 0))


def test_import_keys_the_objects_own_slot():
    obj = support.walktune_import(support.data_file("tiny_chain.bvh"), scale=0.1)
    slot, curves = _keys_of(obj)
    assert curves and {c.data_path for c in curves} >= {'pose.bones["root"].location'}
    assert [c.data_path for c in fcurves.action_fcurves(obj)] == [c.data_path for c in curves]
    if slot is not None:
        assert [s.identifier for s in obj.animation_data.action.slots] == [slot.identifier]
    # The keys evaluate: the root moves between the first and the last frame.
    root = obj.pose.bones["root"]
    frames = sorted({k.co[0] for c in curves for k in c.keyframe_points})
    bpy.context.scene.frame_set(int(frames[0]))
    first = root.matrix.translation.copy()
    bpy.context.scene.frame_set(int(frames[-1]))
    assert (root.matrix.translation - first).length > 1e-3, "the imported keys do not evaluate"


def test_bake_and_remove_switch_slots_and_leave_the_users_action_alone():
    obj = support.walktune_import(CMU_LIKE)
    mocap = obj.animation_data.action
    mocap_slot, mocap_curves = _keys_of(obj)
    mocap_ident = mocap_slot.identifier if mocap_slot is not None else None
    before = {(c.data_path, c.array_index): len(c.keyframe_points) for c in mocap_curves}
    rig = rig_skeleton.rig_clip(obj)
    report = walk_bake.bake_walk(obj, _walk(rig), rig)

    baked = obj.animation_data.action
    assert baked != mocap and baked.name == report.action_name
    slot, curves = _keys_of(obj)
    assert len(curves) > 0
    # The MoCap Action keeps its slot and every key.
    kept_slot = fcurves.find_slot(mocap, mocap_ident) if mocap_ident else None
    assert (kept_slot is None) == (mocap_ident is None)
    kept = {(c.data_path, c.array_index): len(c.keyframe_points) for c in fcurves.action_curves(mocap, kept_slot)}
    assert kept == before

    assert walk_bake.remove_walk(obj)
    assert obj.animation_data.action == mocap
    slot, _ = _keys_of(obj)
    assert (slot.identifier if slot is not None else None) == mocap_ident
