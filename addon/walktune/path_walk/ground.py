"""The ground a walk stands on: the path's own height plus the rise of the segment under a point, or,
for a walk on a ground from the scene, that surface's highest point (the path's own height where it
has none), as the native walk sees it."""

import numpy as np

from .errors import PathWalkError
from .polyline import ground_polyline, project


def reach(result):
    """How far above a point a ground from the scene is looked for, for the walk `result`: geometry
    higher than this (GROUND_REACH_LEGS leg lengths) is overhead, as the native walk sees it."""
    from ..native import _native

    return _native.GROUND_REACH_LEGS * float(result["leg_length_m"])


def ground_height(result, xyz, surface=None):
    """Ground height under the point ``xyz`` for a plan() or walk() result (which carries its path).
    surface: the native GroundSurface the walk was made on (None: the path and its segments' rise);
    its highest point at most reach(result) above ``xyz``."""
    points, arc = ground_polyline(result["points"])
    xy = np.asarray(xyz, dtype=float)[:2]
    if surface is None and "ground_surface" in result:
        # The segments' rise was not this walk's ground: answering with it would be silently wrong.
        raise PathWalkError("ground_height: the walk stood on a ground from the scene; pass its surface "
                            "(walktune.path_walk.ground_surface of the walk's ground)")
    if surface is not None:
        hit = surface.cast(float(xy[0]), float(xy[1]), float(xyz[2]) + reach(result))
        if hit is not None:
            return float(hit[0])
    s, i, u = project(points, arc, xy)
    z = points[i, 2] + u * (points[i + 1, 2] - points[i, 2])
    if surface is not None:
        return float(z)
    rise = 0.0
    for g in result["ground"]:
        if s >= g["start_m"] or g is result["ground"][0]:
            rise = g["height_m"]
    return float(z + rise)
