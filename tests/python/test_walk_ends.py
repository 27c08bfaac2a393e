"""Walks that start from standing and stop standing: walk_checks.measure_ends on hand-made poses, the
path_walk start/end/hold options and their CLI flags."""

import json
import os

import numpy as np
import pytest

from conftest import TEST_DATA_DIR, run_cli
from walktune.walk_checks import END_TOLERANCES, WalkCheckError, end_failures, measure_ends

CMU_LIKE = os.path.join(TEST_DATA_DIR, "bvh", "skeletons", "cmu_like.bvh")
SEGMENTS = [{"start_m": 0.0, "step_length_m": 0.7, "step_height_m": 0.1},
            {"start_m": 2.5, "step_length_m": 0.45, "step_height_m": 0.3, "rise_m": 0.0}]
ANKLE_H, WIDTH, FPS = 0.08, 0.2, 30.0
PELVIS, LEFT, RIGHT, HAND = 0, 1, 2, 3


def standing_walk(frames=40, length=3.0):
    """A walk result standing at y = 0 and y = length (feet WIDTH apart) and joint positions (pelvis,
    left ankle, right ankle, a hand) that rest there on the first and last frames."""
    def step(foot, y):
        x = -WIDTH / 2 if foot == "L" else WIDTH / 2
        return {"foot": foot, "position": [x, y, 0.0], "arc_m": y, "heading_rad": 0.0}

    footsteps = [step("R", 0.0), step("L", 0.0), step("R", length / 2), step("L", length), step("R", length)]
    u = np.linspace(0.0, 1.0, frames)
    ease = u * u * u * (10 + u * (-15 + 6 * u))  # At rest at both ends.
    p = np.zeros((frames, 4, 3))
    p[:, PELVIS] = np.stack([np.zeros(frames), length * ease, np.full(frames, 0.9)], axis=1)
    p[:, LEFT] = np.stack([np.full(frames, -WIDTH / 2), length * ease, np.full(frames, ANKLE_H)], axis=1)
    p[:, RIGHT] = np.stack([np.full(frames, WIDTH / 2), length * ease, np.full(frames, ANKLE_H)], axis=1)
    p[:, HAND] = p[:, PELVIS] + (0.25, 0.0, -0.1)
    result = {"footsteps": footsteps, "frame_count": frames, "fps": FPS, "ankle_height_m": [ANKLE_H, ANKLE_H]}
    return result, p


def measure(result, p, **kwargs):
    return measure_ends(p, result, PELVIS, {"L": LEFT, "R": RIGHT}, **kwargs)


def test_a_walk_at_rest_side_by_side_passes():
    result, p = standing_walk()
    metrics = measure(result, p)
    assert end_failures(metrics) == []
    assert metrics["start"]["frame"] == 0 and metrics["end"]["frame"] == 39
    assert metrics["start"]["footsteps"] == [0, 1] and metrics["end"]["footsteps"] == [3, 4]
    assert metrics["start"]["planted_m"] < 1e-12 and metrics["end"]["pelvis_offset_m"] < 1e-12
    assert metrics["start"]["joint_speed_m_s"] < 0.05


def test_a_moving_joint_a_stray_pelvis_and_a_foot_ahead_are_named():
    result, p = standing_walk()
    p[0, HAND, 2] += 0.01  # 0.3 m/s between frames 0 and 1.
    p[-2:, PELVIS, 0] += 0.05  # Beside the feet, but at rest.
    result["footsteps"][4]["arc_m"] += 0.1
    result["footsteps"][0]["heading_rad"] = np.radians(8.0)
    lines = end_failures(measure(result, p))
    assert any(line.startswith("start (frame 0): a joint moving at 0.3") and "(joint 3)" in line for line in lines)
    assert any("end (frame 39): the pelvis 0.05" in line for line in lines)
    assert any("end (frame 39): the feet 0.1000 m apart along the path" in line for line in lines)
    assert any("start (frame 0): the feet 8.00 degrees apart in heading" in line for line in lines)
    assert len(lines) == 4


def test_an_ankle_off_its_footprint_fails_and_scale_gives_metres():
    result, p = standing_walk()
    p[0, LEFT, 0] += 0.02
    p[1, LEFT, 0] += 0.02  # Still at rest, but 2 cm beside its footprint.
    metrics = measure(result, p)
    assert metrics["start"]["planted_m"] == pytest.approx(0.02)
    assert end_failures(metrics) == ["start (frame 0): an ankle 0.0200 m from its footprint (limit 0.01)"]
    assert measure(result, p, scale=0.01)["start"]["planted_m"] == pytest.approx(0.0002)
    assert end_failures(metrics, {"planted_m": 0.03}) == []


@pytest.mark.parametrize("mutate, message", [
    (lambda r, p: r.update(fps=0), r"result\['fps'\]"),
    (lambda r, p: r.update(frame_count=1000), r"result\['frame_count'\]: expected an integer in \[2, 40\]"),
    (lambda r, p: r["footsteps"][1].update(foot="R"), r"\[0\] and \[1\]: both are R feet"),
    (lambda r, p: r["footsteps"][4].pop("arc_m"), r"result\['footsteps'\]\[4\]: expected a footstep"),
    (lambda r, p: r.update(ankle_height_m=None), r"result\['ankle_height_m'\]"),
    (lambda r, p: r.update(footsteps=[]), r"result\['footsteps'\]: expected a list of at least two"),
])
def test_bad_results_name_the_field(mutate, message):
    result, p = standing_walk()
    mutate(result, p)
    with pytest.raises(WalkCheckError, match=message):
        measure(result, p)


def test_bad_positions_and_joints_name_the_argument():
    result, p = standing_walk()
    with pytest.raises(WalkCheckError, match=r"positions: expected shape"):
        measure_ends(p[:, :, :2], result, PELVIS, {"L": LEFT, "R": RIGHT})
    with pytest.raises(WalkCheckError, match=r"pelvis: expected a joint index in \[0, 4\)"):
        measure_ends(p, result, 7, {"L": LEFT, "R": RIGHT})
    with pytest.raises(WalkCheckError, match=r"ankles\['R'\]"):
        measure_ends(p, result, PELVIS, {"L": LEFT})
    p[3, 2, 1] = np.nan
    with pytest.raises(WalkCheckError, match=r"positions: every coordinate must be finite"):
        measure(result, p)


def test_end_tolerances_are_the_acceptance_limits():
    assert END_TOLERANCES == {"planted_m": 0.01, "arc_gap_m": 0.03, "heading_gap_deg": 5.0,
                              "pelvis_offset_m": 0.03, "joint_speed_m_s": 0.05}


# --- The walk itself ------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def clip(native):
    return native.import_clip(native.read_bvh(CMU_LIKE))


def _ends(native, result):
    walk = result["clip"]
    roles = native.map_roles(walk.joint_names, walk.parents)
    return measure_ends(walk.model_positions(), result, roles["pelvis"],
                        {"L": roles["left"]["ankle"], "R": roles["right"]["ankle"]})


def test_the_default_walk_starts_and_stops_standing(native, clip):
    from walktune import path_walk

    result = path_walk.walk(clip, [[0, 0, 0], [0, 3, 0], [1.5, 5, 0]], SEGMENTS)
    assert result["start"] == "standing" and result["end"] == "standing"
    metrics = _ends(native, result)
    assert end_failures(metrics) == []
    # Shorter steps out of and into standing; the full gait from the third step.
    lengths = [s["step_length_m"] for s in result["steps"]]
    full = result["segments"][0]["step_length_m"]
    assert lengths[0] == pytest.approx(0.5 * full) and lengths[1] == pytest.approx(0.75 * full)
    assert lengths[2] == pytest.approx(full)
    last = result["segments"][-1]["step_length_m"]
    assert lengths[-2] == pytest.approx(0.5 * last) and lengths[-3] == pytest.approx(0.75 * last)


def test_mid_stride_ends_keep_the_steady_layout_and_are_not_at_rest(native, clip):
    from walktune import path_walk

    result = path_walk.walk(clip, [[0, 0, 0], [0, 5, 0]], SEGMENTS, start="mid-stride", end="mid-stride")
    assert [s["step_count"] for s in result["segments"]] == [4, 6]
    assert result["footsteps"][0]["arc_m"] < result["footsteps"][1]["arc_m"]
    failing = end_failures(_ends(native, result))
    assert any(line.startswith("start") for line in failing) and any(line.startswith("end") for line in failing)


def test_holds_add_standing_frames(clip):
    from walktune import path_walk

    points = [[0, 0, 0], [0, 4, 0]]
    plain = path_walk.walk(clip, points, SEGMENTS[:1])
    held = path_walk.walk(clip, points, SEGMENTS[:1], hold_start=6, hold_end=4)
    assert held["frame_count"] == plain["frame_count"] + 10
    assert [f["contact_frame"] for f in held["footsteps"]] == [f["contact_frame"] + 6 for f in plain["footsteps"]]
    a, b = plain["clip"].model_positions(), held["clip"].model_positions()
    assert np.abs(b[:6] - a[0]).max() < 1e-9 and np.abs(b[-4:] - a[-1]).max() < 1e-9
    assert np.abs(b[6:-4] - a).max() < 1e-9


@pytest.mark.parametrize("kwargs, message", [
    ({"start": "walking"}, "path: start must be one of standing, mid-stride, found 'walking'"),
    ({"end": None}, "path: end must be one of standing, mid-stride, found None"),
    ({"hold_start": -1}, "path: hold_start must be a whole number of frames in [0, 100000], found -1"),
    ({"hold_end": 2.5}, "path: hold_end must be a whole number of frames"),
    ({"hold_end": True}, "path: hold_end must be a whole number of frames"),
    ({"hold_start": 3, "start": "mid-stride"}, "path: hold_start holds the standing pose; start must be standing, not 'mid-stride'"),
])
def test_bad_start_and_stop_options_name_the_field(clip, kwargs, message):
    from walktune import path_walk

    with pytest.raises(path_walk.PathWalkError) as info:
        path_walk.walk(clip, [[0, 0, 0], [0, 4, 0]], SEGMENTS[:1], **kwargs)
    assert message in str(info.value)
    if "hold" not in next(iter(kwargs)):
        with pytest.raises(path_walk.PathWalkError):
            path_walk.plan(clip, [[0, 0, 0], [0, 4, 0]], SEGMENTS[:1], **kwargs)


def test_the_longest_hold_is_the_native_walks(native, clip):
    from walktune import path_walk

    longest = path_walk.MAX_HOLD_FRAMES
    assert longest == native.MAX_HOLD_FRAMES
    assert path_walk.hold_problem(longest, "standing", "start") is None
    assert "in [0, %d], found %d" % (longest, longest + 1) in path_walk.hold_problem(longest + 1, "standing", "start")
    with pytest.raises(native.Error, match=r"hold_end_frames must be in \[0, %d\]" % longest):
        native.walk_path(clip, np.array([[0.0, 0.0, 0.0], [0.0, 4.0, 0.0]]), np.array([[0.0, 0.7, 0.1, 0.0]]),
                         hold_end=longest + 1)


def test_walk_cli_start_stop_flags(native, tmp_path):
    path = tmp_path / "PATH.json"
    path.write_text(json.dumps({"points": [[0, 0, 0], [0, 4, 0]], "segments": SEGMENTS[:1]}))
    out, steps = tmp_path / "walk.bvh", tmp_path / "F.json"
    result = run_cli("walk", "--path", str(path), "--skeleton", CMU_LIKE, "-o", str(out), "--footsteps-json",
                     str(steps), "--hold-start", "5", "--end", "mid-stride")
    assert result.returncode == 0, result.stderr
    doc = json.loads(steps.read_text())
    assert doc["start"] == "standing" and doc["end"] == "mid-stride"
    assert doc["footsteps"][1]["contact_frame"] == 5
    assert native.read_bvh(str(out)).frame_count == doc["frame_count"]
    for args, option in ((["--start", "run"], "--start"), (["--end", "stop"], "--end"),
                         (["--hold-start", "-2"], "--hold-start"), (["--hold-end", "x"], "--hold-end"),
                         (["--hold-end", "3", "--end", "mid-stride"], "--hold-end")):
        bad = tmp_path / "bad.bvh"
        result = run_cli("walk", "--path", str(path), "--skeleton", CMU_LIKE, "-o", str(bad), *args)
        assert result.returncode == 2, (args, result.stderr)
        assert option in result.stderr and not bad.exists()
