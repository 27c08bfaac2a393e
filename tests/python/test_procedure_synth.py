"""`walktune synth` and _native.synthesize: a generated walk written as BVH on a clip's skeleton."""

import json
import os

import pytest

from conftest import REPO_ROOT, TEST_DATA_DIR, run_cli, shared_clip_path

SKELETONS = os.path.join(TEST_DATA_DIR, "bvh", "skeletons")
CMU_LIKE_REL = "tests/data/bvh/skeletons/cmu_like.bvh"


def _steps(native, path):
    clip = native.import_clip(native.read_bvh(str(path)))
    return clip, native.analyze_gait(clip, first_frame=0)["steps"]


def test_synth_demo_command_on_the_fixture_skeleton(native, tmp_path):
    out = tmp_path / "out.bvh"
    result = run_cli("synth", "--skeleton", CMU_LIKE_REL, "--cycles", "3", "-o", str(out))
    assert result.returncode == 0, result.stderr
    assert "wrote" in result.stdout
    raw = native.read_bvh(str(out))
    source = native.read_bvh(os.path.join(REPO_ROOT, CMU_LIKE_REL))
    assert raw.joint_names == source.joint_names and raw.channels == source.channels
    assert raw.frame_count == 3 * round(1.1 * source.fps)
    clip, steps = _steps(native, out)
    leg = native.leg_length(clip)
    assert len(steps) >= 3
    for step in steps:
        assert step["step_length_m"] == pytest.approx(0.8 * leg, abs=0.01)
        assert step["step_height_m"] == pytest.approx(0.12 * leg, abs=0.01)


@pytest.mark.parametrize("skeleton", ["mixamo_like.bvh", "rigify_metarig.bvh"])
def test_synth_sets_step_length_and_height_in_metres(native, tmp_path, skeleton):
    out = tmp_path / "walk.bvh"
    result = run_cli("synth", "--skeleton", os.path.join(SKELETONS, skeleton), "--cycles", "3", "--fps", "60",
                     "--frames-per-cycle", "70", "--set", "step_length_m=0.9", "--set", "step_height_m=0.2",
                     "-o", str(out))
    assert result.returncode == 0, result.stderr
    clip, steps = _steps(native, out)
    assert clip.frame_count == 210 and clip.fps == pytest.approx(60.0)
    assert len(steps) >= 3
    for step in steps:
        assert step["step_length_m"] == pytest.approx(0.9, abs=0.01)
        assert step["step_height_m"] == pytest.approx(0.2, abs=0.01)


def test_synth_reads_a_params_file(native, tmp_path):
    from walktune.io import params_file

    values = native.default_params()
    names = [row["name"] for row in native.param_table()]
    values[names.index("step_length")] = 0.5
    path = tmp_path / "p.json"
    params_file.write_params(path, params_file.make_params_document(values, 0.9))
    out = tmp_path / "walk.bvh"
    result = run_cli("synth", "--params", str(path), "--skeleton", CMU_LIKE_REL, "--cycles", "3",
                     "--set", "arm_swing=30", "-o", str(out))
    assert result.returncode == 0, result.stderr
    clip, steps = _steps(native, out)
    for step in steps:
        assert step["step_length_m"] == pytest.approx(0.5 * native.leg_length(clip), abs=0.01)


@pytest.mark.parametrize("args, words", [
    (["--set", "no_such=1"], "unknown parameter 'no_such'"),
    (["--set", "step_length"], "not NAME=VALUE"),
    (["--set", "step_length=long"], "not a number"),
    (["--set", "step_length=9"], "outside the bounds"),
    (["--set", "step_length_m=5"], "m on this skeleton"),
    (["--cycles", "0"], "--cycles"),
    (["--frames-per-cycle", "2"], "--frames-per-cycle"),
    (["--fps", "-3"], "--fps"),
])
def test_synth_rejects_bad_options_with_one_line(tmp_path, args, words):
    result = run_cli("synth", "--skeleton", CMU_LIKE_REL, "-o", str(tmp_path / "x.bvh"), *args)
    assert result.returncode == 2
    assert words in result.stderr, result.stderr
    assert result.stderr.startswith("walktune synth: error:") and result.stderr.count("\n") == 1
    assert not os.path.exists(tmp_path / "x.bvh")


def test_synth_reports_a_bad_params_file(native, tmp_path):
    path = tmp_path / "p.json"
    path.write_text(json.dumps({"format": "walktune.params", "version": 7}))
    result = run_cli("synth", "--params", str(path), "--skeleton", CMU_LIKE_REL, "-o", str(tmp_path / "x.bvh"))
    assert result.returncode == 2
    assert "p.json" in result.stderr and "version" in result.stderr


def test_synthesize_binding_validates_input(native):
    clip = native.import_clip(native.read_bvh(os.path.join(SKELETONS, "cmu_like.bvh")))
    values = native.default_params()
    walk = native.synthesize(clip, values, 2, 24, 30.0)
    assert walk.frame_count == 48 and walk.joint_names == clip.joint_names
    assert walk.raw is not None and walk.raw.frame_count == 48
    positions = walk.model_positions()
    assert positions.shape == (48, len(clip.joint_names), 3)
    values[0] = 100.0
    with pytest.raises(native.Error, match="step_length"):
        native.synthesize(clip, values, 1, 24, 30.0)
    with pytest.raises(native.Error, match="194"):
        native.synthesize(clip, values[:5], 1, 24, 30.0)
    with pytest.raises(native.Error, match="frames per cycle"):
        native.synthesize(clip, native.default_params(), 1, 2, 30.0)
    with pytest.raises(TypeError):
        native.synthesize("clip", native.default_params(), 1, 24, 30.0)


def test_synth_on_a_shared_clip_skeleton(native, tmp_path):
    clip_path = shared_clip_path("cmu_07_01_walk.bvh")
    out = tmp_path / "walk.bvh"
    result = run_cli("synth", "--skeleton", clip_path, "--cycles", "3", "-o", str(out))
    assert result.returncode == 0, result.stderr
    clip, steps = _steps(native, out)
    assert clip.fps == pytest.approx(120.0, rel=1e-3)
    for step in steps:
        assert step["step_length_m"] == pytest.approx(0.8 * native.leg_length(clip), abs=0.01)
