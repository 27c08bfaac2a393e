"""The walk along a path from Python: segment/path validation, the default library, the `walk` CLI."""

import json
import os

import numpy as np
import pytest

from conftest import REPO_ROOT, TEST_DATA_DIR, run_cli, shared_clip_path

CMU_LIKE = os.path.join(TEST_DATA_DIR, "bvh", "skeletons", "cmu_like.bvh")
SEGMENTS = [{"start_m": 0.0, "step_length_m": 0.7, "step_height_m": 0.1},
            {"start_m": 2.5, "step_length_m": 0.45, "step_height_m": 0.3, "rise_m": 0.0}]


@pytest.fixture(scope="module")
def clip(native):
    return native.import_clip(native.read_bvh(CMU_LIKE))


def _error(func, *args):
    from walktune.path_walk import PathWalkError

    with pytest.raises(PathWalkError) as info:
        func(*args)
    return str(info.value)


@pytest.mark.parametrize("doc, expected", [
    ({"segments": []}, "SEG.json: segments: expected a non-empty list"),
    ({"segments": [{"start_m": 0.0, "step_length_m": 0.7}]}, "SEG.json: segments[0].step_height_m: missing"),
    ({"segments": [{"start_m": 0.2, "step_length_m": 0.7, "step_height_m": 0.1}]},
     "segments[0].start_m: the first segment must start at 0"),
    ({"segments": [SEGMENTS[0], dict(SEGMENTS[1], start_m=0.0)]}, "segments[1].start_m: 0 must be greater"),
    ({"segments": [dict(SEGMENTS[0], step_length_m=-1)]}, "segments[0].step_length_m: must be positive"),
    ({"segments": [dict(SEGMENTS[0], step_height_m=-0.1)]}, "segments[0].step_height_m: must not be negative"),
    ({"segments": [dict(SEGMENTS[0], rise_m="high")]}, "segments[0].rise_m: expected a number, found a string"),
    ({"segments": [dict(SEGMENTS[0], step_lenght_m=0.7)]}, "segments[0]: unknown field 'step_lenght_m'"),
    ({"segments": [dict(SEGMENTS[0], step_height_m=True)]}, "segments[0].step_height_m: expected a number"),
    ([1, 2], "SEG.json: expected an object"),
])
def test_segments_are_validated_with_file_and_field(doc, expected):
    from walktune.path_walk import segments_from_json

    assert expected in _error(segments_from_json, doc, "SEG.json")


def test_path_documents_are_validated():
    from walktune.path_walk import path_from_json

    assert "points: expected a list of at least two" in _error(path_from_json, {"points": [[0, 0, 0]],
                                                                                 "segments": SEGMENTS}, "P.json")
    assert "points[1]: expected [x, y, z]" in _error(path_from_json, {"points": [[0, 0, 0], [0, 1]],
                                                                       "segments": SEGMENTS}, "P.json")
    assert "unknown field 'pionts'" in _error(path_from_json, {"points": [[0, 0, 0], [0, 1, 0]], "pionts": [],
                                                               "segments": SEGMENTS}, "P.json")
    points, segments = path_from_json({"points": [[0, 0, 0], [0, 5, 0]], "segments": SEGMENTS}, "P.json")
    assert points == [[0.0, 0.0, 0.0], [0.0, 5.0, 0.0]] and segments[1]["rise_m"] == 0.0


def test_walk_with_the_default_library(native, clip):
    from walktune import path_walk

    result = path_walk.walk(clip, [[0, 0, 0], [0, 5, 0]], SEGMENTS, fps=30.0)
    walk = result["clip"]
    assert walk.joint_count == clip.joint_count and walk.frame_count == result["frame_count"]
    feet = [f["foot"] for f in result["footsteps"]]
    assert feet[:3] == ["R", "L", "R"] and all(a != b for a, b in zip(feet, feet[1:]))
    contacts = [f["contact_frame"] for f in result["footsteps"][1:]]
    assert contacts == sorted(contacts) and contacts[0] == 0 and contacts[-1] == result["frame_count"] - 1
    # Standing ends (the default): 2.5 m = 0.5 + 0.75 + 2 full steps + half a step to the boundary -> 3.75
    # steps of 0.667 m (the standing footprint counts); 2.5 m = half a step + 4 full + 0.75 + 0.5 -> 5.75
    # of 0.435 m. Mid-stride they were 4 and 6 (tests/python/test_walk_ends.py).
    assert [s["step_count"] for s in result["segments"]] == [5, 7]
    # Planted joints are where the footprints say, measured through the clip's own FK.
    positions = walk.model_positions()
    roles = native.map_roles(walk.joint_names, walk.parents)
    # A foot that lands toes first (a library set with a negative heel-strike pitch, e.g. for high
    # steps) plants only its toe; every inner footprint plants one of the two for a third of a step.
    step_frames = result["frame_count"] / (len(result["footsteps"]) - 2)
    for f in result["footsteps"][1:-1]:
        side = 0 if f["foot"] == "L" else 1
        limb = roles["left" if side == 0 else "right"]
        planted = 0
        for joint, key, where, height in (("ankle", "ankle_planted", "position", "ankle_height_m"),
                                          ("toe", "toe_planted", "toe_position", "toe_height_m")):
            if not f[key]:
                continue
            first, last = f[key]
            planted = max(planted, last - first + 1)
            expected = np.asarray(f[where]) + [0, 0, result[height][side]]
            assert np.abs(positions[first:last + 1, limb[joint]] - expected).max() < 1e-6
        assert planted >= step_frames / 3
    assert path_walk.ground_height(result, [0.3, 1.0, 2.0]) == 0.0


def test_a_library_changes_the_body_not_the_footprints(native, clip, tmp_path):
    from walktune import path_walk
    from walktune.io import library_file

    default = library_file.load_default_library()
    # The sample farthest from the median arm swing, alone in a library of its own.
    swing = [s["parameters"]["arm_swing"] for s in default.samples]
    odd = max(range(len(swing)), key=lambda i: abs(swing[i] - float(np.median(swing))))
    single = tmp_path / "one.json"
    library_file.save_library(str(single), library_file.build_library([default.samples[odd]]))
    a = path_walk.walk(clip, [[0, 0, 0], [0, 4, 0]], SEGMENTS[:1])
    b = path_walk.walk(clip, [[0, 0, 0], [0, 4, 0]], SEGMENTS[:1], library=str(single))
    assert [f["position"] for f in a["footsteps"][1:]] != [] and a["frame_count"] == b["frame_count"]
    for fa, fb in zip(a["footsteps"], b["footsteps"]):
        assert fa["arc_m"] == pytest.approx(fb["arc_m"])
    hand = native.map_roles(clip.joint_names, clip.parents)["left"]["wrist"]
    pa, pb = a["clip"].model_positions(), b["clip"].model_positions()
    assert np.abs(pa[:, hand] - pb[:, hand]).max() > 0.005


def test_walk_cli_writes_bvh_and_footsteps(native, tmp_path):
    path = tmp_path / "PATH.json"
    path.write_text(json.dumps({"points": [[0, 0, 0], [0, 3, 0], [1.5, 5, 0]], "segments": SEGMENTS}))
    out, steps = tmp_path / "walk.bvh", tmp_path / "F.json"
    result = run_cli("walk", "--path", str(path), "--skeleton", CMU_LIKE, "-o", str(out),
                     "--footsteps-json", str(steps))
    assert result.returncode == 0, result.stderr
    assert "segment 1:" in result.stdout
    raw = native.read_bvh(str(out))
    source = native.read_bvh(CMU_LIKE)
    assert raw.joint_names == source.joint_names and raw.channels == source.channels
    doc = json.loads(steps.read_text())
    assert doc["format"] == "walktune.footsteps" and doc["frame_count"] == raw.frame_count
    first = doc["footsteps"][1]
    assert set(first) >= {"foot", "position", "heading_rad", "segment", "contact_frame"}
    # The BVH, read back in its own units and axes, puts the planted ankle on its footprint.
    back = native.import_clip(raw)
    roles = native.map_roles(back.joint_names, back.parents)
    positions = back.model_positions()
    checked = 0
    for f in doc["footsteps"][1:-1]:
        side = 0 if f["foot"] == "L" else 1
        for joint, key, where, height in (("ankle", "ankle_planted", "position", "ankle_height_m"),
                                          ("toe", "toe_planted", "toe_position", "toe_height_m")):
            if not f[key]:
                continue
            a, b = f[key]
            expected = np.asarray(f[where]) + [0, 0, doc[height][side]]
            j = roles["left" if side == 0 else "right"][joint]
            assert np.abs(positions[a:b + 1, j] - expected).max() < 2e-4  # BVH text precision.
            checked += 1
    assert checked >= len(doc["footsteps"]) - 2


def test_walk_cli_errors_name_the_field(tmp_path):
    path = tmp_path / "PATH.json"
    path.write_text(json.dumps({"points": [[0, 0, 0], [0, 4, 0]],
                                "segments": [SEGMENTS[0], {"start_m": 2.0, "step_length_m": 2.5,
                                                           "step_height_m": 0.1}]}))
    out = tmp_path / "walk.bvh"
    result = run_cli("walk", "--path", str(path), "--skeleton", CMU_LIKE, "-o", str(out))
    assert result.returncode == 2
    assert "segments[1].step_length_m" in result.stderr and "allow clamping" in result.stderr
    assert not out.exists()
    result = run_cli("walk", "--path", str(path), "--skeleton", CMU_LIKE, "-o", str(out), "--clamp")
    assert result.returncode == 0, result.stderr
    assert "clamped to" in result.stderr and out.exists()
    path.write_text("{\"points\": [[0, 0, 0], [0, 4, 0]], \"segments\": [}")
    result = run_cli("walk", "--path", str(path), "--skeleton", CMU_LIKE, "-o", str(out))
    assert result.returncode == 2 and "PATH.json:1:" in result.stderr


def test_walk_on_a_shared_clip_skeleton(native, tmp_path):
    clip_path = shared_clip_path("cmu_07_01_walk.bvh")
    path = tmp_path / "PATH.json"
    path.write_text(json.dumps({"points": [[0, 0, 0], [0, 6, 0]], "segments": SEGMENTS}))
    result = run_cli("walk", "--path", str(path), "--skeleton", clip_path, "-o", str(tmp_path / "w.bvh"))
    assert result.returncode == 0, result.stderr
    assert native.read_bvh(str(tmp_path / "w.bvh")).frame_count > 100


def test_plan_gives_the_footprints_the_walk_stands_on(clip):
    from walktune import path_walk

    points = [[0, 0, 0], [0, 3, 0], [2, 5, 0]]
    planned = path_walk.plan(clip, points, SEGMENTS)
    walked = path_walk.walk(clip, points, SEGMENTS)
    assert len(planned["footsteps"]) == len(walked["footsteps"])
    for a, b in zip(planned["footsteps"], walked["footsteps"]):
        assert a["foot"] == b["foot"] and a["segment"] == b["segment"]
        assert a["position"] == pytest.approx(b["position"], abs=1e-12)
        assert a["toe_position"] == pytest.approx(b["toe_position"], abs=1e-12)


# Turning: a 3 m leg and a right angle, a U-turn 0.6 m wide, a path that doubles back.
CORNER = [[0, 0, 0], [0, 3, 0], [-3, 3, 0]]
U_TURN = [[0, 0, 0], [0, 3, 0], [0.6, 3, 0], [0.6, 0, 0]]
DOUBLES_BACK = [[0, 0, 0], [0, 3, 0], [0, 0.5, 0]]
ONE_SEGMENT = [{"start_m": 0.0, "step_length_m": 0.7, "step_height_m": 0.1}]


@pytest.mark.parametrize("points, limit, turning", [
    (CORNER, 40.0, False), (CORNER, 25.0, False), (U_TURN, 40.0, True), (DOUBLES_BACK, 30.0, True)])
def test_corners_keep_the_heading_change_per_step_within_the_limit(clip, points, limit, turning):
    from walktune import path_walk, walk_checks

    result = path_walk.plan(clip, points, ONE_SEGMENT, max_turn_deg=limit)
    assert result["max_turn_deg"] == limit
    metrics = walk_checks.measure_footprints(result)
    assert metrics["max_turn_deg"] <= limit + 1e-6
    assert walk_checks.footprint_failures(metrics) == []
    assert (result["turning_steps"] > 0) == turning
    assert sum(f["turning"] for f in result["footsteps"]) == result["turning_steps"]
    assert sum(s["turning_steps"] for s in result["segments"]) == result["turning_steps"]


def test_a_straight_path_has_no_turning_steps_and_keeps_its_footprints(clip):
    from walktune import path_walk

    result = path_walk.plan(clip, [[0, 0, 0], [0, 5, 0]], SEGMENTS)
    assert result["turning_steps"] == 0 and result["widened_steps"] == 0
    widths = {s["index"]: s["step_width_m"] for s in result["segments"]}
    for f in result["footsteps"]:
        assert f["heading_rad"] == 0.0 and f["widened_m"] == 0.0
        assert abs(f["position"][0]) == pytest.approx(0.5 * widths[f["segment"]], abs=1e-12)


@pytest.mark.parametrize("value", [5.0, 95.0, float("nan"), True, "40"])
def test_max_turn_deg_is_validated(clip, value):
    from walktune import path_walk

    message = _error(lambda: path_walk.plan(clip, CORNER, ONE_SEGMENT, max_turn_deg=value, source="P.json"))
    assert "P.json: max_turn_deg must be a number of degrees in [10, 90]" in message
    message = _error(lambda: path_walk.walk(clip, CORNER, ONE_SEGMENT, max_turn_deg=value, source="P.json"))
    assert "max_turn_deg must be a number of degrees in [10, 90]" in message


def test_walk_cli_turns_a_u_turn_with_turning_steps(native, tmp_path):
    from walktune import walk_checks

    path = tmp_path / "PATH.json"
    path.write_text(json.dumps({"points": U_TURN, "segments": ONE_SEGMENT}))
    out, steps = tmp_path / "walk.bvh", tmp_path / "F.json"
    result = run_cli("walk", "--path", str(path), "--skeleton", CMU_LIKE, "-o", str(out),
                     "--footsteps-json", str(steps), "--max-turn-deg", "35")
    assert result.returncode == 0, result.stderr
    doc = json.loads(steps.read_text())
    assert doc["max_turn_deg"] == 35.0 and doc["turning_steps"] > 0
    assert "turning: at most 35 degrees a step, %d turning steps at sharp corners" % doc["turning_steps"] \
        in result.stdout
    assert "turning" not in result.stderr  # Turning steps are the plan, not a warning.
    metrics = walk_checks.measure_footprints(doc)
    assert metrics["max_turn_deg"] <= 35.0 + 1e-6 and walk_checks.footprint_failures(metrics) == []
    for bad in ("5", "nan", "120"):
        result = run_cli("walk", "--path", str(path), "--skeleton", CMU_LIKE, "-o", str(tmp_path / "x.bvh"),
                         "--max-turn-deg", bad)
        assert result.returncode == 2 and "--max-turn-deg: must be a number of degrees in [10, 90]" in result.stderr
        assert not (tmp_path / "x.bvh").exists()
