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
__all__ += ["measure_terrain", "terrain_failures", "TERRAIN_TOLERANCES"]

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


# --- Terrain: a walk on a ground from the scene (path_walk.walk(ground=...)) ---------------------------

# Sole to surface while planted, joint through the surface on any frame, and how far a swing's apex may
# fall short of the clearance margin over the highest geometry under its swept sole (metres).
TERRAIN_TOLERANCES = {"sole_m": 0.01, "penetration_m": 0.01, "margin_shortfall_m": 0.01}
# Points along a sole (heel to toe) and along a swing's chord at which the surface is read.
_SOLE_SAMPLES = 9
_CHORD_SAMPLES = 41
# The heel reaches this far behind the ankle, as a part of the ankle-to-toe length (as the walk assumes).
_HEEL_PART = 0.35


def _surface_of(ground):
    from .path_walk import PathWalkError, ground_surface

    try:
        return ground_surface(ground, "ground")
    except PathWalkError as exc:
        raise WalkCheckError(str(exc)) from None


def _surface_heights(surface, result, xy, below):
    """Surface height under each (x, y) row, at most the walk's reach above `below` (a height per row or
    one for all; higher geometry is overhead), the path's own height where the surface has none."""
    from .path_walk import ground_height, reach

    xy = np.ascontiguousarray(xy, dtype=float)
    tops = np.ascontiguousarray(np.broadcast_to(np.asarray(below, dtype=float) + reach(result), (len(xy),)))
    z = np.asarray(surface.heights(xy, tops), dtype=float)
    for i in np.flatnonzero(~np.isfinite(z)):
        z[i] = ground_height(result, [xy[i, 0], xy[i, 1], tops[i] - reach(result)], surface)
    return z


def _sole_points(ankle_ground, toe_ground, heel=True):
    """(S, 3) points from behind the heel (or from the ankle's ground point) to the toe's ground point,
    on the line through both."""
    u = np.linspace(-_HEEL_PART if heel else 0.0, 1.0, _SOLE_SAMPLES)
    return ankle_ground[None, :] + u[:, None] * (toe_ground - ankle_ground)[None, :]


def measure_terrain(joints, result, ground, planted_heights=None, scale=1.0, margin_m=None):
    """How a walk on a ground from the scene meets that ground, measured on the joint tracks (metres).

    joints, result, planted_heights, scale: as for measure. ground: the ground the walk was made on (a
    ground document, walktune.path_walk.ground_json's format, or a native GroundSurface), in the
    result's space. margin_m: the swing clearance asked over the geometry (default: the walk's,
    result["ground_surface"]["clearance_margin_m"]).

    - sole gap: while a foot is planted (its ankle or its toe on the footprint: the foot rolls from
      heel to toe), the lowest point of its sole, heel to toe, above the surface under it; 0 is a sole
      resting on the surface, negative one in it;
    - penetration: on every frame, how far an ankle or toe sinks below its planted height over the
      surface under it;
    - swing margin: per swing, the apex of the sole (ankle less its planted height) above the highest
      surface under the sole swept from the footprint it leaves to the one it lands on, against the
      margin.
    """
    if not isinstance(result, dict):
        raise WalkCheckError("result: expected the dict walktune.path_walk.walk returns")
    frame_count = result.get("frame_count")
    if not isinstance(frame_count, (int, np.integer)) or frame_count < 1:
        raise WalkCheckError("result['frame_count']: expected a positive integer, got %r" % (frame_count,))
    frame_count = int(frame_count)
    if not (isinstance(scale, (int, float)) and np.isfinite(scale) and scale > 0):
        raise WalkCheckError("scale: expected a positive number, got %r" % (scale,))
    if margin_m is None:
        margin_m = (result.get("ground_surface") or {}).get("clearance_margin_m")
    if not (isinstance(margin_m, (int, float)) and np.isfinite(margin_m) and margin_m >= 0):
        raise WalkCheckError("margin_m: expected a clearance in metres (the result has no ground_surface), got %r"
                             % (margin_m,))
    leg = result.get("leg_length_m")
    if not (isinstance(leg, (int, float)) and np.isfinite(leg) and leg > 0):
        raise WalkCheckError("result['leg_length_m']: expected the rig's leg length, got %r" % (leg,))
    surface = _surface_of(ground)
    tracks = _tracks(joints, frame_count)
    steps = _footsteps(result, frame_count)
    heights, _ = _heights(planted_heights, result, tracks, steps)

    sole = None
    for index, step in enumerate(steps):
        foot = step["foot"]
        planted = sorted({f for r in step["ranges"].values() if r is not None for f in range(r[0], r[1] + 1)})
        for frame in planted:
            a = tracks[foot, "ankle"][frame] - [0, 0, heights[foot, "ankle"]]
            t = tracks[foot, "toe"][frame] - [0, 0, heights[foot, "toe"]]
            # Ankle to toe: a heel striking toes-up reaches below the ankle's ground point.
            points = _sole_points(a, t, heel=False)
            gap = float(np.min(points[:, 2] - _surface_heights(surface, result, points[:, :2], step["ankle"][2])))
            gap *= scale
            if sole is None or abs(gap) > abs(sole["value"]):
                sole = {"value": gap, "footstep": index, "foot": foot, "frame": frame}

    penetration = None
    for foot in FEET:
        for joint in JOINTS:
            track = tracks[foot, joint][:frame_count]
            depth = (_surface_heights(surface, result, track[:, :2], track[:, 2]) + heights[foot, joint]
                     - track[:, 2]) * scale
            frame = int(np.argmax(depth))
            penetration = _worst(penetration, depth[frame], foot=foot, joint=joint, frame=frame)

    swings = []
    for index, swing in enumerate(result.get("swings") or []):
        foot = swing.get("foot") if isinstance(swing, dict) else None
        if foot not in FEET:
            raise WalkCheckError("result['swings'][%d]['foot']: expected 'L' or 'R'" % index)
        ends = []
        for key in ("from_step", "to_step", "start_frame", "end_frame"):
            value = swing.get(key)
            if not isinstance(value, (int, np.integer)):
                raise WalkCheckError("result['swings'][%d][%r]: expected an integer, got %r" % (index, key, value))
            ends.append(int(value))
        a, b, start, end = ends
        if not (0 <= a < len(steps) and 0 <= b < len(steps) and 0 <= start <= end < frame_count):
            raise WalkCheckError("result['swings'][%d]: footsteps %d-%d or frames %d-%d are outside the walk"
                                 % (index, a, b, start, end))
        sa = _sole_points(steps[a]["ankle"], steps[a]["toe"])
        sb = _sole_points(steps[b]["ankle"], steps[b]["toe"])
        u = np.linspace(0.0, 1.0, _CHORD_SAMPLES)[:, None, None]
        swept = (sa[None] * (1.0 - u) + sb[None] * u).reshape(-1, 3)
        stands = max(steps[a]["ankle"][2], steps[b]["ankle"][2])
        highest = max(float(np.max(_surface_heights(surface, result, swept[:, :2], stands))), stands)
        ankle_z = tracks[foot, "ankle"][start:end + 1, 2]
        apex = int(np.argmax(ankle_z))
        over = (ankle_z[apex] - heights[foot, "ankle"] - highest) * scale
        swings.append({"swing": index, "foot": foot, "from_step": a, "to_step": b, "highest_ground_m": highest * scale,
                       "over_m": float(over), "apex_frame": start + apex})

    return {
        "frame_count": frame_count,
        "margin_m": float(margin_m) * scale,
        "sole_gap_m": sole["value"] if sole is not None else 0.0, "sole_worst": sole,
        "penetration_m": float(max(penetration["value"], 0.0)), "penetration_worst": penetration,
        "swing_margin_shortfall_m": float(max([float(margin_m) * scale - s["over_m"] for s in swings] + [0.0])),
        "swings": swings,
    }


def terrain_failures(metrics, tolerances=None):
    """One readable line per terrain limit that `metrics` (from measure_terrain) exceeds; empty when it passes."""
    limits = dict(TERRAIN_TOLERANCES, **(tolerances or {}))
    out = []

    def where(worst):
        return ", ".join("%s %s" % (key, worst[key]) for key in ("footstep", "foot", "joint", "frame")
                         if key in worst)

    if metrics["sole_worst"] is not None and abs(metrics["sole_gap_m"]) > limits["sole_m"]:
        out.append("planted sole %.4f m %s the ground (limit %g; %s)"
                   % (abs(metrics["sole_gap_m"]), "above" if metrics["sole_gap_m"] > 0 else "into",
                      limits["sole_m"], where(metrics["sole_worst"])))
    if metrics["penetration_m"] > limits["penetration_m"]:
        out.append("joint %.4f m through the ground (limit %g; %s)"
                   % (metrics["penetration_m"], limits["penetration_m"], where(metrics["penetration_worst"])))
    for swing in metrics["swings"]:
        if metrics["margin_m"] - swing["over_m"] > limits["margin_shortfall_m"]:
            out.append("swing %d (%s, footsteps %d-%d) clears the ground under it by %.4f m, the margin is %.4f m "
                       "(limit %g)" % (swing["swing"], swing["foot"], swing["from_step"], swing["to_step"],
                                      swing["over_m"], metrics["margin_m"], limits["margin_shortfall_m"]))
    return out
