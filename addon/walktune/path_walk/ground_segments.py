"""Segments of a path read off a ground from the scene: a segment wherever the ground's height along
the path changes, with that height as its rise and a step height that clears it."""

import numpy as np

from .errors import PathWalkError
from .ground_json import ground_surface
from .polyline import ground_polyline

# Spacing of the ground samples along the path, metres.
SAMPLE_M = 0.01
# A change of the ground's height along the path smaller than this is not a new segment, metres.
HEIGHT_TOLERANCE_M = 0.005
# A stretch of even ground shorter than this joins its higher neighbour (an edge's slope, a chamfer).
MIN_LENGTH_M = 0.1
DEFAULT_SEGMENT = {"start_m": 0.0, "step_length_m": 0.7, "step_height_m": 0.08, "rise_m": 0.0}


def _path(points, source):
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) < 2 or not np.isfinite(p).all():
        raise PathWalkError("%s: points: expected an (N, 3) array of finite numbers, N >= 2" % source)
    p, arc = ground_polyline(p)
    if len(p) < 2 or arc[-1] < 0.01:
        raise PathWalkError("%s: the path is shorter than 1 cm in the ground plane" % source)
    return p, arc


def _template_at(template, s):
    current = template[0]
    for seg in template:
        if seg["start_m"] <= s + 1e-9:
            current = seg
    return current


def _march(surface, xy, path_z, reach_m):
    """The ground under each sample along the path, looked for up to `reach_m` above the ground of the
    sample before (the first: the path's own height), as the walk looks for it; the path's own height
    where there is none."""
    if reach_m is None:
        z = np.asarray(surface.heights(np.ascontiguousarray(xy)), dtype=float)
        return np.where(np.isfinite(z), z, path_z)
    out = np.empty(len(xy))
    below = path_z[0]
    for i, (x, y) in enumerate(xy):
        hit = surface.cast(float(x), float(y), float(below + reach_m))
        out[i] = below = hit[0] if hit is not None else path_z[i]
    return out


def segments_from_ground(points, ground, template=None, margin_m=None, reach_m=None, source="ground"):
    """Segments (dicts of start_m, step_length_m, step_height_m, rise_m) along the path `points` ((N, 3),
    the same space as `ground`): one per stretch of even ground under the path, its rise the ground's
    height there above the path's. Each takes its step length from the `template` segment under its
    start (the path's segments before; default 0.7 m), one step per stretch when the stretch is shorter
    (a stair tread), and its step height from there too, at least `margin_m` when given (the walk's
    clearance over a ground from the scene: GROUND_CLEARANCE_LEGS leg lengths). reach_m: geometry more
    than this above the ground just before is overhead and left out (the walk's GROUND_REACH_LEGS leg
    lengths; None: the highest surface counts)."""
    p, arc = _path(points, source)
    surface = ground_surface(ground, source)
    template = [dict(DEFAULT_SEGMENT, **t) for t in (template or [])] or [dict(DEFAULT_SEGMENT)]
    margin = 0.0 if margin_m is None else float(margin_m)
    total = float(arc[-1])
    s = np.linspace(0.0, total, max(2, int(np.ceil(total / SAMPLE_M)) + 1))
    xy = np.stack([np.interp(s, arc, p[:, 0]), np.interp(s, arc, p[:, 1])], axis=1)
    path_z = np.interp(s, arc, p[:, 2])
    rise = _march(surface, xy, path_z, reach_m) - path_z

    # Runs of even ground: [first sample, last sample, rise].
    runs = []
    for i, r in enumerate(rise):
        if runs and abs(r - runs[-1][2]) <= HEIGHT_TOLERANCE_M:
            runs[-1][1] = i
        else:
            runs.append([i, i, float(r)])
    # Short runs join their higher neighbour, shortest first, so a tread's edge does not become a step.
    def length(run):
        return s[run[1]] - s[run[0]] + SAMPLE_M

    while len(runs) > 1:
        k = min(range(len(runs)), key=lambda i: length(runs[i]))
        if length(runs[k]) >= MIN_LENGTH_M:
            break
        if k == 0:
            j = 1
        elif k == len(runs) - 1:
            j = k - 1
        else:
            j = k - 1 if runs[k - 1][2] >= runs[k + 1][2] else k + 1
        lo, hi = min(k, j), max(k, j)
        runs[lo:hi + 1] = [[runs[lo][0], runs[hi][1], max(runs[lo][2], runs[hi][2])]]

    out = []
    for k, (first, last, r) in enumerate(runs):
        start = 0.0 if k == 0 else float(0.5 * (s[first - 1] + s[first]))
        end = total if k + 1 == len(runs) else float(0.5 * (s[last] + s[last + 1]))
        t = _template_at(template, start)
        step_length = min(float(t["step_length_m"]), end - start)
        out.append({"start_m": round(start, 4), "step_length_m": round(step_length, 4),
                    "step_height_m": round(max(float(t["step_height_m"]), margin), 4), "rise_m": round(r, 4)})
    # The planner wants starts strictly increasing and before the end.
    return [seg for k, seg in enumerate(out) if k == 0 or (seg["start_m"] > out[k - 1]["start_m"]
                                                            and seg["start_m"] < total)]
