"""The path as the native walk reads it (PathPolyline::Build): its points less those that repeat the
point before in the ground plane, and the arc length along them."""

import numpy as np

# Points closer than this to the last one kept, in the ground plane, are the same point (metres).
REPEAT_M = 1e-6


def ground_polyline(points):
    """(points (K, 3), arc (K,)): the (N, 3) `points` without ground-plane repeats and the horizontal
    arc length at each; K may be below 2 when the points are all one (the caller says what is wrong)."""
    p = np.asarray(points, dtype=float)
    if not (np.linalg.norm(np.diff(p[:, :2], axis=0), axis=1) >= REPEAT_M).all():
        # Against the last point kept, not the one before: a run of tiny steps adds up.
        keep = [0]
        for i in range(1, len(p)):
            if np.linalg.norm(p[i, :2] - p[keep[-1], :2]) >= REPEAT_M:
                keep.append(i)
        p = p[keep]
    return p, np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(p[:, :2], axis=0), axis=1))]


def project(points, arc, xy):
    """(arc length, piece i, fraction u along it) of the point of the polyline (from ground_polyline)
    nearest `xy` in the ground plane, the end pieces extended."""
    p = points[:, :2]
    pieces = p[1:] - p[:-1]
    lengths = np.linalg.norm(pieces, axis=1)
    u = ((xy - p[:-1]) * pieces).sum(axis=1) / (lengths ** 2)
    lo = np.zeros_like(u)
    hi = np.ones_like(u)
    lo[0] = -np.inf
    hi[-1] = np.inf
    u = np.clip(u, lo, hi)
    d = np.linalg.norm(p[:-1] + u[:, None] * pieces - xy, axis=1)
    i = int(np.argmin(d))
    return arc[i] + u[i] * lengths[i], i, u[i]
