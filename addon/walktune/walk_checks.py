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

import os

import numpy as np

__all__ = ["WalkCheckError", "measure", "failures", "FEET", "JOINTS", "TOLERANCES"]
__all__ += ["measure_footprints", "footprint_failures"]
__all__ += ["measure_terrain", "terrain_failures", "TERRAIN_TOLERANCES"]

FEET = ("L", "R")
JOINTS = ("ankle", "toe")

# The acceptance limits of the path walk (metres): planted joint to footprint, stance slide, swing
# clearance shortfall below the requested step height, ground penetration.
TOLERANCES = {"planted_m": 0.01, "slide_m": 0.005, "clearance_m": 0.01, "penetration_m": 0.01}


class WalkCheckError(ValueError):
    """The joint tracks or the walk result do not fit together; the message names the field."""


def _scale(scale):
    if isinstance(scale, bool) or not isinstance(scale, (int, float, np.floating)) or not np.isfinite(scale) \
            or scale <= 0:
        raise WalkCheckError("scale: expected a positive number, got %r" % (scale,))
    return float(scale)


def _frame_count(result):
    """result['frame_count'] of a walk result, validated; the result itself must be a dict."""
    if not isinstance(result, dict):
        raise WalkCheckError("result: expected the dict walktune.path_walk.walk returns")
    frame_count = result.get("frame_count")
    if isinstance(frame_count, bool) or not isinstance(frame_count, (int, np.integer)) or frame_count < 1:
        raise WalkCheckError("result['frame_count']: expected a positive integer, got %r" % (frame_count,))
    return int(frame_count)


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
    frame_count = _frame_count(result)
    scale = _scale(scale)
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


def worst_place(worst):
    """Where a worst case (a metrics' ``*_worst`` dict) was found, as a failure line says it:
    "footstep 3, foot L, joint toe, frame 41" (the keys it has, in that order)."""
    return ", ".join("%s %s" % (key, worst[key]) for key in ("footstep", "foot", "joint", "frame") if key in worst)


def failures(metrics, tolerances=None):
    """One readable line per acceptance limit that `metrics` (from measure) exceeds; empty when it passes."""
    limits = dict(TOLERANCES, **(tolerances or {}))
    out = []
    if metrics["planted_distance_m"] > limits["planted_m"]:
        out.append("planted joint %.4f m from its footprint (limit %g; %s)"
                   % (metrics["planted_distance_m"], limits["planted_m"], worst_place(metrics["planted_worst"])))
    if metrics["stance_slide_m"] > limits["slide_m"]:
        out.append("stance slide %.4f m (limit %g; %s)"
                   % (metrics["stance_slide_m"], limits["slide_m"], worst_place(metrics["slide_worst"])))
    for swing in metrics["swings"]:
        if swing["requested_m"] - swing["achieved_m"] > limits["clearance_m"]:
            out.append("swing %d (%s, segment %s) clears %.4f m, the segment asks for %.4f m (limit %g)"
                       % (swing["swing"], swing["foot"], swing["segment"], swing["achieved_m"],
                          swing["requested_m"], limits["clearance_m"]))
    if metrics["ground_penetration_m"] > limits["penetration_m"]:
        out.append("joint %.4f m through the ground (limit %g; %s)"
                   % (metrics["ground_penetration_m"], limits["penetration_m"],
                      worst_place(metrics["penetration_worst"])))
    return out


# --- Smoothness: peak joint accelerations against MoCap at the same speed, velocity jumps ----------
#
# Accelerations come from positions, where a 1 mm jitter at 30 fps is already ~2 m/s^2. Walk and
# MoCap are therefore measured the same way: at the walk's frame rate (a clip's FK positions are
# resampled by linear interpolation at the walk's frame times), with the second difference taken over
# two frame intervals, (p[f+2] - 2 p[f] + p[f-2]) / (2 dt)^2, which is the plain second difference of
# positions smoothed once by [1, 2, 1] / 4. That light filter takes out the capture's frame-to-frame
# jitter (at 30 fps it halves what passes at 7.5 Hz, the walk's accelerations lie well below) and
# leaves a step's worth of change; a walk's one-frame kink shows at half its one-frame value, in both.

SMOOTHNESS_ROLES = ("pelvis", "hips", "knees", "ankles", "toes", "shoulders", "elbows", "wrists", "head")
# The targets: peak acceleration at most 1.5x MoCap's, no velocity jump over 0.5 m/s.
SMOOTHNESS_LIMITS = {"acceleration_ratio": 1.5, "velocity_jump_mps": 0.5}
# How many MoCap clips, those nearest the walk's speed, make the reference (their median per role,
# so one clip with a capture glitch does not set it).
NEAREST_CLIPS = 5
_LIMB_ROLE = {"hips": "hip", "knees": "knee", "ankles": "ankle", "toes": "toe", "shoulders": "shoulder",
              "elbows": "elbow", "wrists": "wrist"}

__all__ += ["SMOOTHNESS_ROLES", "SMOOTHNESS_LIMITS", "NEAREST_CLIPS", "role_joints", "walking_speed",
            "peak_accelerations", "velocity_jumps", "mocap_reference", "measure_smoothness",
            "smoothness_failures"]


def _joint_index(value, where, joint_count):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise WalkCheckError("%s: expected a joint index, got %r" % (where, value))
    if not -1 <= value < joint_count:
        raise WalkCheckError("%s: joint %d is outside the %d joints of the positions" % (where, value, joint_count))
    return int(value)


def role_joints(roles, joint_count):
    """{role: [(label, joint index)]} for the SMOOTHNESS_ROLES the role map `roles` (a
    `_native.map_roles` result) has joints for; a role it lacks on both sides is left out."""
    if not isinstance(roles, dict):
        raise WalkCheckError("roles: expected the dict _native.map_roles returns, got %s" % type(roles).__name__)
    out = {}
    for role in SMOOTHNESS_ROLES:
        if role in ("pelvis", "head"):
            if role not in roles:
                raise WalkCheckError("roles[%r]: missing" % role)
            joints = [(role, _joint_index(roles[role], "roles[%r]" % role, joint_count))]
        else:
            joints = []
            for side in ("left", "right"):
                limb = roles.get(side)
                if not isinstance(limb, dict) or _LIMB_ROLE[role] not in limb:
                    raise WalkCheckError("roles[%r][%r]: missing" % (side, _LIMB_ROLE[role]))
                where = "roles[%r][%r]" % (side, _LIMB_ROLE[role])
                joints.append(("%s %s" % (side, _LIMB_ROLE[role]), _joint_index(limb[_LIMB_ROLE[role]], where,
                                                                                 joint_count)))
        joints = [(label, index) for label, index in joints if index >= 0]
        if joints:
            out[role] = joints
    if "pelvis" not in out:
        raise WalkCheckError("roles['pelvis']: the role map has no pelvis joint")
    return out


def _positions(positions, frame_count=None):
    try:
        p = np.asarray(positions, dtype=float)
    except (TypeError, ValueError):
        raise WalkCheckError("positions: expected a (frames, joints, 3) array of numbers") from None
    if p.ndim != 3 or p.shape[2] != 3:
        raise WalkCheckError("positions: expected shape (frames, joints, 3), got %s" % (p.shape,))
    if frame_count is not None:
        if p.shape[0] < frame_count:
            raise WalkCheckError("positions: %d frames, the walk has %d" % (p.shape[0], frame_count))
        p = p[:frame_count]
    if p.shape[0] < 5:
        raise WalkCheckError("positions: %d frames; at least 5 are needed for an acceleration" % p.shape[0])
    if not np.all(np.isfinite(p)):
        raise WalkCheckError("positions: holds NaN or infinite values")
    return p


def _fps(fps):
    if isinstance(fps, bool) or not isinstance(fps, (int, float, np.floating)) or not np.isfinite(fps) or fps <= 0:
        raise WalkCheckError("fps: expected a positive frame rate, got %r" % (fps,))
    return float(fps)


def walking_speed(pelvis, fps):
    """Walking speed (m/s) of a (frames, 3) pelvis track: the median over frames of the horizontal
    distance it covers in the second centred there. A second spans about a stride, so the sway within
    a stride averages out, and the median is the pace walked, not lowered by a start, a stop or a hold."""
    pelvis = np.asarray(pelvis, dtype=float)[:, :2]
    half = max(1, int(round(0.5 * fps)))
    if pelvis.shape[0] <= 2 * half:
        return float(np.linalg.norm(pelvis[-1] - pelvis[0]) * fps / max(1, pelvis.shape[0] - 1))
    chords = np.linalg.norm(pelvis[2 * half:] - pelvis[:-2 * half], axis=1)
    return float(np.median(chords) * fps / (2 * half))


def peak_accelerations(positions, fps, roles, scale=1.0):
    """{role: {"value" (m/s^2), "joint", "frame"}}: per role the largest acceleration of its joints over
    the frames of `positions` (F, J, 3), measured as the section's comment says."""
    p = _positions(positions) * _scale(scale)
    return _role_peaks(_accelerations(p, _fps(fps)), role_joints(roles, p.shape[1]))


def _accelerations(p, fps):
    """(F - 4, J): the acceleration of each joint at frames 2 .. F - 3 of positions p (F, J, 3), metres."""
    return np.linalg.norm(p[4:] - 2.0 * p[2:-2] + p[:-4], axis=2) * (0.5 * fps) ** 2


def _role_peaks(accel, joints, first=0, last=None):
    """peak_accelerations' result from _accelerations' `accel`, over frames first .. last (inclusive,
    each within 2 .. F - 3; default all of them)."""
    lo = max(first, 2) - 2
    hi = accel.shape[0] if last is None else last - 1
    out = {}
    for role, members in joints.items():
        block = accel[lo:hi, [index for _, index in members]]
        frame, column = np.unravel_index(int(np.argmax(block)), block.shape)
        out[role] = {"value": float(block[frame, column]), "joint": members[column][0], "frame": lo + int(frame) + 2}
    return out



def velocity_jumps(positions, fps):
    """(F, J) velocity jumps (m/s) at each frame of `positions` (F, J, 3, metres), the walk held still
    before its first frame and after its last (as a scene shows the rig outside the baked range).

    The change of velocity at frame f is dv = v[f] - v[f-1], v[i] the velocity over the interval from
    frame i to i+1. Its excess is dv less the acceleration trend there: the cubic through dv at f-3,
    f-2, f+2 and f+3 (which a kink at f or beside it does not reach) taken at f,
    0.9 (dv[f-2] + dv[f+2]) - 0.4 (dv[f-3] + dv[f+3]). A kink that falls between two frames splits
    its change over two of them, so the jump at f is the larger of |excess at f| and |excess at f plus
    excess at f+1|. An acceleration that changes smoothly gives (close to) 0, whatever its size; a
    lone kink gives its full size wherever it falls between frames (two kinks within three frames of
    each other can add up to 1.9 times the larger); a change spread over more frames is an
    acceleration (peak_accelerations)."""
    pad = 5
    p = np.concatenate([np.repeat(positions[:1], pad, axis=0), positions, np.repeat(positions[-1:], pad, axis=0)])
    v = np.diff(p, axis=0) * fps
    dv = np.zeros_like(v)
    dv[1:] = v[1:] - v[:-1]  # dv[P]: the change at padded frame P (frame f is P = f + pad).
    at = np.arange(positions.shape[0] + 1) + pad
    trend = 0.9 * (dv[at - 2] + dv[at + 2]) - 0.4 * (dv[at - 3] + dv[at + 3])
    excess = dv[at] - trend
    single = np.linalg.norm(excess[:-1], axis=2)
    pair = np.linalg.norm(excess[:-1] + excess[1:], axis=2)
    return np.maximum(single, pair)


def _landings(result, frame_count):
    steps = result.get("footsteps")
    if not isinstance(steps, list) or not steps:
        raise WalkCheckError("result['footsteps']: missing or empty")
    frames, segments = [], []
    for index, step in enumerate(steps):
        if not isinstance(step, dict):
            raise WalkCheckError("result['footsteps'][%d]: expected a dict" % index)
        frame, segment = step.get("contact_frame"), step.get("segment")
        if isinstance(frame, bool) or not isinstance(frame, (int, np.integer)) or not 0 <= frame < frame_count:
            raise WalkCheckError("result['footsteps'][%d]['contact_frame']: expected a frame in 0-%d, got %r"
                                 % (index, frame_count - 1, frame))
        if isinstance(segment, bool) or not isinstance(segment, (int, np.integer)) or segment < 0:
            raise WalkCheckError("result['footsteps'][%d]['segment']: expected a segment index, got %r"
                                 % (index, segment))
        frames.append(int(frame))
        segments.append(int(segment))
    return frames, segments


def _jump_windows(result, frame_count, fps):
    """[(event, segment or None, first frame, last frame)]: the start (up to the second footprint landing
    after frame 0: the first two steps), each segment boundary (the step before the first footprint of
    the new segment lands and the step after), the stop (the last two steps and what follows).
    Without a walk result: the first and the last second."""
    last = frame_count - 1
    if result is None:
        second = int(round(fps))
        return [("start", None, 0, min(last, second)), ("stop", None, max(0, last - second), last)]
    frames, segments = _landings(result, frame_count)
    landings = sorted({f for f in frames if f > 0})
    windows = [("start", None, 0, landings[1] if len(landings) > 1 else last)]
    for k in range(1, len(frames)):
        if segments[k] != segments[k - 1]:
            at = frames[k]
            before = max([f for f in landings if f < at], default=0)
            after = min([f for f in landings if f > at], default=last)
            windows.append(("segment %d" % segments[k], segments[k], before, after))
    windows.append(("stop", None, landings[-3] if len(landings) > 2 else 0, last))
    return windows


def _read_mocap_clip(path, fps):
    from .native import _native

    name = os.path.basename(path)
    try:
        clip = _native.import_clip(_native.read_bvh(path))
        gait = _native.analyze_gait(clip)
    except _native.Error as exc:
        raise WalkCheckError("reference clip %s: %s" % (name, exc)) from None
    roles = gait["roles"]
    if not roles["complete"]:
        raise WalkCheckError("reference clip %s: no role preset maps its joints (missing %s)"
                             % (name, ", ".join(roles["missing"])))
    # From the first frame of motion (the cgspeed files begin with a T-pose), at the walk's frame times.
    positions = clip.model_positions()[gait["first_frame"]:]
    source = np.arange(positions.shape[0]) / clip.fps
    times = np.arange(0.0, source[-1] + 1e-9, 1.0 / fps)
    at = np.minimum(times * clip.fps, positions.shape[0] - 1.0)
    lower = np.minimum(np.floor(at).astype(int), positions.shape[0] - 2)
    u = (at - lower)[:, None, None]
    resampled = positions[lower] * (1.0 - u) + positions[lower + 1] * u
    if resampled.shape[0] < 5:
        raise WalkCheckError("reference clip %s: shorter than 5 frames at %g fps" % (name, fps))
    # Its velocity jumps, for comparison only: away from its ends (a clip starts and stops mid-walk),
    # with its heel strikes and capture jitter in them (0.4-1 m/s at the pelvis of the CMU walks at
    # 30 fps) and every foot's lift-off and landing.
    jumps = velocity_jumps(resampled, fps)[3:-3]
    return {"clip": name, "speed_mps": walking_speed(resampled[:, roles["pelvis"]], fps),
            "frames": int(resampled.shape[0]), "source_fps": float(clip.fps),
            "peak_acceleration_mps2": {role: peak["value"]
                                       for role, peak in peak_accelerations(resampled, fps, roles).items()},
            "velocity_jump_mps": {role: float(jumps[:, [index for _, index in members]].max())
                                  for role, members in role_joints(roles, resampled.shape[1]).items()}}


_reference_cache = {}


def mocap_reference(folder, fps):
    """Per BVH clip in `folder` (sorted by name): its walking speed and peak accelerations per role,
    measured at `fps` exactly as a walk is (walktune's BVH reader and FK, from the clip's first frame
    of motion). Cached per folder and frame rate."""
    fps = _fps(fps)
    if not isinstance(folder, (str, os.PathLike)) or not os.path.isdir(folder):
        raise WalkCheckError("reference folder %r: not a folder" % (folder,))
    paths = sorted(os.path.join(folder, n) for n in os.listdir(folder) if n.lower().endswith(".bvh"))
    if not paths:
        raise WalkCheckError("reference folder %s: holds no .bvh clip" % folder)
    key = (os.path.realpath(folder), fps, tuple((p, os.path.getmtime(p)) for p in paths))
    if key not in _reference_cache:
        _reference_cache[key] = [_read_mocap_clip(p, fps) for p in paths]
    return [dict(entry, peak_acceleration_mps2=dict(entry["peak_acceleration_mps2"]),
                 velocity_jump_mps=dict(entry["velocity_jump_mps"])) for entry in _reference_cache[key]]


def _reference_near(reference, speed, nearest):
    if not isinstance(reference, (list, tuple)) or not reference:
        raise WalkCheckError("reference: expected the non-empty list mocap_reference returns")
    for index, entry in enumerate(reference):
        if not isinstance(entry, dict):
            raise WalkCheckError("reference[%d]: expected a dict" % index)
        value = entry.get("speed_mps")
        if not isinstance(value, (int, float, np.floating)) or not np.isfinite(value) or value < 0:
            raise WalkCheckError("reference[%d]['speed_mps']: expected a speed, got %r" % (index, value))
        peaks = entry.get("peak_acceleration_mps2")
        if not isinstance(peaks, dict) or not all(isinstance(v, (int, float, np.floating)) and np.isfinite(v)
                                                  for v in peaks.values()):
            raise WalkCheckError("reference[%d]['peak_acceleration_mps2']: expected {role: m/s^2}" % index)
    if isinstance(nearest, bool) or not isinstance(nearest, (int, np.integer)) or nearest < 1:
        raise WalkCheckError("nearest: expected a positive number of clips, got %r" % (nearest,))
    chosen = sorted(reference, key=lambda e: (abs(e["speed_mps"] - speed), e.get("clip", "")))[:nearest]
    def median(key):
        out = {}
        for role in SMOOTHNESS_ROLES:
            values = [e[key][role] for e in chosen if role in (e.get(key) or {})]
            if values:
                out[role] = float(np.median(values))
        return out

    return {"nearest": len(chosen),
            "clips": [{"clip": e.get("clip"), "speed_mps": float(e["speed_mps"]),
                       "speed_difference_mps": float(e["speed_mps"] - speed)} for e in chosen],
            "largest_speed_difference_mps": float(max(abs(e["speed_mps"] - speed) for e in chosen)),
            "peak_acceleration_mps2": median("peak_acceleration_mps2"),
            "velocity_jump_mps": median("velocity_jump_mps")}


def _speed_parts(result, frame_count):
    """[(segment or None, first frame, last frame)]: the walk cut where a segment's first footprint lands
    (the first part from frame 0, the last to the end); without a walk result, the whole walk."""
    if result is None:
        return [(None, 0, frame_count - 1)]
    frames, segments = _landings(result, frame_count)
    parts = [[segments[0], 0]]
    for k in range(1, len(frames)):
        if segments[k] != segments[k - 1] and frames[k] > parts[-1][1]:
            parts.append([segments[k], frames[k]])
        elif segments[k] != segments[k - 1]:
            parts[-1][0] = segments[k]
    return [(segment, first, (parts[i + 1][1] - 1) if i + 1 < len(parts) else frame_count - 1)
            for i, (segment, first) in enumerate(parts)]


def measure_smoothness(positions, fps, roles, result=None, reference=None, nearest=NEAREST_CLIPS, scale=1.0):
    """The smoothness figure of a walk from its joint positions.

    positions: (F, J, 3), frame i of the walk clip (armature or world space; `scale` converts to metres);
        with `result`, F >= result["frame_count"] and only those frames are measured;
    fps: the walk's frame rate; roles: the skeleton's role map (`_native.map_roles`, RigSkeleton.roles);
    result: the walk result (its footsteps' contact frames and segments) for the segment boundaries;
        None measures the start and the stop only, as the first and the last second;
    reference: mocap_reference(...) of MoCap clips measured at the same fps, or None for no ratio;
    nearest: how many reference clips, those nearest the walk's speed, make the reference.

    "At the same speed" is taken part by part: a walk that changes pace between segments (long steps,
    then high slow ones) is cut where each segment's first footprint lands, and each part's peaks are
    compared with the MoCap walks nearest that part's own pace.

    Returns peak_acceleration_mps2 {role: {value, joint, frame}} (over the whole walk), velocity_jumps
    (per window: event, frames, value, role, joint, frame), largest_velocity_jump, speed_mps (the whole
    walk's pace), and with a reference: parts (per part: segment, frames, speed_mps, reference,
    peak_acceleration_mps2 and acceleration_ratio {role: part's peak / MoCap's}), acceleration_ratio
    {role: its largest over the parts}, worst_ratio {role, value, segment, frames}, and reference (the
    clips nearest the whole walk's pace, for the record).
    """
    fps = _fps(fps)
    frame_count = None
    if result is not None:
        if not isinstance(result, dict):
            raise WalkCheckError("result: expected the dict walktune.path_walk.walk returns")
        frame_count = _frame_count(result)
    p = _positions(positions, frame_count) * _scale(scale)
    joints = role_joints(roles, p.shape[1])
    accel = _accelerations(p, fps)
    peaks = _role_peaks(accel, joints)
    pelvis = p[:, joints["pelvis"][0][1]]
    speed = walking_speed(pelvis, fps)

    members = [(role, label, index) for role, group in joints.items() for label, index in group]
    jumps = velocity_jumps(p[:, [index for _, _, index in members]], fps)
    windows = []
    for event, segment, first, last in _jump_windows(result, p.shape[0], fps):
        block = jumps[first:last + 1]
        frame, column = np.unravel_index(int(np.argmax(block)), block.shape)
        per_role = {}
        for role in joints:
            columns = [c for c, member in enumerate(members) if member[0] == role]
            at, k = np.unravel_index(int(np.argmax(block[:, columns])), (block.shape[0], len(columns)))
            per_role[role] = {"value": float(block[at, columns[k]]), "joint": members[columns[k]][1],
                              "frame": first + int(at)}
        windows.append({"event": event, "segment": segment, "frames": [first, last],
                        "value": float(block[frame, column]), "role": members[column][0],
                        "joint": members[column][1], "frame": first + int(frame), "per_role": per_role})
    out = {"fps": fps, "frame_count": int(p.shape[0]), "speed_mps": speed, "peak_acceleration_mps2": peaks,
           "velocity_jumps": windows, "largest_velocity_jump": max(windows, key=lambda w: w["value"]),
           "reference": None, "parts": [], "acceleration_ratio": {}, "worst_ratio": None}
    if reference is not None:
        out["reference"] = _reference_near(reference, speed, nearest)
        # Accelerations are measured at frames 2 .. F - 3 (two frames either side); a part's peak is over
        # the measured frames it holds.
        for segment, first, last in _speed_parts(result, p.shape[0]):
            lo, hi = max(first, 2), min(last, p.shape[0] - 3)
            if hi < lo:
                continue
            part_speed = walking_speed(pelvis[first:last + 1], fps)
            near = _reference_near(reference, part_speed, nearest)
            part_peaks = _role_peaks(accel, joints, lo, hi)
            ratios = {role: part_peaks[role]["value"] / near["peak_acceleration_mps2"][role]
                      for role in part_peaks if near["peak_acceleration_mps2"].get(role, 0.0) > 0.0}
            out["parts"].append({"segment": segment, "frames": [first, last], "speed_mps": part_speed,
                                 "reference": near, "peak_acceleration_mps2": part_peaks,
                                 "acceleration_ratio": ratios})
        for part in out["parts"]:
            for role, ratio in part["acceleration_ratio"].items():
                if ratio > out["acceleration_ratio"].get(role, -1.0):
                    out["acceleration_ratio"][role] = ratio
                    if out["worst_ratio"] is None or ratio > out["worst_ratio"]["value"]:
                        out["worst_ratio"] = {"role": role, "value": ratio, "segment": part["segment"],
                                              "frames": list(part["frames"])}
    return out


def smoothness_failures(metrics, limits=None):
    """One readable line per smoothness target (SMOOTHNESS_LIMITS) `metrics` (from measure_smoothness)
    misses; empty when it meets them."""
    limits = dict(SMOOTHNESS_LIMITS, **(limits or {}))
    out = []
    for part in metrics.get("parts", []):
        for role, ratio in part["acceleration_ratio"].items():
            if ratio > limits["acceleration_ratio"]:
                peak = part["peak_acceleration_mps2"][role]
                out.append("%s: peak acceleration %.1f m/s^2 (%s, frame %d) is %.2fx MoCap's %.1f at %.2f m/s "
                           "(limit %gx)" % (role, peak["value"], peak["joint"], peak["frame"], ratio,
                                            part["reference"]["peak_acceleration_mps2"][role], part["speed_mps"],
                                            limits["acceleration_ratio"]))
    for window in metrics["velocity_jumps"]:
        if window["value"] > limits["velocity_jump_mps"]:
            out.append("%s (frames %d-%d): velocity jump %.2f m/s at frame %d (%s; limit %g)"
                       % (window["event"], window["frames"][0], window["frames"][1], window["value"],
                          window["frame"], window["joint"], limits["velocity_jump_mps"]))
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
    scale = _scale(scale)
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


def plan_soles(result, sole=None):
    """{"L": [heel_m, front_m, half_width_m], "R": [...]}: the sole rectangles of `sole` or, without it,
    of result["sole_m"] (the planner's), validated (WalkCheckError naming the field)."""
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


def sole_corners(position, heading, sole):
    """(4, 2) corners in the ground plane of the sole rectangle `sole` ([heel_m, front_m, half_width_m])
    of a footprint at `position` (the ground point under the ankle) with `heading`: heel left, front
    left, front right, heel right."""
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
    soles = plan_soles(result, sole)
    prints = []
    for index, step in enumerate(steps):
        if not isinstance(step, dict) or step.get("foot") not in FEET:
            raise WalkCheckError("result['footsteps'][%d]['foot']: expected 'L' or 'R'" % index)
        position = _point(step.get("position"), "result['footsteps'][%d]['position']" % index)
        heading = _heading_rad(step, index)
        prints.append((step["foot"], position, heading, sole_corners(position, heading, soles[step["foot"]])))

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
    frame_count = _frame_count(result)
    scale = _scale(scale)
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
    if metrics["sole_worst"] is not None and abs(metrics["sole_gap_m"]) > limits["sole_m"]:
        out.append("planted sole %.4f m %s the ground (limit %g; %s)"
                   % (abs(metrics["sole_gap_m"]), "above" if metrics["sole_gap_m"] > 0 else "into",
                      limits["sole_m"], worst_place(metrics["sole_worst"])))
    if metrics["penetration_m"] > limits["penetration_m"]:
        out.append("joint %.4f m through the ground (limit %g; %s)"
                   % (metrics["penetration_m"], limits["penetration_m"], worst_place(metrics["penetration_worst"])))
    for swing in metrics["swings"]:
        if metrics["margin_m"] - swing["over_m"] > limits["margin_shortfall_m"]:
            out.append("swing %d (%s, footsteps %d-%d) clears the ground under it by %.4f m, the margin is %.4f m "
                       "(limit %g)" % (swing["swing"], swing["foot"], swing["from_step"], swing["to_step"],
                                      swing["over_m"], metrics["margin_m"], limits["margin_shortfall_m"]))
    return out
