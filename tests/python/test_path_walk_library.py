"""What a path walk says about the steps the shipped default library has no walks for."""

import os

import numpy as np
import pytest

from conftest import TEST_DATA_DIR

CMU_LIKE = os.path.join(TEST_DATA_DIR, "bvh", "skeletons", "cmu_like.bvh")
STRAIGHT = [[0, 0, 0], [0, 6, 0]]


@pytest.fixture(scope="module")
def clip(native):
    return native.import_clip(native.read_bvh(CMU_LIKE))


@pytest.fixture(scope="module")
def sites():
    from walktune.io import library_file

    return np.asarray(library_file.load_default_library().index.sites)


def _segment(clip, length, height):
    # (step length, step height) in leg lengths, as the library holds them, to the rig's metres.
    from walktune import path_walk

    leg = path_walk.plan(clip, STRAIGHT, [{"start_m": 0.0, "step_length_m": 0.7, "step_height_m": 0.1}])[
        "leg_length_m"]
    return [{"start_m": 0.0, "step_length_m": float(length * leg), "step_height_m": float(height * leg)}]


def test_a_standing_walk_at_a_library_step_gives_no_warning(clip, sites):
    from walktune import path_walk

    # The sites' centroid lies inside their hull, so every full step is one the library holds.
    result = path_walk.walk(clip, STRAIGHT, _segment(clip, *sites.mean(axis=0)))
    assert result["warnings"] == []
    sides = {(s["library_side"], s["shortened"]) for s in result["steps"]}
    # The half steps into and out of standing are short by design: they take their segment's gait,
    # which the library holds, like every full step.
    assert sides == {("inside", False), ("inside", True)}
    assert all(s["outside_library"] == (s["library_side"] != "inside") for s in result["steps"])


def test_steps_longer_than_the_library_are_said_so(clip, sites):
    from walktune import path_walk

    # A little beyond the library's longest walk, on a path of a whole number of those steps (so the
    # planner does not stretch them back in).
    longest = sites[np.argmax(sites[:, 0])]
    segments = _segment(clip, 1.02 * longest[0], longest[1])
    points = [[0, 0, 0], [0, 5 * segments[0]["step_length_m"], 0]]
    result = path_walk.walk(clip, points, segments, start="mid-stride", end="mid-stride")
    n = len(result["steps"])
    assert [s["library_side"] for s in result["steps"]] == ["longer"] * n
    assert result["warnings"] == [
        "%d of %d steps are longer or higher than the gait library's walks; they use its closest walk" % (n, n)]
