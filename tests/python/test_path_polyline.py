"""walktune.path_walk.polyline: the path as the native walk reads it, for the bpy-free ground functions."""

import numpy as np
import pytest

from walktune.path_walk.polyline import REPEAT_M, ground_polyline, project


def test_repeated_points_are_dropped_against_the_last_point_kept():
    tiny = 0.6 * REPEAT_M
    points = [[0, 0, 0], [0, 0, 5], [0, 1, 0], [0, 1 + tiny, 0], [0, 1 + 2 * tiny, 0], [3, 1, 0]]
    p, arc = ground_polyline(points)
    # The second point repeats the first in the ground plane (its height does not count); the fourth is
    # within REPEAT_M of the third, the fifth is not (1.2e-6 from the third, the last one kept).
    assert p.tolist() == [[0, 0, 0], [0, 1, 0], [0, 1 + 2 * tiny, 0], [3, 1, 0]]
    assert arc == pytest.approx([0.0, 1.0, 1.0 + 2 * tiny, 4.0])
    clean = [[0, 0, 0], [0, 2, 1], [2, 2, 1]]
    p, arc = ground_polyline(clean)
    assert p.tolist() == clean and arc.tolist() == [0.0, 2.0, 4.0]


def test_project_extends_the_end_pieces():
    p, arc = ground_polyline([[0, 0, 0], [0, 2, 0], [0, 2, 0], [2, 2, 0]])
    assert project(p, arc, np.array([0.3, 1.0])) == pytest.approx((1.0, 0, 0.5))
    assert project(p, arc, np.array([0.0, -1.0])) == pytest.approx((-1.0, 0, -0.5))
    assert project(p, arc, np.array([3.0, 2.2])) == pytest.approx((5.0, 1, 1.5))
