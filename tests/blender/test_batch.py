"""The headless entry point, run as its own Blender process like a pipeline would."""


import bpy
import pytest

import support
from walktune.blender import clip_info


def _batch(*args, blend=None, timeout=300):
    return support.batch(*args, blend=blend, timeout=timeout)


def _one_error_line(result):
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    ours = [line for line in lines if line.startswith("walktune batch")]
    assert len(ours) == 1, result.stderr
    return ours[0]


def test_import_prints_steps_and_saves(tmp_path):
    clip = support.shared_clip("cmu_07_01_walk.bvh")
    out = tmp_path / "walk.blend"
    result = _batch("import", clip, "--save", str(out))
    assert result.returncode == 0, result.stdout + result.stderr
    assert "walktune import: reading" in result.stdout
    assert "steps:" in result.stdout and "cycles:" in result.stdout
    step_rows = [line.split() for line in result.stdout.split("steps:", 1)[1].split("cycles:", 1)[0].splitlines()]
    step_rows = [row for row in step_rows if row and row[0].isdigit()]
    assert len(step_rows) >= 2
    assert {row[1] for row in step_rows} <= {"L", "R"}
    assert out.is_file()
    bpy.ops.wm.open_mainfile(filepath=str(out))
    info = clip_info.load(bpy.data.objects["cmu_07_01_walk"])
    assert info is not None and len(info["gait"]["steps"]) == len(step_rows)


def test_import_json_is_the_last_stdout_line():
    import json

    result = _batch("import", support.data_file("tiny_chain.bvh"), "--scale", "0.1", "--json")
    assert result.returncode == 0, result.stdout + result.stderr
    last = [line for line in result.stdout.splitlines() if line.strip()][-1]
    info = json.loads(last)
    assert info["format"] == clip_info.FORMAT and info["joint_count"] == 7
    assert info["gait"] is None and info["gait_error"]


def test_import_into_a_given_scene_file(tmp_path):
    bpy.ops.object.empty_add()
    bpy.context.active_object.name = "existing"
    scene_file = str(tmp_path / "scene.blend")
    bpy.ops.wm.save_as_mainfile(filepath=scene_file)
    out = str(tmp_path / "out.blend")
    result = _batch("import", support.data_file("tiny_chain.bvh"), "--scale", "0.1", "--save", out, blend=scene_file)
    assert result.returncode == 0, result.stdout + result.stderr
    bpy.ops.wm.open_mainfile(filepath=out)
    assert "existing" in bpy.data.objects and "tiny_chain" in bpy.data.objects


@pytest.mark.parametrize("args", [
    ("import",),
    ("import", "no/such/clip.bvh"),
    ("import", "CLIP", "--scale", "metres"),
    ("import", "CLIP", "--scale", "-1"),
    ("import", "CLIP", "--save", "out.txt"),
    ("import", "CLIP", "--bogus"),
    ("unknown-command",),
])
def test_bad_arguments_exit_2_with_one_line(args):
    args = [support.data_file("tiny_chain.bvh") if a == "CLIP" else a for a in args]
    result = _batch(*args, timeout=120)
    assert result.returncode == 2, result.stdout + result.stderr
    line = _one_error_line(result)
    assert "see --help" in line or "is not a file" in line or "must" in line


def test_malformed_clip_exits_1_with_the_error():
    result = _batch("import", support.data_file("malformed_motion.bvh"), "--scale", "0.1", timeout=120)
    assert result.returncode == 1, result.stdout + result.stderr
    errors = [line for line in result.stderr.splitlines() if line.startswith("walktune import:")]
    assert len(errors) == 1 and "malformed_motion.bvh" in errors[0]


def test_help_lists_the_import_command():
    result = _batch("--help", timeout=120)
    assert result.returncode == 0
    assert "import" in result.stdout
    result = _batch("import", "--help", timeout=120)
    assert result.returncode == 0 and "--scale" in result.stdout and "--save" in result.stdout


def test_a_scene_the_module_cannot_open_exits_2_with_one_line(tmp_path, capsys):
    # `python -m walktune.batch SCENE.blend ...` opens the scene itself (the Blender program opens it
    # before the script runs); what it cannot open is an argument error.
    from walktune.blender import batch_commands

    assert batch_commands.open_scene(str(tmp_path / "missing.blend")) == 2
    not_blend = tmp_path / "text.blend"
    not_blend.write_text("not a blend file")
    assert batch_commands.open_scene(str(not_blend)) == 2
    lines = [line for line in capsys.readouterr().err.splitlines() if line.startswith("walktune batch")]
    assert len(lines) == 2 and "missing.blend" in lines[0] and "is not a file" in lines[0]
    assert "cannot open scene" in lines[1] and "text.blend" in lines[1]
