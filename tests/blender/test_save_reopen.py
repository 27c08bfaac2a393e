"""The gait analysis stored on the armature survives saving and reopening the file."""

import bpy

import support
from walktune.blender import clip_info, panels


def test_saved_file_keeps_the_clip_info(tmp_path):
    path = support.data_file("tiny_chain.bvh")
    obj = support.walktune_import(path, scale=0.1)
    stored = clip_info.load(obj)
    name = obj.name
    out = str(tmp_path / "scene.blend")
    bpy.ops.wm.save_as_mainfile(filepath=out)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    assert name not in bpy.data.objects
    bpy.ops.wm.open_mainfile(filepath=out)
    reopened = bpy.data.objects[name]
    assert clip_info.load(reopened) == stored
    assert reopened.animation_data.action is not None


def test_saved_file_keeps_a_real_gait_analysis(tmp_path):
    obj = support.walktune_import(support.shared_clip("cmu_07_01_walk.bvh"), scale=0.0)
    stored = clip_info.load(obj)
    name = obj.name
    assert stored["gait"] is not None
    out = str(tmp_path / "walk.blend")
    bpy.ops.wm.save_as_mainfile(filepath=out)
    bpy.ops.wm.open_mainfile(filepath=out)
    assert clip_info.load(bpy.data.objects[name]) == stored


def test_panel_reads_the_stored_info():
    obj = support.walktune_import(support.data_file("tiny_chain.bvh"), scale=0.1)
    assert panels._info(obj) == clip_info.load(obj)
    assert panels.WALKTUNE_PT_mocap.bl_category == "Walk"
    assert panels.WALKTUNE_PT_mocap.bl_label == "MoCap"
    assert hasattr(bpy.types, "WALKTUNE_PT_mocap")
    assert bpy.context.scene.walktune_mocap_panel.max_rows >= 1
