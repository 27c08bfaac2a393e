"""Gait binding on a real CMU walk: the dictionary's shape and physically sensible values."""

import math

import pytest

from conftest import fixture_path


@pytest.fixture(scope="module")
def walk(native):
    from conftest import shared_clip_path

    clip = native.import_clip(native.read_bvh(shared_clip_path("cmu_02_01_walk.bvh")))
    return clip, native.analyze_gait(clip)


def test_keys_and_types(walk):
    _, gait = walk
    assert set(gait) == {"first_frame", "direction", "speed_mps", "leg_length_m", "roles", "contacts",
                         "steps", "cycles"}
    assert gait["roles"]["complete"] is True
    for c in gait["contacts"]:
        assert set(c) == {"foot", "start_frame", "end_frame", "position"}
        assert c["foot"] in ("L", "R") and c["start_frame"] <= c["end_frame"] and len(c["position"]) == 3
    for s in gait["steps"]:
        assert set(s) == {"foot", "contact_frame", "step_length_m", "step_height_m", "rise_m"}
    for c in gait["cycles"]:
        assert set(c) == {"foot", "start_frame", "end_frame"}
        assert c["start_frame"] < c["end_frame"]


def test_values_are_those_of_a_walk(walk):
    clip, gait = walk
    assert 1 <= gait["first_frame"] < clip.frame_count  # Frame 0 is the cgspeed T-pose.
    dx, dy, dz = gait["direction"]
    assert math.sqrt(dx * dx + dy * dy + dz * dz) == pytest.approx(1.0, abs=1e-6)
    assert abs(dz) < 1e-6  # Horizontal.
    assert 0.5 < gait["speed_mps"] < 2.5
    assert 0.6 < gait["leg_length_m"] < 1.2
    steps = gait["steps"]
    assert len(steps) >= 2
    assert all(0.2 < s["step_length_m"] < 1.2 for s in steps)
    assert all(0.0 <= s["step_height_m"] < 0.4 for s in steps)
    assert all(abs(s["rise_m"]) < 0.1 for s in steps)  # A flat floor.
    frames = [s["contact_frame"] for s in steps]
    assert frames == sorted(frames)
    assert len(gait["cycles"]) >= 1


def test_explicit_first_frame(native, walk):
    clip, gait = walk
    again = native.analyze_gait(clip, first_frame=gait["first_frame"])
    assert again["first_frame"] == gait["first_frame"]
    assert again["steps"] == gait["steps"]


def test_first_frame_out_of_range(native, walk):
    clip, _ = walk
    with pytest.raises(native.Error, match="first_frame"):
        native.analyze_gait(clip, first_frame=clip.frame_count)
    with pytest.raises(native.Error, match="first_frame"):
        native.analyze_gait(clip, first_frame=-5)


def test_no_legs_is_an_error(native):
    clip = native.import_clip(native.read_bvh(fixture_path("two_joints.bvh")), unit_scale=0.001)
    with pytest.raises(native.Error):
        native.analyze_gait(clip)


def test_runs_in_threads(native, walk):
    # The analysis releases the GIL; results from parallel threads equal the serial one.
    from concurrent.futures import ThreadPoolExecutor

    clip, gait = walk
    with ThreadPoolExecutor(2) as pool:
        results = list(pool.map(lambda _: native.analyze_gait(clip), range(4)))
    assert all(r["steps"] == gait["steps"] for r in results)
