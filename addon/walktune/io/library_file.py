"""The gait library file (format ``walktune.library``, version 1) and the parameter sets it is made of.

A library is a set of tuned samples, one per gait cycle, placed at their measured (step length, step
height). Coordinates are kept both in metres and divided by the subject's leg length (``*_rel``); the
triangulation uses the relative ones so that a library transfers between characters. Parameters are
stored as the tuner wrote them: leg-length-relative parameters stay relative.

    {"format": "walktune.library", "version": 1,
     "parameter_names": [194 names, the order of the value rows],
     "merge_distance": 0.001, "min_axis_scale": 0.001,
     "normalization": {"method": "mean_std", "axes": ["step_length_rel", "step_height_rel"],
                       "center": [cx, cy], "scale": [sx, sy]},
     "merges": [{"kept_id": 3, "merged_ids": [3, 8], "site_rel": [x, y], "spread": 0.0004}],
     "samples": [{"id": 0,
                  "coordinates": {"step_length_m", "step_height_m", "step_length_rel", "step_height_rel"},
                  "parameters": {name: value},
                  "fit": {...as the tuner reported it...},
                  "provenance": {"clip", "cycle_start_frame", "cycle_end_frame", "leg_length_m",
                                 "params_file"}}]}

The normalisation and merge records are what the C++ index computes from the samples (per axis:
subtract the mean, divide by the standard deviation floored at ``min_axis_scale``; sites closer than
``merge_distance`` normalised units are merged); they are written for readers and checked on load,
so a file whose samples were edited without rebuilding says so. This module needs no Blender; it
imports the native module only when an index is built.
"""

import math
import os

from .atomic import write_json_atomic
from .json_util import FormatError, optional, read_json, require, require_format

__all__ = [
    "LIBRARY_FORMAT",
    "LIBRARY_VERSION",
    "PARAMS_FORMAT",
    "INDEPENDENT_PARAMETERS",
    "GaitLibrary",
    "load_params",
    "find_params_files",
    "own_step",
    "sample_from_params",
    "build_library",
    "validate_library",
    "load_library",
    "save_library",
    "interpolated_params",
    "write_interpolated_params",
    "default_library_path",
    "load_default_library",
]

LIBRARY_FORMAT = "walktune.library"
LIBRARY_VERSION = 1
PARAMS_FORMAT = "walktune.params"
PARAMS_VERSIONS = (1,)
# The paper's independent parameters a1 and a2: a query sets them, the library interpolates the rest.
INDEPENDENT_PARAMETERS = ("step_length", "step_height")

DEFAULT_MERGE_DISTANCE = 1e-3
DEFAULT_MIN_AXIS_SCALE = 1e-3
# Recorded normalisation and recomputed one must agree to this relative precision.
_RECORD_TOLERANCE = 1e-9


def _finite_number(value, source, field):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise FormatError(source, field, "expected a number, found %s" % type(value).__name__)
    value = float(value)
    if not math.isfinite(value):
        raise FormatError(source, field, "expected a finite number, found %r" % value)
    return value


def _parameters(obj, field, source, names=None):
    """The parameter object at ``field`` as a dict of floats; with ``names``, exactly those keys."""
    params = require(obj, field, dict, source)
    if not params:
        raise FormatError(source, field, "no parameters")
    out = {}
    for name, value in params.items():
        if not isinstance(name, str) or not name:
            raise FormatError(source, field, "parameter names must be non-empty strings")
        out[name] = _finite_number(value, source, "%s.%s" % (field, name))
    if names is not None:
        missing = [n for n in names if n not in out]
        extra = [n for n in out if n not in set(names)]
        if missing:
            raise FormatError(source, field, "missing parameter(s) %s" % ", ".join(missing[:5])
                              + (" and %d more" % (len(missing) - 5) if len(missing) > 5 else ""))
        if extra:
            raise FormatError(source, field, "unknown parameter(s) %s (not in parameter_names)"
                              % ", ".join(extra[:5]))
    return out


def _provenance(obj, field, source):
    clip = require(obj, field + ".clip", str, source)
    start = require(obj, field + ".cycle_start_frame", int, source, minimum=0)
    end = require(obj, field + ".cycle_end_frame", int, source, minimum=0)
    if end <= start:
        raise FormatError(source, field + ".cycle_end_frame",
                          "%d is not after cycle_start_frame %d" % (end, start))
    leg = require(obj, field + ".leg_length_m", float, source)
    if not leg > 0.0:
        raise FormatError(source, field + ".leg_length_m", "%r must be > 0" % leg)
    out = {"clip": clip, "cycle_start_frame": start, "cycle_end_frame": end, "leg_length_m": leg}
    params_file = optional(obj, field + ".params_file", str, None, source)
    if params_file is not None:
        out["params_file"] = params_file
    return out


def load_params(path):
    """Reads and validates a ``walktune.params`` file for the library; returns the document.

    The library needs more than the format makes mandatory: ``fit`` (the sample's fit error) and
    ``provenance`` (clip, cycle frames, leg length) must be present, and the whole document is checked
    by walktune.io.params_file against the native parameter table (names and bounds of all parameters;
    without the native module it cannot be checked, and loading fails with NativeModuleError).
    """
    source = str(path)
    doc = read_json(path)
    require_format(doc, PARAMS_FORMAT, PARAMS_VERSIONS, source)
    _parameters(doc, "parameters", source)
    for axis in ("step_length_m", "step_height_m"):
        value = require(doc, "coordinates." + axis, float, source)
        if not value > 0.0:
            raise FormatError(source, "coordinates." + axis, "%r must be > 0" % value)
    require(doc, "fit", dict, source)
    require(doc, "provenance", dict, source)
    _provenance(doc, "provenance", source)
    from .params_file import validate_params_document

    return validate_params_document(doc, source)


def write_interpolated_params(path, doc):
    """Writes an interpolated parameter set atomically, validated first by the parameter-set reader
    (walktune.io.params_file), so that nothing is written that ``eval`` would refuse."""
    from .params_file import write_params

    return write_params(path, doc)


def find_params_files(inputs):
    """Expands the inputs of ``library build``: files as given, folders to their ``*.json`` parameter
    sets (sorted; other JSON documents in a folder are skipped). Raises FormatError for none found."""
    files = []
    for item in inputs:
        item = os.fspath(item)
        if os.path.isdir(item):
            found = []
            for name in sorted(os.listdir(item)):
                path = os.path.join(item, name)
                if not name.endswith(".json") or not os.path.isfile(path):
                    continue
                doc = read_json(path)
                if isinstance(doc, dict) and doc.get("format") == PARAMS_FORMAT:
                    found.append(path)
            if not found:
                raise FormatError(item, "", "folder holds no %s files" % PARAMS_FORMAT)
            files.extend(found)
        else:
            files.append(item)
    if not files:
        raise FormatError("", "", "no parameter-set files given")
    return files


def own_step(doc):
    """(step length m, step height m) a parameter-set document's own parameters make on the skeleton
    of its provenance: where a library places it (not its coordinates, see sample_from_params)."""
    leg = float(doc["provenance"]["leg_length_m"])
    return float(doc["parameters"]["step_length"]) * leg, float(doc["parameters"]["step_height"]) * leg


def sample_from_params(doc, sample_id, params_file=None):
    """A library sample from a validated parameter-set document.

    The sample sits at the step length and height of its own parameters (in metres on the provenance's
    skeleton), not at the file's coordinates, which for a tuned set are what the gait analysis measured
    on the MoCap cycle: a query sets those two parameters to the site it asks for, so the other
    parameters must be the ones tuned together with them. Measured sites made the default library's
    leave-one-out error worse (docs/library.md).
    """
    prov = doc["provenance"]
    leg = float(prov["leg_length_m"])
    length_m, height_m = own_step(doc)
    provenance = {
        "clip": prov["clip"],
        "cycle_start_frame": int(prov["cycle_start_frame"]),
        "cycle_end_frame": int(prov["cycle_end_frame"]),
        "leg_length_m": leg,
    }
    if params_file is not None:
        provenance["params_file"] = os.path.basename(os.fspath(params_file))
    return {
        "id": int(sample_id),
        "coordinates": {
            "step_length_m": length_m,
            "step_height_m": height_m,
            "step_length_rel": length_m / leg,
            "step_height_rel": height_m / leg,
        },
        "parameters": {k: float(v) for k, v in doc["parameters"].items()},
        "fit": dict(doc["fit"]),
        "provenance": provenance,
    }


def _records(index, merge_distance, min_axis_scale):
    norm = index.normalization
    return {
        "merge_distance": float(merge_distance),
        "min_axis_scale": float(min_axis_scale),
        "normalization": {
            "method": "mean_std",
            "axes": ["step_length_rel", "step_height_rel"],
            "center": [float(c) for c in norm["center"]],
            "scale": [float(s) for s in norm["scale"]],
        },
        "merges": [
            {"kept_id": int(m["kept_id"]), "merged_ids": [int(i) for i in m["merged_ids"]],
             "site_rel": [float(c) for c in m["site"]], "spread": float(m["spread"])}
            for m in index.merges
        ],
    }


def _make_index(parameter_names, samples, merge_distance, min_axis_scale):
    import numpy as np

    from ..native import _native

    ids = np.array([s["id"] for s in samples], dtype=np.int32)
    sites = np.array([[s["coordinates"]["step_length_rel"], s["coordinates"]["step_height_rel"]]
                      for s in samples], dtype=float).reshape(len(samples), 2)
    values = np.array([[s["parameters"][n] for n in parameter_names] for s in samples],
                      dtype=float).reshape(len(samples), len(parameter_names))
    return _native.GaitLibraryIndex(ids, sites, values, merge_distance=merge_distance,
                                    min_axis_scale=min_axis_scale)


def build_library(samples, merge_distance=DEFAULT_MERGE_DISTANCE, min_axis_scale=DEFAULT_MIN_AXIS_SCALE,
                  sources=None):
    """A library document from samples (see sample_from_params). Every sample must carry the same
    parameter names; the first sample's order is the order of the value rows."""
    if not samples:
        raise FormatError("", "samples", "a library needs at least one sample")
    names = list(samples[0]["parameters"].keys())
    for i, s in enumerate(samples):
        source = sources[i] if sources else ""
        _parameters(s, "parameters", source, names)
    index = _make_index(names, samples, merge_distance, min_axis_scale)
    doc = {"format": LIBRARY_FORMAT, "version": LIBRARY_VERSION, "parameter_names": names}
    doc.update(_records(index, merge_distance, min_axis_scale))
    doc["samples"] = samples
    return doc


def validate_library(doc, source=""):
    """Checks a library document field by field; returns a GaitLibrary. FormatError names the field."""
    require_format(doc, LIBRARY_FORMAT, (LIBRARY_VERSION,), source)
    names = require(doc, "parameter_names", list, source)
    if not names:
        raise FormatError(source, "parameter_names", "no parameter names")
    seen = set()
    for i, name in enumerate(names):
        if not isinstance(name, str) or not name:
            raise FormatError(source, "parameter_names[%d]" % i, "expected a non-empty string")
        if name in seen:
            raise FormatError(source, "parameter_names[%d]" % i, "%r is listed twice" % name)
        seen.add(name)
    merge_distance = require(doc, "merge_distance", float, source, minimum=0.0)
    min_axis_scale = require(doc, "min_axis_scale", float, source)
    if not min_axis_scale > 0.0:
        raise FormatError(source, "min_axis_scale", "%r must be > 0" % min_axis_scale)
    require(doc, "normalization.method", str, source, choices=("mean_std",))
    for key in ("center", "scale"):
        values = require(doc, "normalization." + key, list, source, length=2)
        for i, v in enumerate(values):
            _finite_number(v, source, "normalization.%s[%d]" % (key, i))
    merges = require(doc, "merges", list, source)
    samples = require(doc, "samples", list, source)
    if not samples:
        raise FormatError(source, "samples", "a library needs at least one sample")
    ids = set()
    for i, s in enumerate(samples):
        field = "samples[%d]" % i
        require(doc, field, dict, source)
        sid = require(doc, field + ".id", int, source, minimum=0)
        if sid in ids:
            raise FormatError(source, field + ".id", "id %d is used by another sample" % sid)
        ids.add(sid)
        coords = {}
        for axis in ("step_length_m", "step_height_m", "step_length_rel", "step_height_rel"):
            coords[axis] = require(doc, "%s.coordinates.%s" % (field, axis), float, source)
            if not coords[axis] > 0.0:
                raise FormatError(source, "%s.coordinates.%s" % (field, axis), "%r must be > 0" % coords[axis])
        _parameters(doc, field + ".parameters", source, names)
        require(doc, field + ".fit", dict, source)
        prov = _provenance(doc, field + ".provenance", source)
        for axis in ("step_length", "step_height"):
            rel = coords[axis + "_m"] / prov["leg_length_m"]
            if abs(rel - coords[axis + "_rel"]) > 1e-9 * max(1.0, abs(rel)):
                raise FormatError(source, "%s.coordinates.%s_rel" % (field, axis),
                                  "%r is not %s_m / provenance.leg_length_m (%r)"
                                  % (coords[axis + "_rel"], axis, rel))
    for i, m in enumerate(merges):
        field = "merges[%d]" % i
        require(doc, field + ".kept_id", int, source)
        for j, mid in enumerate(require(doc, field + ".merged_ids", list, source)):
            if isinstance(mid, bool) or not isinstance(mid, int) or mid not in ids:
                raise FormatError(source, "%s.merged_ids[%d]" % (field, j), "%r is not a sample id" % (mid,))
    library = GaitLibrary(doc, source)
    # The records must be what the samples give; otherwise the file was edited without rebuilding.
    recomputed = _records(library.index, merge_distance, min_axis_scale)
    for key in ("center", "scale"):
        for i, (a, b) in enumerate(zip(doc["normalization"][key], recomputed["normalization"][key])):
            if abs(float(a) - b) > _RECORD_TOLERANCE * max(1.0, abs(b)):
                raise FormatError(source, "normalization.%s[%d]" % (key, i),
                                  "%r does not match the samples (%r); rebuild the library with "
                                  "`walktune library build`" % (a, b))
    recorded_merges = sorted((int(m["kept_id"]), tuple(int(x) for x in m["merged_ids"])) for m in merges)
    actual_merges = sorted((m["kept_id"], tuple(m["merged_ids"])) for m in recomputed["merges"])
    if recorded_merges != actual_merges:
        raise FormatError(source, "merges", "the merge records do not match the samples (they give %s); "
                          "rebuild the library with `walktune library build`"
                          % ([list(m[1]) for m in actual_merges] or "no merges"))
    return library


def load_library(path):
    """Reads and validates a library file; returns a GaitLibrary."""
    return validate_library(read_json(path), str(path))


def default_library_path():
    """Path of the library shipped with the add-on (walktune/data/default_library.json), built by
    ``walktune library build-default`` from the CMU walks (see docs/library.md)."""
    return os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "data",
                        "default_library.json")


def load_default_library():
    """The shipped default library, validated; a GaitLibrary."""
    return load_library(default_library_path())


def save_library(path, doc, indent=2):
    """Validates a library document as load_library does, then writes it atomically; an invalid
    document raises FormatError and nothing is written."""
    validate_library(doc, str(path))
    return write_json_atomic(path, doc, indent=indent)


class GaitLibrary:
    """A validated library document with its native index (built on first use)."""

    def __init__(self, doc, source=""):
        self.doc = doc
        self.source = source
        self.parameter_names = list(doc["parameter_names"])
        self.samples = doc["samples"]
        self._index = None

    @property
    def index(self):
        if self._index is None:
            self._index = _make_index(self.parameter_names, self.samples,
                                      float(self.doc.get("merge_distance", DEFAULT_MERGE_DISTANCE)),
                                      float(self.doc.get("min_axis_scale", DEFAULT_MIN_AXIS_SCALE)))
        return self._index

    def sample_by_id(self, sample_id):
        for s in self.samples:
            if s["id"] == sample_id:
                return s
        raise KeyError(sample_id)

    def median_leg_length_m(self):
        legs = sorted(float(s["provenance"]["leg_length_m"]) for s in self.samples)
        mid = len(legs) // 2
        return legs[mid] if len(legs) % 2 else 0.5 * (legs[mid - 1] + legs[mid])

    def query(self, step_length_rel, step_height_rel, method="barycentric"):
        """Interpolated parameters at a site in leg lengths: a dict with ``parameters`` (name -> value,
        the independent ones set to the query) and the index's answer (sample ids, weights, flags,
        hull distance in leg lengths, answered_at)."""
        answer = self.index.query(float(step_length_rel), float(step_height_rel), method)
        params = dict(zip(self.parameter_names, (float(v) for v in answer["values"])))
        # The independent parameters are the query itself (the paper's a1, a2), also outside the hull,
        # where the dependent ones come from the nearest hull point.
        for name, value in zip(INDEPENDENT_PARAMETERS, (step_length_rel, step_height_rel)):
            if name in params:
                params[name] = float(value)
        out = dict(answer)
        out["values"] = [float(v) for v in answer["values"]]
        out["parameters"] = params
        out["method"] = method
        return out

    def query_path(self, points_rel, method="barycentric"):
        """Parameter rows for a sequence of sites in leg lengths ((k, 2) array-like), e.g. the steps
        of a walk along a path; one native call with one cursor, so each locate starts from the last.

        Returns (values (k, len(parameter_names)) with the independent parameters set to the query,
        hull_distance (k,) in leg lengths, flags (k,) as QueryFlag bits, 1 = outside the hull).
        """
        import numpy as np

        points = np.ascontiguousarray(np.asarray(points_rel, dtype=float).reshape(-1, 2))
        values, distance, flags = self.index.query_path(points, method)
        for column, name in enumerate(INDEPENDENT_PARAMETERS):
            if name in self.parameter_names:
                values[:, self.parameter_names.index(name)] = points[:, column]
        return values, distance, flags


def interpolated_params(library, answer, step_length_m, step_height_m):
    """A ``walktune.params`` document holding a query's interpolated parameter set.

    It carries parameters and coordinates only: ``fit`` and ``provenance`` describe one tuned cycle,
    which an interpolated set is not (the blend is in the query report instead).
    """
    return {
        "format": PARAMS_FORMAT,
        "version": 1,
        "parameters": dict(answer["parameters"]),
        "coordinates": {"step_length_m": float(step_length_m), "step_height_m": float(step_height_m)},
    }
