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


def _run(call, source):
    try:
        return call()
    except _native().Error as exc:
        raise PathWalkError(str(exc)) from None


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


def plan(clip, points, segments, library=None, clamp=False, preset="auto", source="path", ground=None):
    """Footprints for the clip's skeleton along the path (cheap: for drawing before a bake). ground: a
    ground document ({"mesh": ...} or {"height_field": ...}, see ground_json) or a native GroundSurface;
    the footprints are then cast onto it and the segments' rise is not used."""
    p, s, index = _points(points, source), _segments(segments, source), resolve_library(library)
    surface = ground_surface(ground, source)
    out = _run(lambda: _native().plan_footsteps(clip, p, s, index, bool(clamp), preset, source, surface), source)
    out["points"] = p.tolist()
    return _with_ground(out, surface)


def walk(clip, points, segments, library=None, fps=30.0, clamp=False, preset="auto", step_seconds=0.0,
         source="path", ground=None):
    """The walk along the path on the clip's skeleton: a dict with clip (the walk), footsteps, swings,
    steps, segments, ground, warnings, frame_count, fps, leg_length_m, ankle_height_m and toe_height_m
    (planted joint heights above the ground, per side L, R) and points (the path). With a ground (see
    plan), each swing's step height is the geometry under it plus the clearance margin, the segment's
    step height being a minimum, and ground_surface describes it."""
    p, s, index = _points(points, source), _segments(segments, source), resolve_library(library)
    if not (isinstance(fps, (int, float)) and np.isfinite(fps) and 0 < fps <= 1000):
        raise PathWalkError("%s: fps must be a number in (0, 1000], found %r" % (source, fps))
    surface = ground_surface(ground, source)
    out = _run(lambda: _native().walk_path(clip, p, s, index, float(fps), float(step_seconds), bool(clamp),
                                          preset, source, surface), source)
    out["points"] = p.tolist()
    return _with_ground(out, surface)
