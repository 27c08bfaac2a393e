"""The ground a walk stands on: the path's own height plus the rise of the segment under a point."""

import numpy as np


def _project(points, xy):
    """Arc length (ground plane) of the path point nearest ``xy``, the end pieces extended."""
    p = np.asarray(points, dtype=float)[:, :2]
    keep = np.r_[True, np.linalg.norm(np.diff(p, axis=0), axis=1) > 1e-6]
    p = p[keep]
    pieces = p[1:] - p[:-1]
    lengths = np.linalg.norm(pieces, axis=1)
    arc = np.r_[0.0, np.cumsum(lengths)]
    u = ((xy - p[:-1]) * pieces).sum(axis=1) / (lengths ** 2)
    lo = np.zeros_like(u)
    hi = np.ones_like(u)
    lo[0] = -np.inf
    hi[-1] = np.inf
    u = np.clip(u, lo, hi)
    d = np.linalg.norm(p[:-1] + u[:, None] * pieces - xy, axis=1)
    i = int(np.argmin(d))
    return arc[i] + u[i] * lengths[i], i, u[i]


def ground_height(result, xyz):
    """Ground height under the point ``xyz`` for a plan() or walk() result (which carries its path)."""
    points = np.asarray(result["points"], dtype=float)
    keep = np.r_[True, np.linalg.norm(np.diff(points[:, :2], axis=0), axis=1) > 1e-6]
    points = points[keep]
    s, i, u = _project(points, np.asarray(xyz, dtype=float)[:2])
    z = points[i, 2] + u * (points[i + 1, 2] - points[i, 2])
    rise = 0.0
    for g in result["ground"]:
        if s >= g["start_m"] or g is result["ground"][0]:
            rise = g["height_m"]
    return float(z + rise)
