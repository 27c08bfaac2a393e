"""Segment and path documents (SEG.json, PATH.json): validated, with the file and field named.

SEG.json:  {"segments": [{"start_m": 0.0, "step_length_m": 0.7, "step_height_m": 0.08, "rise_m": 0.0}, ...]}
PATH.json: {"points": [[x, y, z], ...], "segments": [...], "ground": {...}}   (metres, Z up; "ground"
           optional, see ground_json)

start_m is the arc length (in the ground plane) where a segment begins: 0 for the first, increasing.
rise_m is optional (0): the ground of that segment above the path's own height.
"""

import math

from ..io.json_util import FormatError, require, optional
from .errors import PathWalkError

FIELDS = ("start_m", "step_length_m", "step_height_m", "rise_m")


def _number(obj, field, source, where, default=None):
    try:
        if default is None:
            return require(obj, field, float, source)
        return optional(obj, field, float, default, source)
    except FormatError as exc:
        raise PathWalkError("%s: %s.%s: %s" % (source, where, field, exc.message)) from None


def segments_from_json(doc, source="segments"):
    """The segments of a SEG.json or PATH.json document as a list of dicts with the four fields.

    Checks what the planner cannot know from numbers alone: an object per segment, numbers where
    numbers belong, the first start at 0 and starts increasing, positive step lengths and non-negative
    step heights. Unknown fields are refused (a typo would otherwise be silently ignored).
    """
    if not isinstance(doc, dict):
        raise PathWalkError("%s: expected an object with a \"segments\" list" % source)
    items = doc.get("segments")
    if not isinstance(items, list) or not items:
        raise PathWalkError("%s: segments: expected a non-empty list of segments" % source)
    out = []
    for k, item in enumerate(items):
        where = "segments[%d]" % k
        if not isinstance(item, dict):
            raise PathWalkError("%s: %s: expected an object with %s" % (source, where, ", ".join(FIELDS)))
        unknown = sorted(set(item) - set(FIELDS))
        if unknown:
            raise PathWalkError("%s: %s: unknown field %s (known: %s)"
                                % (source, where, ", ".join(repr(u) for u in unknown), ", ".join(FIELDS)))
        seg = {
            "start_m": _number(item, "start_m", source, where),
            "step_length_m": _number(item, "step_length_m", source, where),
            "step_height_m": _number(item, "step_height_m", source, where),
            "rise_m": _number(item, "rise_m", source, where, default=0.0),
        }
        if k == 0 and seg["start_m"] != 0.0:
            raise PathWalkError("%s: %s.start_m: the first segment must start at 0 (found %g)"
                                % (source, where, seg["start_m"]))
        if k > 0 and not seg["start_m"] > out[-1]["start_m"]:
            raise PathWalkError("%s: %s.start_m: %g must be greater than the previous segment's %g"
                                % (source, where, seg["start_m"], out[-1]["start_m"]))
        if not seg["step_length_m"] > 0.0:
            raise PathWalkError("%s: %s.step_length_m: must be positive (found %g)"
                                % (source, where, seg["step_length_m"]))
        if seg["step_height_m"] < 0.0:
            raise PathWalkError("%s: %s.step_height_m: must not be negative (found %g)"
                                % (source, where, seg["step_height_m"]))
        out.append(seg)
    return out


def segments_to_json(segments):
    """A SEG.json document for a list of segment dicts."""
    return {"segments": [{f: float(s.get(f, 0.0)) for f in FIELDS} for s in segments]}


def path_from_json(doc, source="path"):
    """(points as a list of [x, y, z], segments) of a PATH.json document."""
    if not isinstance(doc, dict):
        raise PathWalkError("%s: expected an object with \"points\" and \"segments\"" % source)
    points = doc.get("points")
    if not isinstance(points, list) or len(points) < 2:
        raise PathWalkError("%s: points: expected a list of at least two [x, y, z] points in metres" % source)
    out = []
    for i, p in enumerate(points):
        if (not isinstance(p, list) or len(p) != 3
                or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in p)
                or not all(math.isfinite(float(v)) for v in p)):
            raise PathWalkError("%s: points[%d]: expected [x, y, z], three finite numbers in metres, found %r"
                                % (source, i, p))
        out.append([float(v) for v in p])
    unknown = sorted(set(doc) - {"points", "segments", "ground"})
    if unknown:
        raise PathWalkError("%s: unknown field %s (known: points, segments, ground)"
                            % (source, ", ".join(repr(u) for u in unknown)))
    return out, segments_from_json(doc, source)


def ground_of_path_json(doc, source="path"):
    """The validated "ground" of a PATH.json document (ground_json's format), or None without one."""
    from .ground_json import ground_from_json

    if not isinstance(doc, dict) or "ground" not in doc:
        return None
    return ground_from_json(doc["ground"], source)
