"""Acceptance metrics of a walk along a path, measured on joint positions rather than planner numbers.

Given the per-frame positions of the left and right ankle and toe joints of a walk (read from a baked
rig, or from the walk clip itself) and the result dict of ``walktune.path_walk.walk``, ``measure``
returns how far the feet stray from what was planned:

- planted distance: while a joint is planted on a footprint (its ``ankle_planted`` / ``toe_planted``
  range), its distance to the footprint lifted by the joint's planted height;
- stance slide: how far a planted joint moves from where it was on the first frame of its range;
- swing clearance: per swing, the apex of the swing ankle above its planted height over the higher of
  the two footprints it leaves and reaches, against the ``clearance_m`` the segment asks for;
- ground penetration: on every frame, how far an ankle or toe sinks below its planted height over the
  ground under it (``walktune.path_walk.ground_height``: the path's z plus the segments' rise).

A joint's planted height is its height above the ground while planted (the ankle stands higher than
the toe). They are taken, per side, from the walk result (``ankle_height_m``, ``toe_height_m``: [L, R])
or from ``planted_heights``; without either, each is estimated as the median over all planted frames,
which leaves out only an offset common to every footprint.

A footprint's ``ankle_planted`` or ``toe_planted`` range may be empty ([]): that joint is not planted
on it within the walk (the trailing foot before the first step, the last footprint).

Positions must be in the space of the walk result (the armature space of the rig the walk was made
for); ``scale`` converts lengths of that space to metres (the rig's uniform world scale). Frame i of
the arrays is frame i of the walk clip. bpy-free.
"""

import numpy as np

__all__ = ["WalkCheckError", "measure", "failures", "FEET", "JOINTS", "TOLERANCES"]
__all__ += ["measure_footprints", "footprint_failures"]

FEET = ("L", "R")
JOINTS = ("ankle", "toe")

# The acceptance limits of the path walk (metres): planted joint to footprint, stance slide, swing
# clearance shortfall below the requested step height, ground penetration.
TOLERANCES = {"planted_m": 0.01, "slide_m": 0.005, "clearance_m": 0.01, "penetration_m": 0.01}


class WalkCheckError(ValueError):
    """The joint tracks or the walk result do not fit together; the message names the field."""


def _tracks(joints, frame_count):
    """The (F, 3) float arrays of joints[foot][joint], validated."""
    if not isinstance(joints, dict):
        raise WalkCheckError("joints: expected {'L': {'ankle': ..., 'toe': ...}, 'R': {...}}, got %s"
                             % type(joints).__name__)
    out = {}
    for foot in FEET:
        per_foot = joints.get(foot)
        if not isinstance(per_foot, dict):
            raise WalkCheckError("joints[%r]: missing or not a dict of 'ankle' and 'toe' tracks" % foot)
        for joint in JOINTS:
            if joint not in per_foot:
                raise WalkCheckError("joints[%r][%r]: missing" % (foot, joint))
            track = np.asarray(per_foot[joint], dtype=float)
            if track.ndim != 2 or track.shape[1] != 3:
                raise WalkCheckError("joints[%r][%r]: expected shape (frames, 3), got %s"
                                     % (foot, joint, track.shape))
            if track.shape[0] < frame_count:
                raise WalkCheckError("joints[%r][%r]: %d frames, the walk has %d"
                                     % (foot, joint, track.shape[0], frame_count))
            if not np.all(np.isfinite(track)):
                raise WalkCheckError("joints[%r][%r]: holds NaN or infinite values" % (foot, joint))
            out[foot, joint] = track
    return out


def _frame_range(step, key, index, frame_count):
    value = step.get(key)
    if isinstance(value, (list, tuple)) and len(value) == 0:
        return None
    if (not isinstance(value, (list, tuple)) or len(value) != 2
            or not all(isinstance(v, (int, np.integer)) for v in value)):
        raise WalkCheckError("result['footsteps'][%d][%r]: expected [first, last] frames or [], got %r"
                             % (index, key, value))
    first, last = int(value[0]), int(value[1])
    if not 0 <= first <= last < frame_count:
        raise WalkCheckError("result['footsteps'][%d][%r]: %r is outside frames 0-%d of the walk"
                             % (index, key, value, frame_count - 1))
    return first, last


def _point(value, where):
    point = np.asarray(value, dtype=float) if value is not None else None
    if point is None or point.shape != (3,) or not np.all(np.isfinite(point)):
        raise WalkCheckError("%s: expected [x, y, z], got %r" % (where, value))
    return point


def _footsteps(result, frame_count):
    steps = result.get("footsteps")
    if not isinstance(steps, list) or not steps:
        raise WalkCheckError("result['footsteps']: missing or empty")
    out = []
    for index, step in enumerate(steps):
        if not isinstance(step, dict) or step.get("foot") not in FEET:
            raise WalkCheckError("result['footsteps'][%d]['foot']: expected 'L' or 'R'" % index)
        out.append({
            "foot": step["foot"],
            "ankle": _point(step.get("position"), "result['footsteps'][%d]['position']" % index),
            "toe": _point(step.get("toe_position"), "result['footsteps'][%d]['toe_position']" % index),
            "ranges": {"ankle": _frame_range(step, "ankle_planted", index, frame_count),
                       "toe": _frame_range(step, "toe_planted", index, frame_count)},
        })
    return out


def _estimate_heights(tracks, steps):
    heights = {}
    for joint in JOINTS:
        lifts = [tracks[step["foot"], joint][r[0]:r[1] + 1, 2] - step[joint][2]
                 for step in steps for r in [step["ranges"][joint]] if r is not None]
        if not lifts:
            raise WalkCheckError("result['footsteps']: no footprint plants the %s" % joint)
        value = float(np.median(np.concatenate(lifts)))
        for foot in FEET:
            heights[foot, joint] = value
    return heights


def _per_side(value, where):
    """{"L": h, "R": h} from a number, an [L, R] pair or a {"L", "R"} dict."""
    if isinstance(value, dict):
        pair = [value.get(foot) for foot in FEET]
    elif isinstance(value, (list, tuple)):
        pair = list(value)
    else:
        pair = [value, value]
    if len(pair) != 2 or not all(isinstance(v, (int, float, np.floating)) and np.isfinite(v) for v in pair):
        raise WalkCheckError("%s: expected a height, [left, right] or {'L', 'R'} in metres, got %r" % (where, value))
    return dict(zip(FEET, (float(v) for v in pair)))


def _heights(planted_heights, result, tracks, steps):
    """(heights {(foot, joint): h}, where they came from)."""
    if planted_heights is not None:
        source, where = planted_heights, "planted_heights[%r]"
    elif all("%s_height_m" % joint in result for joint in JOINTS):
        source, where = {joint: result["%s_height_m" % joint] for joint in JOINTS}, "result['%s_height_m']"
    else:
        return _estimate_heights(tracks, steps), "estimated"
    heights = {}
    for joint in JOINTS:
        if joint not in source:
            raise WalkCheckError("planted_heights: missing %r" % joint)
        for foot, value in _per_side(source[joint], where % joint).items():
            heights[foot, joint] = value
    return heights, "given" if planted_heights is not None else "result"


def _worst(current, value, **where):
    if current is None or value > current["value"]:
        return {"value": float(value), **where}
    return current


def measure(joints, result, planted_heights=None, scale=1.0, ground_height=None):
    """The acceptance metrics (metres) of the joint tracks `joints` against the walk `result`.

    joints: {"L": {"ankle": (F, 3), "toe": (F, 3)}, "R": {...}}, F >= result["frame_count"].
    planted_heights: {"ankle": h, "toe": h} in the result's space (each h a number, [L, R] or
        {"L", "R"}), or None for the result's ankle_height_m / toe_height_m (estimated without them).
    ground_height: f(result, xyz) -> ground z under xyz; defaults to walktune.path_walk.ground_height.
    Returns a dict of maxima, each with where it happened, plus the per-swing clearances.
    """
    if not isinstance(result, dict):
        raise WalkCheckError("result: expected the dict walktune.path_walk.walk returns")
    frame_count = result.get("frame_count")
    if not isinstance(frame_count, (int, np.integer)) or frame_count < 1:
        raise WalkCheckError("result['frame_count']: expected a positive integer, got %r" % (frame_count,))
    frame_count = int(frame_count)
    if not (isinstance(scale, (int, float)) and np.isfinite(scale) and scale > 0):
        raise WalkCheckError("scale: expected a positive number, got %r" % (scale,))
    if ground_height is None:
        from .path_walk import ground_height
    tracks = _tracks(joints, frame_count)
    steps = _footsteps(result, frame_count)
    heights, heights_source = _heights(planted_heights, result, tracks, steps)

    planted = slide = None
    for index, step in enumerate(steps):
        for joint in JOINTS:
            if step["ranges"][joint] is None:
                continue
            first, last = step["ranges"][joint]
            track = tracks[step["foot"], joint][first:last + 1]
            target = step[joint] + (0.0, 0.0, heights[step["foot"], joint])
            distances = np.linalg.norm(track - target, axis=1) * scale
            at = int(np.argmax(distances))
            planted = _worst(planted, distances[at], footstep=index, foot=step["foot"], joint=joint,
                             frame=first + at)
            moves = np.linalg.norm(track - track[0], axis=1) * scale
            at = int(np.argmax(moves))
            slide = _worst(slide, moves[at], footstep=index, foot=step["foot"], joint=joint, frame=first + at)

    if planted is None:
        raise WalkCheckError("result['footsteps']: no footprint has a planted frame range")

    swings = []
    for index, swing in enumerate(result.get("swings") or []):
        foot = swing.get("foot")
        if foot not in FEET:
            raise WalkCheckError("result['swings'][%d]['foot']: expected 'L' or 'R'" % index)
        start, end = swing.get("start_frame"), swing.get("end_frame")
        if not (isinstance(start, (int, np.integer)) and isinstance(end, (int, np.integer))
                and 0 <= start <= end < frame_count):
            raise WalkCheckError("result['swings'][%d]: frames %r-%r are outside the walk's 0-%d"
                                 % (index, start, end, frame_count - 1))
        grounds = []
        for key in ("from_step", "to_step"):
            k = swing.get(key)
            if k is None:
                continue
            if not isinstance(k, (int, np.integer)) or not 0 <= k < len(steps):
                raise WalkCheckError("result['swings'][%d][%r]: %r is not a footstep index" % (index, key, k))
            grounds.append(steps[k]["ankle"][2])
        if not grounds:
            raise WalkCheckError("result['swings'][%d]: neither from_step nor to_step is given" % index)
        requested = swing.get("clearance_m")
        if not isinstance(requested, (int, float)) or not np.isfinite(requested):
            raise WalkCheckError("result['swings'][%d]['clearance_m']: expected a number" % index)
        ankle_z = tracks[foot, "ankle"][int(start):int(end) + 1, 2]
        apex = int(np.argmax(ankle_z))
        achieved = (ankle_z[apex] - heights[foot, "ankle"] - max(grounds)) * scale
        swings.append({"swing": index, "foot": foot, "segment": swing.get("segment"),
                       "requested_m": float(requested) * scale, "achieved_m": float(achieved),
                       "apex_frame": int(start) + apex})

    penetration = None
    for foot in FEET:
        for joint in JOINTS:
            track = tracks[foot, joint]
            for frame in range(frame_count):
                ground = float(ground_height(result, track[frame]))
                depth = (ground + heights[foot, joint] - track[frame, 2]) * scale
                penetration = _worst(penetration, depth, foot=foot, joint=joint, frame=frame)

    shortfall = max((s["requested_m"] - s["achieved_m"] for s in swings), default=0.0)
    error = max((abs(s["requested_m"] - s["achieved_m"]) for s in swings), default=0.0)
    return {
        "frame_count": frame_count,
        "planted_heights_m": {foot: {joint: heights[foot, joint] * scale for joint in JOINTS} for foot in FEET},
        "planted_heights_source": heights_source,
        "planted_distance_m": planted["value"], "planted_worst": planted,
        "stance_slide_m": slide["value"], "slide_worst": slide,
        "swing_clearance_shortfall_m": float(max(shortfall, 0.0)),
        "swing_clearance_error_m": float(error),
        "swings": swings,
        "ground_penetration_m": float(max(penetration["value"], 0.0)), "penetration_worst": penetration,
    }


def failures(metrics, tolerances=None):
    """One readable line per acceptance limit that `metrics` (from measure) exceeds; empty when it passes."""
    limits = dict(TOLERANCES, **(tolerances or {}))
    out = []

    def where(worst):
        return ", ".join("%s %s" % (key, worst[key]) for key in ("footstep", "foot", "joint", "frame")
                         if key in worst)

    if metrics["planted_distance_m"] > limits["planted_m"]:
        out.append("planted joint %.4f m from its footprint (limit %g; %s)"
                   % (metrics["planted_distance_m"], limits["planted_m"], where(metrics["planted_worst"])))
    if metrics["stance_slide_m"] > limits["slide_m"]:
        out.append("stance slide %.4f m (limit %g; %s)"
                   % (metrics["stance_slide_m"], limits["slide_m"], where(metrics["slide_worst"])))
    for swing in metrics["swings"]:
        if swing["requested_m"] - swing["achieved_m"] > limits["clearance_m"]:
            out.append("swing %d (%s, segment %s) clears %.4f m, the segment asks for %.4f m (limit %g)"
                       % (swing["swing"], swing["foot"], swing["segment"], swing["achieved_m"],
                          swing["requested_m"], limits["clearance_m"]))
    if metrics["ground_penetration_m"] > limits["penetration_m"]:
        out.append("joint %.4f m through the ground (limit %g; %s)"
                   % (metrics["ground_penetration_m"], limits["penetration_m"],
                      where(metrics["penetration_worst"])))
    return out


# --- Footprints of a turning walk: heading change per step, soles apart -----------------------------
#
# measure_footprints(result) reads only the plan (a plan() or walk() result, or the plan a bake
# stored): each footprint's position (the ground point under the ankle) and heading, and the sole
# rectangles of result["sole_m"] (per foot: heel_m behind the ankle, front_m ahead of it, beyond the
# toes, half_width_m to each side). The turn limit (result["max_turn_deg"]) applies to successive
# footprints, left to right; the same foot's change from one of its footprints to its next is
# reported too (up to twice the limit).


def _heading_rad(step, index):
    value = step.get("heading_rad")
    if not isinstance(value, (int, float, np.floating)) or not np.isfinite(value):
        raise WalkCheckError("result['footsteps'][%d]['heading_rad']: expected a number, got %r" % (index, value))
    return float(value)


def _wrapped(angle):
    """angle wrapped into (-pi, pi]."""
    return float(-((-angle + np.pi) % (2.0 * np.pi) - np.pi))


def _soles(result, sole):
    source = sole if sole is not None else result.get("sole_m")
    where = "sole" if sole is not None else "result['sole_m']"
    if not isinstance(source, dict):
        raise WalkCheckError("%s: expected {'L': {'heel_m', 'front_m', 'half_width_m'}, 'R': {...}}, got %r"
                             % (where, source))
    out = {}
    for foot in FEET:
        per_foot = source.get(foot)
        if not isinstance(per_foot, dict):
            raise WalkCheckError("%s[%r]: missing or not a dict" % (where, foot))
        values = []
        for key in ("heel_m", "front_m", "half_width_m"):
            value = per_foot.get(key)
            if not isinstance(value, (int, float, np.floating)) or not np.isfinite(value) or value < 0:
                raise WalkCheckError("%s[%r][%r]: expected a length >= 0 in metres, got %r"
                                     % (where, foot, key, value))
            values.append(float(value))
        out[foot] = values
    return out


def _sole_corners(position, heading, sole):
    heel, front, half = sole
    forward = np.array([-np.sin(heading), np.cos(heading)])
    left = np.array([-np.cos(heading), -np.sin(heading)])
    p = np.asarray(position[:2], dtype=float)
    return np.array([p - heel * forward + half * left, p + front * forward + half * left,
                     p + front * forward - half * left, p - heel * forward - half * left])


def _overlap_depth(a, b):
    """How far two convex polygons overlap: the smallest overlap of their projections on the edge
    normals of either (0 when an axis separates them)."""
    depth = np.inf
    for poly in (a, b):
        for i in range(len(poly)):
            edge = poly[(i + 1) % len(poly)] - poly[i]
            axis = np.array([-edge[1], edge[0]]) / np.linalg.norm(edge)
            pa, pb = a @ axis, b @ axis
            depth = min(depth, min(pa.max(), pb.max()) - max(pa.min(), pb.min()))
            if depth <= 0:
                return 0.0
    return float(depth)


def measure_footprints(result, sole=None):
    """Heading changes and sole clearances of the footprints of `result` (metres, degrees).

    sole: {"L": {"heel_m", "front_m", "half_width_m"}, "R": ...} (default: result["sole_m"]).
    Returns the largest heading change between successive footprints (``max_turn_deg``, with the
    footprint it lands on, against ``limit_deg`` = result["max_turn_deg"] when given) and between
    successive footprints of the same foot (``max_turn_same_foot_deg``); ``sole_overlap_m``, the
    deepest overlap of two successive footprints' sole rectangles; ``crossing_m``, how far the inner
    foot of a turn (the left one turning left; both walking straight) reaches past the line of the
    other footprint (through its ankle along its heading); ``turning_steps`` as the plan gives it.
    """
    if not isinstance(result, dict):
        raise WalkCheckError("result: expected the dict walktune.path_walk.plan or walk returns")
    steps = result.get("footsteps")
    if not isinstance(steps, list) or len(steps) < 2:
        raise WalkCheckError("result['footsteps']: expected a list of at least two footprints")
    soles = _soles(result, sole)
    prints = []
    for index, step in enumerate(steps):
        if not isinstance(step, dict) or step.get("foot") not in FEET:
            raise WalkCheckError("result['footsteps'][%d]['foot']: expected 'L' or 'R'" % index)
        position = _point(step.get("position"), "result['footsteps'][%d]['position']" % index)
        heading = _heading_rad(step, index)
        prints.append((step["foot"], position, heading, _sole_corners(position, heading, soles[step["foot"]])))

    turn = {"value": 0.0, "footstep": 1}
    same = {"value": 0.0, "footstep": 2}
    overlap = {"value": 0.0, "footstep": 1}
    crossing = {"value": 0.0, "footstep": 1}
    for k in range(1, len(prints)):
        (foot_a, pos_a, head_a, sole_a), (foot_b, pos_b, head_b, sole_b) = prints[k - 1], prints[k]
        change = _wrapped(head_b - head_a)
        if abs(change) > turn["value"]:
            turn = {"value": abs(change), "footstep": k}
        if k >= 2 and abs(_wrapped(head_b - prints[k - 2][2])) > same["value"]:
            same = {"value": abs(_wrapped(head_b - prints[k - 2][2])), "footstep": k}
        depth = _overlap_depth(sole_a, sole_b)
        if depth > overlap["value"]:
            overlap = {"value": depth, "footstep": k}
        if foot_a == foot_b:
            continue
        left, right = ((pos_a, head_a, sole_a), (pos_b, head_b, sole_b)) if foot_a == "L" else \
            ((pos_b, head_b, sole_b), (pos_a, head_a, sole_a))
        pairs = []
        if change >= 0:  # Turning left: the left foot is the inner one.
            pairs.append((left[2], right, 1.0))
        if change <= 0:
            pairs.append((right[2], left, -1.0))
        for corners, (outer_pos, outer_head, _), side in pairs:
            outer_left = np.array([-np.cos(outer_head), -np.sin(outer_head)])
            beyond = float(np.max(-side * ((corners - outer_pos[:2]) @ outer_left)))
            if beyond > crossing["value"]:
                crossing = {"value": beyond, "footstep": k}
    limit = result.get("max_turn_deg")
    return {
        "footprints": len(prints),
        "max_turn_deg": float(np.degrees(turn["value"])), "turn_worst": {"footstep": turn["footstep"]},
        "max_turn_same_foot_deg": float(np.degrees(same["value"])), "same_foot_worst": {"footstep": same["footstep"]},
        "limit_deg": float(limit) if isinstance(limit, (int, float)) else None,
        "sole_overlap_m": overlap["value"], "overlap_worst": {"footstep": overlap["footstep"]},
        "crossing_m": crossing["value"], "crossing_worst": {"footstep": crossing["footstep"]},
        "turning_steps": result.get("turning_steps"),
    }


def footprint_failures(metrics, limit_deg=None):
    """One line per footprint check `metrics` (from measure_footprints) fails: a heading change above
    the limit (limit_deg, default the plan's), overlapping soles, an inner foot past the outer's line."""
    limit = limit_deg if limit_deg is not None else metrics.get("limit_deg")
    out = []
    if limit is not None and metrics["max_turn_deg"] > limit + 1e-6:
        out.append("heading changes by %.2f degrees from footprint %d to %d (limit %g)"
                   % (metrics["max_turn_deg"], metrics["turn_worst"]["footstep"] - 1,
                      metrics["turn_worst"]["footstep"], limit))
    if metrics["sole_overlap_m"] > 0.0:
        out.append("soles of footprints %d and %d overlap by %.4f m"
                   % (metrics["overlap_worst"]["footstep"] - 1, metrics["overlap_worst"]["footstep"],
                      metrics["sole_overlap_m"]))
    if metrics["crossing_m"] > 0.0:
        out.append("the inner sole reaches %.4f m past the other foot's line (footprints %d and %d)"
                   % (metrics["crossing_m"], metrics["crossing_worst"]["footstep"] - 1,
                      metrics["crossing_worst"]["footstep"]))
    return out
