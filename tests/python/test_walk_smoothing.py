"""The path walk's smoothing (walktune.path_walk.walk(smoothing_s=...), `walktune walk --smoothing`): the
body and the swings are smoothed over time, the planted feet are not moved, and the value is validated.
Runs on the shipped fixture skeleton and the shipped default library."""

import json
import os

import numpy as np
import pytest

from conftest import TEST_DATA_DIR, foot_tracks, run_cli

CMU_LIKE = os.path.join(TEST_DATA_DIR, "bvh", "skeletons", "cmu_like.bvh")
STRAIGHT = [[0.0, 0.0, 0.0], [0.0, 6.0, 0.0]]
CORNER = [[0.0, 0.0, 0.0], [0.0, 3.0, 0.0], [-3.0, 3.0, 0.0]]
SEGMENT = [{"start_m": 0.0, "step_length_m": 0.66, "step_height_m": 0.11}]
BODY = ("pelvis", "head")
LIMBS = ("shoulder", "elbow", "wrist")


@pytest.fixture(scope="module")
def clip(native):
    return native.import_clip(native.read_bvh(CMU_LIKE))


@pytest.fixture(scope="module")
def roles(native, clip):
    return native.map_roles(list(clip.joint_names), list(clip.parents))


def _body_joints(roles):
    return [roles[r] for r in BODY] + [roles[side][part] for side in ("left", "right") for part in LIMBS]


def test_a_steady_walk_has_no_velocity_jump_in_its_body_once_smoothed(clip, roles):
    from walktune import path_walk, walk_checks

    # At 120 fps a velocity jump is a real kink: what a smooth curve changes in a frame is a quarter of
    # its 30 fps change. The middle of a mid-stride walk: no start, stop or segment boundary in it.
    body = _body_joints(roles)
    jumps = {}
    for smoothing in (0.0, None):
        result = path_walk.walk(clip, STRAIGHT, SEGMENT, fps=120.0, start="mid-stride", end="mid-stride",
                                smoothing_s=smoothing)
        positions = result["clip"].model_positions()
        jumps[smoothing] = walk_checks.velocity_jumps(positions, 120.0)[60:-60][:, body].max()
    assert jumps[None] < 0.02, jumps
    # Unsmoothed, the body bends where the steps join (the progress between contacts is piecewise).
    assert jumps[0.0] > 5 * jumps[None], jumps


STONES = [[0.0, 0.0, 0.0], [0.0, 7.84, 0.0]]
STONE_SEGMENTS = [{"start_m": 0.0, "step_length_m": 0.68, "step_height_m": 0.13},
                  {"start_m": 2.72, "step_length_m": 0.8, "step_height_m": 0.15},
                  {"start_m": 5.12, "step_length_m": 0.68, "step_height_m": 0.13}]


# Out 3 m, round a 0.6 m-wide turn, back: a corner tighter than its walking distance (turning steps).
U_TURN = ([[0.0, 0.0, 0.0]] + [[-0.3 + 0.3 * np.cos(a), 3.0 + 0.3 * np.sin(a), 0.0] for a in np.linspace(0, np.pi, 9)]
          + [[-0.6, 0.0, 0.0]])
WALKS = {"one segment": (STRAIGHT, SEGMENT), "segment changes": (STONES, STONE_SEGMENTS), "u-turn": (U_TURN, SEGMENT)}


@pytest.mark.parametrize("walk", sorted(WALKS))
def test_the_legs_move_without_velocity_jumps_from_standing_to_standing(clip, roles, walk):
    from walktune import path_walk, walk_checks

    # At 240 fps what a smooth curve changes in a frame is an eighth of its 30 fps change, so what is
    # left is a real kink: every joint, the whole walk (start, segment changes, stop). The feet used to
    # bend their speed 0.7-1.3 m/s in the air: where the stance roll's onset met a pitch crossing zero,
    # where the swing's smooth floor closed near landing, where the smoothing kernel began to narrow; and
    # through the U-turn 3.5 m/s, where the swing's route turned tighter than its walking distance.
    points, segments = WALKS[walk]
    result = path_walk.walk(clip, points, segments, fps=240.0)
    positions = result["clip"].model_positions()
    legs = [roles[side][part] for side in ("left", "right") for part in ("hip", "knee", "ankle", "toe")]
    jumps = walk_checks.velocity_jumps(positions, 240.0)[:, legs]
    assert jumps.max() < 0.5, "largest jump %.2f m/s at frame %d" % (jumps.max(), np.argmax(jumps.max(axis=1)))


def test_smoothing_lowers_the_bodys_peak_accelerations_and_keeps_the_feet_planted(native, clip, roles):
    from walktune import path_walk, walk_checks

    results = {s: path_walk.walk(clip, CORNER, SEGMENT, smoothing_s=s) for s in (0.0, None, 0.1)}
    peaks = {}
    for smoothing, result in results.items():
        assert result["smoothing_s"] == (native.DEFAULT_SMOOTHING_S if smoothing is None else smoothing)
        positions = result["clip"].model_positions()
        metrics = walk_checks.measure(foot_tracks(positions, roles), result)
        assert walk_checks.failures(metrics) == [], (smoothing, walk_checks.failures(metrics))
        assert metrics["planted_distance_m"] < 1e-5 and metrics["stance_slide_m"] < 1e-5, smoothing
        acc = walk_checks.peak_accelerations(positions, result["fps"], roles)
        peaks[smoothing] = {role: acc[role]["value"] for role in ("pelvis", "shoulders", "elbows", "wrists", "head")}
    for role in peaks[0.0]:
        assert peaks[None][role] < peaks[0.0][role], (role, peaks)
        assert peaks[0.1][role] < peaks[None][role], (role, peaks)
    # The same footprints and the same contact frames: smoothing never moves where or when a foot lands.
    steps = [[(s["contact_frame"], tuple(np.round(s["position"], 9))) for s in r["footsteps"]] for r in results.values()]
    assert steps[0] == steps[1] == steps[2]


def test_the_smoothing_does_not_depend_on_the_frame_rate(clip):
    from walktune import path_walk

    # Sampled at fixed offsets in seconds, and the swing floors' lift smoothed on a fixed time grid: the
    # same times at 30 and 60 fps give the same pose, to the reach limit's frame-grid smoothing and the
    # lift's interpolation between grid points (about a millimetre).
    slow = path_walk.walk(clip, CORNER, SEGMENT, fps=30.0)["clip"].model_positions()
    fast = path_walk.walk(clip, CORNER, SEGMENT, fps=60.0)["clip"].model_positions()
    n = min(len(slow), (len(fast) + 1) // 2)
    assert np.abs(slow[:n] - fast[:2 * n:2]).max() < 0.002


@pytest.mark.parametrize("value", [-0.01, 0.3, float("nan"), "0.05", True])
def test_smoothing_is_validated(clip, value):
    from walktune import path_walk

    with pytest.raises(path_walk.PathWalkError, match=r"P.json: smoothing_s must be a number of seconds in \[0, 0.2\]"):
        path_walk.walk(clip, STRAIGHT, SEGMENT, smoothing_s=value, source="P.json")


def test_walk_cli_takes_the_smoothing(tmp_path):
    path = tmp_path / "PATH.json"
    path.write_text(json.dumps({"points": STRAIGHT, "segments": SEGMENT}))
    smooth, exact = tmp_path / "smooth.bvh", tmp_path / "exact.bvh"
    for out, option in ((smooth, []), (exact, ["--smoothing", "0"])):
        result = run_cli("walk", "--path", str(path), "--skeleton", CMU_LIKE, "-o", str(out), *option)
        assert result.returncode == 0, result.stderr
    assert smooth.read_text() != exact.read_text()
    bad = run_cli("walk", "--path", str(path), "--skeleton", CMU_LIKE, "-o", str(tmp_path / "bad.bvh"),
                  "--smoothing", "0.5")
    assert bad.returncode == 2
    assert "--smoothing: must be a number of seconds in [0, 0.2], found 0.5" in bad.stderr
    assert not (tmp_path / "bad.bvh").exists()
