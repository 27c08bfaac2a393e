"""The same walk stored in other studios' BVH layouts gives the same results (issue 12's acceptance).

Each clip is re-expressed by tests/support/bvh_layouts.py: every joint frame turned (bones along +X
in a folded rest, a T-pose, an A-pose), a static placeholder root, 6 channels everywhere, other names,
centimetres or metres, Z up. World motion is the same; so must be what walktune makes of it: the gait
analysis, the tuned fit, the synthesised walk and the walk along a path, written back in the layout
of the file it was given.

Clips: a walk the procedure generates on the project's fixture skeleton (always available) and CMU
clips from ../shared/mocap/ (skipped when absent). Units are given with --unit-scale: unit detection
is checked elsewhere.
"""

import json
import os
import sys

import numpy as np
import pytest

from conftest import REPO_ROOT, TEST_DATA_DIR, run_cli, shared_clip_path

sys.path.insert(0, os.path.join(REPO_ROOT, "tests", "support"))
import bvh_layouts  # noqa: E402

CMU = (0.056444, "-Z", "Y")
FIXTURE_SKELETON = os.path.join(TEST_DATA_DIR, "bvh", "skeletons", "cmu_like.bvh")
# Layouts whose joint names keep the source's roles one to one (the Mixamo names fold CMU's two neck
# joints into one, so a walk on them is a walk on another role map: checked for FK and gait only).
SAME_ROLES = ("studio", "zup", "apose")
TOLERANCE_M = 1e-3


def _options(options):
    scale, forward, up = options
    return ["--unit-scale", repr(scale), "--axis-forward", forward, "--axis-up", up]


def _ok(result):
    assert result.returncode == 0, result.stderr
    return result


@pytest.fixture(scope="module")
def fixture_walk(tmp_path_factory):
    """A walk generated on the fixture skeleton (CMU units): a clip without ../shared."""
    path = str(tmp_path_factory.mktemp("fixture") / "fixture_walk.bvh")
    _ok(run_cli("synth", "--skeleton", FIXTURE_SKELETON, "--cycles", "4", "--set", "step_length_m=0.7",
                "-o", path))
    return path


@pytest.fixture(scope="module", params=["fixture", "cmu_07_01_walk.bvh"])
def source(request, fixture_walk):
    if request.param == "fixture":
        return fixture_walk
    return shared_clip_path(request.param)


@pytest.fixture(scope="module")
def layouts(source, tmp_path_factory):
    """layout -> path of the source re-expressed in it."""
    folder = tmp_path_factory.mktemp("layouts")
    out = {}
    for layout in bvh_layouts.LAYOUTS:
        path = str(folder / ("%s.bvh" % layout))
        bvh_layouts.reexpress(source, layout, path, *CMU)
        out[layout] = path
    return out


def _inspect(path, options):
    return json.loads(_ok(run_cli("inspect", path, "--json", *_options(options))).stdout)


def _positions(native, path, options):
    return native.import_clip(native.read_bvh(path), *options).model_positions()


def _common(original, layout):
    """World positions of the layout file on the original's joints (a placeholder root dropped)."""
    return layout[:, layout.shape[1] - original.shape[1]:]


@pytest.mark.parametrize("layout", bvh_layouts.LAYOUTS)
def test_the_converter_keeps_the_world_motion(native, source, layouts, layout):
    assert bvh_layouts.max_position_difference(source, CMU, layouts[layout], layout) < 1e-6
    raw = native.read_bvh(layouts[layout])
    if layout == "studio":
        assert raw.joint_names[0] == "joint_Root" and raw.joint_names[1] == "Hips"
        assert all(ch == ["Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation"]
                   for ch in raw.channels)
        # Folded: with every rotation zero the figure is not standing (all first bones along +X).
        assert "UpperLeg_L" in raw.joint_names and "LowerArm_R" in raw.joint_names


@pytest.mark.parametrize("layout", bvh_layouts.LAYOUTS)
def test_inspect_finds_the_same_steps_and_cycles(source, layouts, layout):
    a = _inspect(source, CMU)
    b = _inspect(layouts[layout], bvh_layouts.import_options(layout))
    assert a["gait_error"] is None and b["gait_error"] is None, (a["gait_error"], b["gait_error"])
    assert [(s["foot"], s["contact_frame"]) for s in a["steps"]] == \
        [(s["foot"], s["contact_frame"]) for s in b["steps"]]
    assert a["cycles"] == b["cycles"] and len(a["cycles"]) >= 1
    for sa, sb in zip(a["steps"], b["steps"]):
        for key in ("step_length_m", "step_height_m", "rise_m"):
            assert abs(sa[key] - sb[key]) < TOLERANCE_M, (key, sa, sb)
    assert abs(a["leg_length_m"] - b["leg_length_m"]) < TOLERANCE_M


def _check_layout_kept(native, layout_path, out_path):
    """The walk written on a layout file has that file's joints, channels and offsets, and its position
    channels still restate the offsets."""
    given, written = native.read_bvh(layout_path), native.read_bvh(out_path)
    assert written.joint_names == given.joint_names and written.parents == given.parents
    assert written.channels == given.channels
    np.testing.assert_allclose(written.offsets, given.offsets, atol=1e-6)
    values = written.values
    for j, channels in enumerate(written.channels):
        if j == 0 or written.parents[j] < 0 or "Xposition" not in channels:
            continue
        if given.joint_names[0] == "joint_Root" and j == 1:
            continue  # Hips carries the travel below the placeholder.
        first = written.first_channels[j]
        for axis, name in enumerate(("Xposition", "Yposition", "Zposition")):
            column = first + channels.index(name)
            assert np.abs(values[:, column] - written.offsets[j][axis]).max() < 1e-6, (given.joint_names[j], name)
    if given.joint_names[0] == "joint_Root":
        assert np.abs(values[:, :6]).max() < 1e-6  # The placeholder root stays where it was.


@pytest.mark.parametrize("layout", SAME_ROLES)
def test_synth_makes_the_same_walk_in_the_file_layout(native, source, layouts, layout, tmp_path):
    walk = ["--cycles", "2", "--set", "step_length_m=0.75", "--set", "step_height_m=0.1"]
    a, b = str(tmp_path / "a.bvh"), str(tmp_path / "b.bvh")
    _ok(run_cli("synth", "--skeleton", source, *walk, "-o", a, *_options(CMU)))
    _ok(run_cli("synth", "--skeleton", layouts[layout], *walk, "-o", b,
                *_options(bvh_layouts.import_options(layout))))
    pa, pb = _positions(native, a, CMU), _positions(native, b, bvh_layouts.import_options(layout))
    assert pa.shape[0] == pb.shape[0]
    assert np.abs(pa - _common(pa, pb)).max() < TOLERANCE_M
    _check_layout_kept(native, layouts[layout], b)


@pytest.mark.parametrize("layout", SAME_ROLES)
def test_walk_along_a_path_is_the_same_in_the_file_layout(native, source, layouts, layout, tmp_path):
    path = tmp_path / "PATH.json"
    path.write_text(json.dumps({"points": [[0, 0, 0], [0, 3, 0], [1.5, 5, 0]],
                                "segments": [{"start_m": 0.0, "step_length_m": 0.7, "step_height_m": 0.08,
                                              "rise_m": 0.0},
                                             {"start_m": 3.0, "step_length_m": 0.6, "step_height_m": 0.12,
                                              "rise_m": 0.1}]}))
    a, b = str(tmp_path / "a.bvh"), str(tmp_path / "b.bvh")
    _ok(run_cli("walk", "--path", str(path), "--skeleton", source, "-o", a, *_options(CMU)))
    _ok(run_cli("walk", "--path", str(path), "--skeleton", layouts[layout], "-o", b,
                *_options(bvh_layouts.import_options(layout))))
    pa, pb = _positions(native, a, CMU), _positions(native, b, bvh_layouts.import_options(layout))
    assert pa.shape[0] == pb.shape[0]
    assert np.abs(pa - _common(pa, pb)).max() < TOLERANCE_M
    _check_layout_kept(native, layouts[layout], b)


@pytest.mark.parametrize("layout", ["studio"])
def test_tune_fits_as_well_in_the_file_layout(source, layouts, layout, tmp_path):
    tune = ["--seed", "3", "--threads", "1", "--budget", "4000", "--json", "--quiet"]
    a = json.loads(_ok(run_cli("tune", source, "-o", str(tmp_path / "a.json"), *tune, *_options(CMU),
                               timeout=600)).stdout)
    b = json.loads(_ok(run_cli("tune", layouts[layout], "-o", str(tmp_path / "b.json"), *tune,
                               *_options(bvh_layouts.import_options(layout)), timeout=600)).stdout)
    ca, cb = a["cycles"][0], b["cycles"][0]
    assert ca["cycle"] == cb["cycle"]
    assert abs(ca["mpjpe_m"] - cb["mpjpe_m"]) < TOLERANCE_M, (ca["mpjpe_m"], cb["mpjpe_m"])


def test_a_mixamo_layout_walks_standing(native, source, layouts, tmp_path):
    out = str(tmp_path / "m.bvh")
    _ok(run_cli("synth", "--skeleton", layouts["mixamo"], "--cycles", "1", "-o", out,
                *_options(bvh_layouts.import_options("mixamo"))))
    _check_layout_kept(native, layouts["mixamo"], out)
    clip = native.import_clip(native.read_bvh(out), *bvh_layouts.import_options("mixamo"))
    roles = native.map_roles(clip.joint_names, clip.parents)
    p = clip.model_positions()
    head, ankle = p[:, roles["head"], 2], p[:, roles["left"]["ankle"], 2]
    assert (head - ankle).min() > 1.0  # Upright through the whole walk.
