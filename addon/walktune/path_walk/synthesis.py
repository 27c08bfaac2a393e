"""plan() and walk(): the native footstep planner and path walk, with the library resolved and the
inputs validated here so that errors name the file and field."""

import os

import numpy as np

from .errors import PathWalkError
from .ground_json import ground_surface
from .segments import FIELDS, segments_from_json


def _native():
    from ..native import _native

    return _native


def resolve_library(library):
    """A native GaitLibraryIndex from None (the shipped default library), a library file path, a
    GaitLibrary (walktune.io.library_file) or an index itself."""
    from ..io import library_file

    if library is None:
        return library_file.load_default_library().index
    if isinstance(library, (str, os.PathLike)):
        return library_file.load_library(library).index
    if isinstance(library, library_file.GaitLibrary):
        return library.index
    if isinstance(library, _native().GaitLibraryIndex):
        return library
    raise PathWalkError("library: expected None, a library file, a GaitLibrary or a GaitLibraryIndex, found %s"
                        % type(library).__name__)


def _points(points, source):
    try:
        p = np.asarray(points, dtype=float)
    except (TypeError, ValueError):
        raise PathWalkError("%s: points: expected an (N, 3) array of numbers" % source) from None
    if p.ndim != 2 or p.shape[1] != 3 or p.shape[0] < 2:
        raise PathWalkError("%s: points: expected an (N, 3) array with N >= 2, found shape %s" % (source, p.shape))
    if not np.isfinite(p).all():
        raise PathWalkError("%s: points: every coordinate must be finite" % source)
    return np.ascontiguousarray(p)


def _segments(segments, source):
    if isinstance(segments, dict):
        segments = segments_from_json(segments, source)
    else:
        segments = segments_from_json({"segments": list(segments)}, source)
    return np.array([[s[f] for f in FIELDS] for s in segments], dtype=float)


# Range of max_turn_deg (the native planner's kMinTurnPerStepDeg..kMaxTurnPerStepDeg): below it a corner
# takes a crowd of steps, above it the feet of a turning step cross.
MAX_TURN_RANGE_DEG = (10.0, 90.0)


def _max_turn(value, source):
    lo, hi = MAX_TURN_RANGE_DEG
    if not (isinstance(value, (int, float)) and not isinstance(value, bool) and np.isfinite(value)
            and lo <= value <= hi):
        raise PathWalkError("%s: max_turn_deg must be a number of degrees in [%g, %g], found %r"
                            % (source, lo, hi, value))
    return float(value)


def _run(call, source):
    try:
        return call()
    except _native().Error as exc:
        raise PathWalkError(str(exc)) from None


WALK_ENDS = ("standing", "mid-stride")
# The longest hold of the standing pose at either end, frames: the native walk's (kMaxHoldFrames).
MAX_HOLD_FRAMES = _native().MAX_HOLD_FRAMES


def _walk_end(value, field, source):
    if value not in WALK_ENDS:
        raise PathWalkError("%s: %s must be one of %s, found %r" % (source, field, ", ".join(WALK_ENDS), value))
    return value


def hold_problem(value, end, end_name):
    """What is wrong with `value` as the hold at a walk's end whose mode is `end` ("standing" /
    "mid-stride") and is called `end_name` where it was given, as a phrase to follow the hold's field or
    option name; None when it is a valid hold."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 0 <= value <= MAX_HOLD_FRAMES:
        return "must be a whole number of frames in [0, %d], found %r" % (MAX_HOLD_FRAMES, value)
    if value > 0 and end != "standing":
        return "holds the standing pose; %s must be standing, not %r" % (end_name, end)
    return None


def _hold(value, field, end, source):
    problem = hold_problem(value, end, field.replace("hold_", ""))
    if problem:
        raise PathWalkError("%s: %s %s" % (source, field, problem))
    return int(value)


def _with_ground(out, surface):
    # What the result says about the ground from the scene (plain values: results are stored as JSON).
    if surface is not None:
        out["ground_surface"] = {"triangles": surface.triangle_count, "skipped_triangles": surface.skipped_triangles,
                                 "bounds": list(surface.bounds),
                                 "clearance_margin_m": _native().GROUND_CLEARANCE_LEGS * out["leg_length_m"],
                                 "max_pitch_deg": _native().GROUND_MAX_PITCH_DEG}
        if surface.skipped_triangles:
            out["warnings"].append("ground: %d triangles with no area were left out" % surface.skipped_triangles)
    return out


def plan(clip, points, segments, library=None, clamp=False, preset="auto", source="path", start="standing",
         end="standing", max_turn_deg=40.0, ground=None):
    """Footprints for the clip's skeleton along the path (cheap: for drawing before a bake). start, end:
    "standing" (both feet side by side at that end of the path) or "mid-stride" (cut out of a steady gait).

    max_turn_deg: the largest change of foot heading from one footprint to the next (10-90 degrees);
    corners are rounded for it, and sharper ones get turning steps (result["turning_steps"]).

    ground: a ground document ({"mesh": ...} or {"height_field": ...}, see ground_json) or a native
    GroundSurface; the footprints are then cast onto it and the segments' rise is not used."""
    turn = _max_turn(max_turn_deg, source)
    p, s, index = _points(points, source), _segments(segments, source), resolve_library(library)
    start, end = _walk_end(start, "start", source), _walk_end(end, "end", source)
    surface = ground_surface(ground, source)
    out = _run(lambda: _native().plan_footsteps(clip, p, s, index, bool(clamp), preset, turn, source, start, end,
                                                surface), source)
    out["points"] = p.tolist()
    return _with_ground(out, surface)


def smoothing_problem(value):
    """What is wrong with `value` as a walk's smoothing (seconds), as a phrase to follow the field or option
    name; None when it is valid."""
    top = _native().MAX_SMOOTHING_S
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating)) or not np.isfinite(value) \
            or not 0.0 <= value <= top:
        return "must be a number of seconds in [0, %g], found %r" % (top, value)
    return None


def walk(clip, points, segments, library=None, fps=30.0, clamp=False, preset="auto", step_seconds=0.0,
         source="path", start="standing", end="standing", hold_start=0, hold_end=0, max_turn_deg=40.0,
         ground=None, smoothing_s=None):
    """The walk along the path on the clip's skeleton: a dict with clip (the walk), footsteps, swings,
    steps, segments, ground, warnings, frame_count, fps, leg_length_m, ankle_height_m and toe_height_m
    (planted joint heights above the ground, per side L, R), max_turn_deg, turning_steps, sole_m and
    points (the path). start, end, max_turn_deg as for plan(); hold_start, hold_end: frames of the
    standing pose before and after the walk. With a ground (see plan), each swing's step height is the
    geometry under it plus the clearance margin, the segment's step height being a minimum, and
    ground_surface describes it. smoothing_s: the standard deviation (seconds) of the Gaussian the body
    (pelvis, trunk, head, arms) and the swings are smoothed with over time; None is the default
    (_native.DEFAULT_SMOOTHING_S), 0 the procedure's curves as they are. Planted feet stay exact either way."""
    turn = _max_turn(max_turn_deg, source)
    p, s, index = _points(points, source), _segments(segments, source), resolve_library(library)
    if not (isinstance(fps, (int, float)) and np.isfinite(fps) and 0 < fps <= 1000):
        raise PathWalkError("%s: fps must be a number in (0, 1000], found %r" % (source, fps))
    start, end = _walk_end(start, "start", source), _walk_end(end, "end", source)
    hold_start = _hold(hold_start, "hold_start", start, source)
    hold_end = _hold(hold_end, "hold_end", end, source)
    if smoothing_s is None:
        smoothing_s = _native().DEFAULT_SMOOTHING_S
    problem = smoothing_problem(smoothing_s)
    if problem:
        raise PathWalkError("%s: smoothing_s %s" % (source, problem))
    surface = ground_surface(ground, source)
    out = _run(lambda: _native().walk_path(clip, p, s, index, float(fps), float(step_seconds), bool(clamp),
                                          preset, turn, source, start, end, hold_start, hold_end, surface,
                                          float(smoothing_s)),
               source)
    out["points"] = p.tolist()
    return _with_ground(out, surface)
