"""Frame rates from BVH frame times: integer rates snap, real fractional rates use fps_base."""

import pytest

from walktune.blender.import_bvh import ImportFailed, scene_rate


@pytest.mark.parametrize("frame_time, expected", [
    (0.0083333, (120, 1.0)),     # CMU cgspeed, 120 fps written with 7 decimals.
    (0.0166667, (60, 1.0)),
    (0.0333333, (30, 1.0)),
    (0.04, (25, 1.0)),
    (1.0 / 24.0, (24, 1.0)),
])
def test_integer_rates_snap(frame_time, expected):
    assert scene_rate(frame_time) == expected


@pytest.mark.parametrize("frame_time", [1001.0 / 30000.0, 1001.0 / 24000.0, 0.011])
def test_fractional_rates_keep_their_exact_value(frame_time):
    fps, fps_base = scene_rate(frame_time)
    assert isinstance(fps, int) and fps >= 1
    assert fps / fps_base == pytest.approx(1.0 / frame_time, rel=1e-12)
    assert fps_base != 1.0


def test_slow_rates_keep_fps_at_least_one():
    fps, fps_base = scene_rate(4.0)
    assert fps == 1 and fps / fps_base == pytest.approx(0.25)


@pytest.mark.parametrize("frame_time", [0.0, -0.1])
def test_non_positive_frame_time_is_refused(frame_time):
    with pytest.raises(ImportFailed, match="frame time"):
        scene_rate(frame_time)
