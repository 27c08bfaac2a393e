"""Which gait cycles of a clip are plain walking, from the native gait analysis alone.

The procedure walks on flat ground along a straight line, so a cycle that climbs, steps over an
obstacle or turns is not a sample of it: tuning would fit it badly or, worse, fit it well with
parameters that mean something else, and the library would blend that into its neighbours. These
checks run before anything is tuned (they are cheap) and every decision is logged with its measure.

A cycle [start, end] of foot F holds two steps: the other foot's (its heel strike inside the cycle)
and F's (the strike at ``end``). For them:

- ground rise: |rise_m| (ground height change between two consecutive plants of one foot) above
  ``max_rise_m``. Floor plants of the flat CMU walks differ by up to about 4 cm (ankle-height noise
  of the plant detection); a stair or a terrain block is 10 to 40 cm.
- step-over: a swing ankle lift (step_height_m, the ankle's rise above its stance height) above
  ``max_step_height_m``; on the flat CMU walks it is 13 to 21 cm, stepping over the 0.6 m obstacle
  of subject 143 lifts it 37 to 68 cm.
- turning: the heading of the cycle's stride (F's plant at ``start`` to its plant at ``end``)
  differs from a neighbouring stride of either foot by more than ``max_turn_deg``.
- backwards or stationary: a step length below ``min_step_length_m``.
"""

import math

DEFAULT_MAX_RISE_M = 0.08
DEFAULT_MAX_STEP_HEIGHT_M = 0.25
DEFAULT_MAX_TURN_DEG = 20.0
DEFAULT_MIN_STEP_LENGTH_M = 0.15


def _heading(a, b):
    dx, dy = b[0] - a[0], b[1] - a[1]
    if math.hypot(dx, dy) < 1e-6:
        return None
    return math.atan2(dy, dx)


def _angle_between(h0, h1):
    d = abs(h1 - h0) % (2.0 * math.pi)
    return math.degrees(min(d, 2.0 * math.pi - d))


def screen_cycles(gait, max_rise_m=DEFAULT_MAX_RISE_M, max_step_height_m=DEFAULT_MAX_STEP_HEIGHT_M,
                  max_turn_deg=DEFAULT_MAX_TURN_DEG, min_step_length_m=DEFAULT_MIN_STEP_LENGTH_M):
    """One record per cycle of ``gait`` (the dict of ``_native.analyze_gait``), in cycle order:
    {"cycle", "foot", "start_frame", "end_frame", "step_length_m", "step_height_m", "max_rise_m",
    "turn_deg", "reasons": [text, ...]} (no reasons: usable)."""
    contacts = sorted(gait["contacts"], key=lambda c: c["start_frame"])
    by_foot = {}
    for c in contacts:
        by_foot.setdefault(c["foot"], []).append(c)
    out = []
    for k, cycle in enumerate(gait["cycles"]):
        start, end, foot = cycle["start_frame"], cycle["end_frame"], cycle["foot"]
        steps = [s for s in gait["steps"] if start < s["contact_frame"] <= end]
        record = {"cycle": k, "foot": foot, "start_frame": start, "end_frame": end,
                  "step_length_m": None, "step_height_m": None, "max_rise_m": None, "turn_deg": None,
                  "reasons": []}
        reasons = record["reasons"]
        if steps:
            record["step_length_m"] = sum(s["step_length_m"] for s in steps) / len(steps)
            record["step_height_m"] = sum(s["step_height_m"] for s in steps) / len(steps)
            record["max_rise_m"] = max(abs(s["rise_m"]) for s in steps)
            if record["max_rise_m"] > max_rise_m:
                reasons.append("ground rise %.2f m between plants (stairs or terrain; limit %.2f m)"
                               % (record["max_rise_m"], max_rise_m))
            high = max(s["step_height_m"] for s in steps)
            if high > max_step_height_m:
                reasons.append("swing ankle lift %.2f m (step-over; limit %.2f m)" % (high, max_step_height_m))
            short = min(s["step_length_m"] for s in steps)
            if short < min_step_length_m:
                reasons.append("step length %.2f m (stationary, shuffling or backwards; minimum %.2f m)"
                               % (short, min_step_length_m))
        else:
            reasons.append("no measured step inside the cycle")
        record["turn_deg"] = _turn(by_foot, foot, start, end)
        if record["turn_deg"] is not None and record["turn_deg"] > max_turn_deg:
            reasons.append("turning %.0f degrees between neighbouring strides (limit %.0f)"
                           % (record["turn_deg"], max_turn_deg))
        out.append(record)
    return out


def _turn(by_foot, foot, start, end):
    """Largest heading change between the cycle's stride and the neighbouring strides, degrees."""
    own = by_foot.get(foot, [])
    i0 = next((i for i, c in enumerate(own) if c["start_frame"] == start), None)
    i1 = next((i for i, c in enumerate(own) if c["start_frame"] == end), None)
    if i0 is None or i1 is None:
        return None
    stride = _heading(own[i0]["position"], own[i1]["position"])
    if stride is None:
        return None
    neighbours = []
    if i0 > 0:
        neighbours.append((own[i0 - 1], own[i0]))
    if i1 + 1 < len(own):
        neighbours.append((own[i1], own[i1 + 1]))
    other = [c for c in by_foot.get("R" if foot == "L" else "L", [])]
    for j, c in enumerate(other):
        if start < c["start_frame"] < end:
            if j > 0:
                neighbours.append((other[j - 1], c))
            if j + 1 < len(other):
                neighbours.append((c, other[j + 1]))
    turns = []
    for a, b in neighbours:
        h = _heading(a["position"], b["position"])
        if h is not None:
            turns.append(_angle_between(stride, h))
    return max(turns) if turns else 0.0
