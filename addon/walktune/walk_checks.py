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


# --- Start and stop -------------------------------------------------------------------------------
#
# A walk that starts from standing and stops standing (walktune.path_walk.walk(start="standing",
# end="standing"), the default) is measured on its first and last frames:
# - planted: each ankle's distance to its footprint (lifted by its planted height); the first frame
#   stands on footprints 0 and 1, the last on the last two;
# - side by side: the two footprints' arc positions along the path differ by at most ``arc_gap_m`` and
#   their headings by at most ``heading_gap_deg`` (neither foot ahead of the other, both facing the
#   same way);
# - pelvis over the feet: the pelvis joint's horizontal distance to the midpoint of the two footprints;
# - at rest: every joint's speed between the first two (last two) frames.

__all__ += ["END_TOLERANCES", "measure_ends", "end_failures"]

END_TOLERANCES = {"planted_m": 0.01, "arc_gap_m": 0.03, "heading_gap_deg": 5.0, "pelvis_offset_m": 0.03,
                  "joint_speed_m_s": 0.05}


def _end_footprint(result, index, where):
    steps = result.get("footsteps")
    try:
        step = steps[index]
        position = _point(step["position"], "%s['position']" % where)
        foot = step["foot"]
        arc, heading = float(step["arc_m"]), float(step["heading_rad"])
    except (TypeError, KeyError, IndexError, ValueError) as exc:
        raise WalkCheckError("%s: expected a footstep with foot, position, arc_m and heading_rad (%s)"
                             % (where, exc)) from None
    if foot not in FEET:
        raise WalkCheckError("%s['foot']: expected 'L' or 'R', got %r" % (where, foot))
    return {"foot": foot, "position": position, "arc_m": arc, "heading_rad": heading}


def measure_ends(positions, result, pelvis, ankles, planted_heights=None, scale=1.0):
    """First- and last-frame metrics (metres, m/s, degrees) of the walk `result` on the joint positions.

    positions: (F, J, 3), every joint of the rig on every walk frame (F >= 2, frame i = walk frame i).
    pelvis: index of the pelvis joint in J; ankles: {"L": index, "R": index} of the ankle joints.
    planted_heights: the ankles' planted height, a number, [L, R] or {"L", "R"} in the result's space, or
        None for the result's ankle_height_m.
    Returns {"start": {...}, "end": {...}}, each with frame, footsteps, planted_m, arc_gap_m,
    heading_gap_deg, pelvis_offset_m, joint_speed_m_s and the joint of that speed.
    """
    if not isinstance(result, dict):
        raise WalkCheckError("result: expected the dict walktune.path_walk.walk returns")
    p = np.asarray(positions, dtype=float)
    if p.ndim != 3 or p.shape[2] != 3 or p.shape[0] < 2:
        raise WalkCheckError("positions: expected shape (frames >= 2, joints, 3), got %s" % (p.shape,))
    if not np.isfinite(p).all():
        raise WalkCheckError("positions: every coordinate must be finite")
    frames, joint_count = p.shape[0], p.shape[1]
    if not (isinstance(scale, (int, float)) and np.isfinite(scale) and scale > 0):
        raise WalkCheckError("scale: expected a positive number, got %r" % (scale,))
    fps = result.get("fps")
    if not (isinstance(fps, (int, float)) and np.isfinite(fps) and fps > 0):
        raise WalkCheckError("result['fps']: expected a positive number, got %r" % (fps,))
    frame_count = result.get("frame_count")
    if not isinstance(frame_count, (int, np.integer)) or not 2 <= frame_count <= frames:
        raise WalkCheckError("result['frame_count']: expected an integer in [2, %d] (the frames of positions), "
                             "got %r" % (frames, frame_count))

    def joint(value, where):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 0 <= value < joint_count:
            raise WalkCheckError("%s: expected a joint index in [0, %d), got %r" % (where, joint_count, value))
        return int(value)

    pelvis = joint(pelvis, "pelvis")
    if not isinstance(ankles, dict):
        raise WalkCheckError("ankles: expected {'L': index, 'R': index}, got %s" % type(ankles).__name__)
    ankle = {foot: joint(ankles.get(foot), "ankles[%r]" % foot) for foot in FEET}
    heights = _per_side(planted_heights if planted_heights is not None else result.get("ankle_height_m"),
                        "planted_heights" if planted_heights is not None else "result['ankle_height_m']")
    steps = result.get("footsteps")
    if not isinstance(steps, list) or len(steps) < 2:
        raise WalkCheckError("result['footsteps']: expected a list of at least two footsteps")

    out = {}
    last = int(frame_count) - 1
    ends = (("start", 0, 1, (0, 1)), ("end", last, last - 1, (len(steps) - 2, len(steps) - 1)))
    for name, frame, neighbour, pair in ends:
        a, b = (_end_footprint(result, k, "result['footsteps'][%d]" % k) for k in pair)
        if a["foot"] == b["foot"]:
            raise WalkCheckError("result['footsteps'][%d] and [%d]: both are %s feet" % (pair[0], pair[1], a["foot"]))
        planted = 0.0
        for f in (a, b):
            target = f["position"] + (0.0, 0.0, heights[f["foot"]])
            planted = max(planted, float(np.linalg.norm(p[frame, ankle[f["foot"]]] - target)) * scale)
        middle = 0.5 * (a["position"] + b["position"])
        heading_gap = np.degrees(abs(np.arctan2(np.sin(a["heading_rad"] - b["heading_rad"]),
                                                np.cos(a["heading_rad"] - b["heading_rad"]))))
        speeds = np.linalg.norm(p[frame] - p[neighbour], axis=1) * scale * fps
        fastest = int(np.argmax(speeds))
        out[name] = {
            "frame": frame, "footsteps": list(pair), "planted_m": planted,
            "arc_gap_m": abs(a["arc_m"] - b["arc_m"]) * scale, "heading_gap_deg": float(heading_gap),
            "pelvis_offset_m": float(np.linalg.norm(p[frame, pelvis, :2] - middle[:2])) * scale,
            "joint_speed_m_s": float(speeds[fastest]), "fastest_joint": fastest,
        }
    return out


def end_failures(metrics, tolerances=None):
    """One readable line per limit of END_TOLERANCES that measure_ends' `metrics` exceed; empty when both
    ends stand at rest."""
    limits = dict(END_TOLERANCES, **(tolerances or {}))
    text = {"planted_m": "an ankle %.4f m from its footprint", "arc_gap_m": "the feet %.4f m apart along the path",
            "heading_gap_deg": "the feet %.2f degrees apart in heading",
            "pelvis_offset_m": "the pelvis %.4f m from over the feet's midpoint",
            "joint_speed_m_s": "a joint moving at %.4f m/s"}
    out = []
    for name in ("start", "end"):
        m = metrics[name]
        for key, phrase in text.items():
            if m[key] > limits[key]:
                extra = " (joint %d)" % m["fastest_joint"] if key == "joint_speed_m_s" else ""
                out.append("%s (frame %d): %s%s (limit %g)" % (name, m["frame"], phrase % m[key], extra, limits[key]))
    return out
