"""Where a tuned walk's preview plays: over the MoCap it was tuned to, heading the same way.

The procedure walks from the origin along its own forward axis, whatever the clip did; an artist
switching between MoCap and Procedure expects the two to overlap. The walk's root is turned about
the vertical (the core's Z) so its hips travel the way the MoCap's hips travel over the tuned cycle,
and moved so it starts where the MoCap's hips are on their first frame (its height is the walk's own).
The hips are the pelvis role, not the root, which may be a static placeholder above them.

numpy only; the result stands in for a Clip where motion_keys.write_motion reads one.
"""

import math
import types

import numpy as np

from ..rotations import quaternion_multiply

# Below this much horizontal travel a cycle has no direction worth turning to (a walk on the spot).
_MIN_TRAVEL_M = 1e-3


def horizontal_travel(positions, first, last):
    """(x, y) the root moves from frame `first` to frame `last` of (F, 3) positions, clamped to the clip."""
    count = len(positions)
    a, b = max(0, min(count - 1, int(first))), max(0, min(count - 1, int(last)))
    return np.asarray(positions[b][:2], dtype=np.float64) - np.asarray(positions[a][:2], dtype=np.float64)


def _yaw(vector):
    return math.atan2(vector[1], vector[0])


def placed_walk(walk, mocap, cycle_start, cycle_end, pelvis):
    """`walk` (a Clip) turned about the vertical and moved over `mocap` (the Clip it was tuned to, same
    skeleton): a namespace with the arrays write_motion reads (parents, rest_translations,
    translations, rotations), and `yaw_rad`, the turn applied.

    The pelvis (joint index `pelvis`) is what travels: the root may be a static placeholder above it.
    The whole walk turns about the world's vertical through the origin (the root's translation and
    rotation both), then moves so its pelvis starts over the MoCap's."""
    translations = np.array(walk.translations, dtype=np.float64)
    rotations = np.array(walk.rotations, dtype=np.float64)
    mocap_pelvis = np.asarray(mocap.model_positions())[:, pelvis, :]
    walk_pelvis = np.asarray(walk.model_positions())[:, pelvis, :]

    wanted = horizontal_travel(mocap_pelvis, cycle_start, cycle_end)
    made = horizontal_travel(walk_pelvis, 0, len(walk_pelvis) - 1)
    yaw = 0.0
    if np.linalg.norm(wanted) > _MIN_TRAVEL_M and np.linalg.norm(made) > _MIN_TRAVEL_M:
        yaw = _yaw(wanted) - _yaw(made)
    c, s = math.cos(yaw), math.sin(yaw)
    turn = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    offset = np.zeros(3)
    offset[:2] = mocap_pelvis[0, :2] - (turn @ walk_pelvis[0])[:2]
    # The root has no parent: its local translation is in model space.
    translations[:, 0, :] = translations[:, 0, :] @ turn.T + offset
    half = 0.5 * yaw
    about_z = np.array([math.cos(half), 0.0, 0.0, math.sin(half)])
    rotations[:, 0, :] = quaternion_multiply(about_z, rotations[:, 0, :])
    return types.SimpleNamespace(parents=walk.parents, rest_translations=walk.rest_translations,
                                 translations=translations, rotations=rotations,
                                 frame_count=translations.shape[0], yaw_rad=yaw)
