"""A file walktune cannot import reports one line and leaves the scene exactly as it was."""

import bpy
import pytest

import support


def _import_expecting_error(path, **options):
    with pytest.raises(RuntimeError) as info:
        bpy.ops.walktune.import_bvh(filepath=path, **options)
    # bpy.ops turns an ERROR report of a cancelled operator into RuntimeError("Error: <message>").
    message = str(info.value).strip()
    assert message.startswith("Error: ")
    return message[len("Error: "):]


def _populated_scene():
    bpy.ops.object.empty_add()
    support.walktune_import(support.data_file("tiny_chain.bvh"), scale=0.1)
    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = 24, 1.0
    scene.frame_start, scene.frame_end = 1, 99
    scene.frame_set(7)


def test_malformed_motion_reports_the_native_error_and_changes_nothing():
    _populated_scene()
    before = support.scene_state()
    path = support.data_file("malformed_motion.bvh")
    message = _import_expecting_error(path, scale=0.1)
    assert "\n" not in message
    assert "malformed_motion.bvh" in message
    # "file:line: message", the line being the bad motion line (the hierarchy has 49 lines + 3 header).
    assert ":" in message.split("malformed_motion.bvh", 1)[1]
    assert support.scene_state() == before


def test_missing_file_reports_and_changes_nothing(tmp_path):
    _populated_scene()
    before = support.scene_state()
    message = _import_expecting_error(str(tmp_path / "absent.bvh"), scale=0.1)
    assert "absent.bvh" in message and "\n" not in message
    assert support.scene_state() == before


def test_not_a_bvh_file_reports_and_changes_nothing(tmp_path):
    _populated_scene()
    path = tmp_path / "notes.bvh"
    path.write_text("this is not motion capture\n")
    before = support.scene_state()
    message = _import_expecting_error(str(path), scale=0.1)
    assert "notes.bvh" in message
    assert support.scene_state() == before


def test_negative_scale_is_refused():
    from walktune.blender.import_bvh import ImportFailed, import_bvh_file

    before = support.scene_state()
    with pytest.raises(ImportFailed, match="scale"):
        import_bvh_file(bpy.context, support.data_file("tiny_chain.bvh"), scale=-1.0)
    assert support.scene_state() == before


def test_failure_while_building_removes_what_was_created(monkeypatch):
    from walktune.blender import motion_keys

    _populated_scene()
    before = support.scene_state()

    def broken(*args, **kwargs):
        raise RuntimeError("simulated failure after the armature exists")

    monkeypatch.setattr(motion_keys, "write_motion", broken)
    message = _import_expecting_error(support.data_file("tiny_chain.bvh"), scale=0.1)
    assert "simulated failure" in message
    assert support.scene_state() == before
