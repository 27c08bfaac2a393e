"""plan() and walk(): the native footstep planner and path walk, with the library resolved and the
inputs validated here so that errors name the file and field."""

import os

import numpy as np

from .errors import PathWalkError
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


def plan(clip, points, segments, library=None, clamp=False, preset="auto", source="path", max_turn_deg=40.0):
    """Footprints for the clip's skeleton along the path (cheap: for drawing before a bake).

    max_turn_deg: the largest change of foot heading from one footprint to the next (10-90 degrees);
    corners are rounded for it, and sharper ones get turning steps (result["turning_steps"])."""
    turn = _max_turn(max_turn_deg, source)
    p, s, index = _points(points, source), _segments(segments, source), resolve_library(library)
    out = _run(lambda: _native().plan_footsteps(clip, p, s, index, bool(clamp), preset, turn, source), source)
    out["points"] = p.tolist()
    return out


def walk(clip, points, segments, library=None, fps=30.0, clamp=False, preset="auto", step_seconds=0.0,
         source="path", max_turn_deg=40.0):
    """The walk along the path on the clip's skeleton: a dict with clip (the walk), footsteps, swings,
    steps, segments, ground, warnings, frame_count, fps, leg_length_m, ankle_height_m and toe_height_m
    (planted joint heights above the ground, per side L, R), max_turn_deg, turning_steps, sole_m and
    points (the path). max_turn_deg as for plan()."""
    turn = _max_turn(max_turn_deg, source)
    p, s, index = _points(points, source), _segments(segments, source), resolve_library(library)
    if not (isinstance(fps, (int, float)) and np.isfinite(fps) and 0 < fps <= 1000):
        raise PathWalkError("%s: fps must be a number in (0, 1000], found %r" % (source, fps))
    out = _run(lambda: _native().walk_path(clip, p, s, index, float(fps), float(step_seconds), bool(clamp),
                                          preset, turn, source), source)
    out["points"] = p.tolist()
    return out
