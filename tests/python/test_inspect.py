"""`python3 -m walktune inspect` on a real CMU walk, plain and --json; the subject's height in its
standing pose, the same whatever layout the clip is stored in."""

import json
import os
import sys

import numpy as np
import pytest

from conftest import CMU_LIKE_SKELETON, REPO_ROOT, TEST_DATA_DIR, run_cli, shared_clip_path

sys.path.insert(0, os.path.join(REPO_ROOT, "tests", "support"))
import bvh_layouts  # noqa: E402

CMU = (0.056444, "-Z", "Y")
FOLDED_FIXTURE = os.path.join(TEST_DATA_DIR, "bvh", "layouts", "walk_cm_z_up_folded.bvh")
FOLDED_OPTIONS = (0.01, "Y", "Z")
# Re-expressions of one clip turn its joint frames in floating point and write them as text.
SAME_HEIGHT_M = 0.003


@pytest.fixture(scope="module")
def clip_path():
    return shared_clip_path("cmu_02_01_walk.bvh")


@pytest.fixture(scope="module")
def report(clip_path):
    result = run_cli("inspect", clip_path, "--json")
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    return json.loads(result.stdout)


def test_json_report_keys(report):
    assert set(report) >= {"source", "joints", "frames", "fps", "unit_scale", "unit_detected", "height_m",
                           "roles", "steps", "cycles", "direction", "speed_mps", "leg_length_m",
                           "first_frame"}


def test_json_report_matches_the_core(native, report, clip_path):
    raw = native.read_bvh(clip_path)
    clip = native.import_clip(raw)
    gait = native.analyze_gait(clip)
    assert report["joints"]["count"] == 31 == len(report["joints"]["names"])
    assert report["joints"]["names"] == raw.joint_names
    assert report["frames"] == raw.frame_count
    assert report["fps"] == pytest.approx(raw.fps, rel=1e-9)
    assert report["unit_scale"] == pytest.approx(0.056444, rel=1e-6) and report["unit_detected"] is True
    assert 1.4 < report["height_m"] < 2.1
    assert report["roles"]["complete"] is True and report["roles"]["missing"] == []
    assert report["roles"]["left"]["knee"] in raw.joint_names
    assert report["first_frame"] == gait["first_frame"]
    assert len(report["steps"]) == len(gait["steps"]) > 0
    for mine, core in zip(report["steps"], gait["steps"]):
        assert mine["foot"] == core["foot"] and mine["contact_frame"] == core["contact_frame"]
        assert mine["step_length_m"] == pytest.approx(core["step_length_m"], rel=1e-8)
        assert mine["step_height_m"] == pytest.approx(core["step_height_m"], rel=1e-8, abs=1e-12)
    assert [(c["start_frame"], c["end_frame"]) for c in report["cycles"]] == \
        [(c["start_frame"], c["end_frame"]) for c in gait["cycles"]]
    assert report["speed_mps"] == pytest.approx(gait["speed_mps"], rel=1e-8)
    assert report["direction"] == pytest.approx(gait["direction"], abs=1e-9)


def test_json_is_stable(report, clip_path):
    again = run_cli("inspect", clip_path, "--json")
    assert json.loads(again.stdout) == report


def test_plain_output(report, clip_path):
    result = run_cli("inspect", clip_path)
    assert result.returncode == 0, result.stderr
    out = result.stdout
    for label in ("joints", "frames", "unit scale", "height", "direction", "speed", "roles (preset",
                  "steps (", "gait cycles (", "step_length_m", "start_frame"):
        assert label in out, label
    assert "%d" % report["joints"]["count"] in out
    assert "detected" in out
    # One table row per step, aligned: every row of the steps table has the same width.
    lines = out.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("steps ("))
    table = lines[start + 1:start + 3 + len(report["steps"])]
    assert table[0].split() == ["foot", "contact_frame", "step_length_m", "step_height_m", "rise_m"]
    assert set(table[1].replace(" ", "")) == {"-"}
    assert len({len(row) for row in table[2:]}) == 1


def test_explicit_preset(native, clip_path, report):
    preset = report["roles"]["preset"]
    result = run_cli("inspect", clip_path, "--json", "--preset", preset)
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout)["roles"] == report["roles"]


def test_a_non_cmu_layout_is_detected_from_its_bones_and_motion():
    # Centimetres, Z up, folded rest (tests/data/bvh/layouts/README.md): nothing of it is in the rest pose.
    path = FOLDED_FIXTURE
    result = run_cli("inspect", path, "--json")
    assert result.returncode == 0, result.stderr
    r = json.loads(result.stdout)
    assert (r["unit_scale"], r["units"]["rule"], r["axis_up"], r["axis_forward"]) == (0.01, "leg", "Z", "Y")
    assert r["up"]["rule"] == "motion" and r["up"]["agreement"] > 0.99 and r["warnings"] == []
    # The skeleton the walk was made on has 0.889 m legs; the walk's steps are 0.71 m.
    assert r["units"]["leg_length_m"] == pytest.approx(0.889, abs=0.001)
    assert len(r["steps"]) == 4
    assert all(s["step_length_m"] == pytest.approx(0.711, abs=0.002) for s in r["steps"])
    # An explicit choice wins over the detection, and is reported as given.
    given = json.loads(run_cli("inspect", path, "--json", "--axis-up", "Z", "--unit-scale", "cm").stdout)
    assert (given["units"]["rule"], given["up"]["rule"]) == ("given", "given")
    assert [s["contact_frame"] for s in given["steps"]] == [s["contact_frame"] for s in r["steps"]]


def _height(path, options):
    scale, forward, up = options
    result = run_cli("inspect", path, "--json", "--unit-scale", repr(scale), "--axis-forward", forward,
                     "--axis-up", up)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)["height_m"]


def _rest_height(native, path, options):
    """Top to bottom of the file's zero-rotation pose, joints and end sites (what the height is not)."""
    from walktune.rotations import rest_world

    clip = native.import_clip(native.read_bvh(path), *options)
    heads, rots = rest_world(clip.parents, clip.rest_translations, clip.rest_rotations)
    ends = heads + np.einsum("jab,jb->ja", rots, np.asarray(clip.end_sites))
    z = np.concatenate([heads, ends[np.asarray(clip.has_end_site, dtype=bool)]])[:, 2]
    return float(z.max() - z.min())


def _layout_heights(native, source, options, folder, layouts=bvh_layouts.LAYOUTS):
    """layout -> standing height of `source` re-expressed in it, and of a copy in the file's own
    channels with a folded rest and ten times the lengths ("folded")."""
    heights = {}
    for layout in layouts:
        path = str(folder / ("%s.bvh" % layout))
        bvh_layouts.reexpress(source, layout, path, *options)
        heights[layout] = _height(path, bvh_layouts.import_options(layout))
    folded = str(folder / "folded.bvh")
    native.write_bvh(bvh_layouts.folded(bvh_layouts.scaled(native.read_bvh(source), 10.0)), folded)
    heights["folded"] = _height(folded, _tenth(options))
    return heights


def _tenth(options):
    return (options[0] / 10.0,) + tuple(options[1:])


def test_the_cmu_like_skeleton_stands_as_tall_in_every_layout(native, tmp_path):
    # Its rest pose is a T-pose, the figure standing: there the standing height is the rest pose's.
    height = _height(CMU_LIKE_SKELETON, CMU)
    assert 1.5 < height < 1.9
    assert height == pytest.approx(_rest_height(native, CMU_LIKE_SKELETON, CMU), abs=SAME_HEIGHT_M)
    heights = _layout_heights(native, CMU_LIKE_SKELETON, CMU, tmp_path)
    for layout, h in heights.items():
        assert abs(h - height) < SAME_HEIGHT_M, (layout, h, height)
    # The folded copy's rest pose lies flat: its height would say nothing of the figure.
    folded_rest = _rest_height(native, str(tmp_path / "folded.bvh"), _tenth(CMU))
    assert folded_rest < 0.5 * height


def test_a_folded_rest_walk_stands_as_tall_as_the_skeleton_it_was_made_on(native, tmp_path):
    height = _height(FOLDED_FIXTURE, FOLDED_OPTIONS)
    assert _rest_height(native, FOLDED_FIXTURE, FOLDED_OPTIONS) < 0.5 * height
    # The walk was generated on cmu_like.bvh (tests/data/bvh/layouts/README.md); its standing pose is
    # computed from the walk's own frames, the skeleton's from its T-pose.
    assert abs(height - _height(CMU_LIKE_SKELETON, CMU)) < SAME_HEIGHT_M
    # The layouts that place bones by the roles' directions read the lateral axis off the rest pose,
    # which a folded rest does not have: the studio and game-engine layouts re-express it.
    heights = _layout_heights(native, FOLDED_FIXTURE, FOLDED_OPTIONS, tmp_path, layouts=("studio", "zup"))
    with pytest.raises(ValueError, match="hips are not side by side in the rest pose"):
        bvh_layouts.reexpress(FOLDED_FIXTURE, "mixamo", str(tmp_path / "mixamo.bvh"), *FOLDED_OPTIONS)
    for layout, h in heights.items():
        assert abs(h - height) < SAME_HEIGHT_M, (layout, h, height)
    text = run_cli("inspect", FOLDED_FIXTURE)
    assert text.returncode == 0, text.stderr
    (line,) = [line for line in text.stdout.splitlines() if line.startswith("height ")]
    assert line.split() == ["height", "%.3f" % height, "m", "(standing", "pose)"]


def test_a_cmu_clip_stands_as_tall_in_every_layout(native, clip_path, report, tmp_path):
    heights = _layout_heights(native, clip_path, CMU, tmp_path)
    for layout, h in heights.items():
        assert abs(h - report["height_m"]) < SAME_HEIGHT_M, (layout, h, report["height_m"])


def test_standing_positions_put_the_folded_figure_on_its_feet(native):
    clip = native.import_clip(native.read_bvh(FOLDED_FIXTURE), *FOLDED_OPTIONS)
    joints, ends = native.standing_positions(clip)
    assert joints.shape == ends.shape == (clip.joint_count, 3)
    has_end = np.asarray(clip.has_end_site, dtype=bool)
    assert np.array_equal(ends[~has_end], joints[~has_end])
    roles = native.map_roles(clip.joint_names, clip.parents)
    for side in ("left", "right"):
        hip, knee, ankle = (joints[roles[side][r]] for r in ("hip", "knee", "ankle"))
        # Thigh and shin hang straight down (the leg's rule in docs/foundation.md).
        for top, bottom in ((hip, knee), (knee, ankle)):
            bone = bottom - top
            assert bone[2] < 0 and np.linalg.norm(bone[:2]) < 1e-6 * np.linalg.norm(bone), side
    assert joints[roles["head"], 2] > joints[roles["pelvis"], 2] > joints[roles["left"]["ankle"], 2]
    with pytest.raises(TypeError, match="standing_positions: clip must be a walktune._native.Clip"):
        native.standing_positions(native.read_bvh(FOLDED_FIXTURE))
