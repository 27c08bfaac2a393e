"""The parameter-set file: format ``walktune.params``, version 1 (JSON).

    {"format": "walktune.params", "version": 1,
     "parameters": {"step_length": 0.8, ... all 194 ...},
     "coordinates": {"step_length_m": 0.71, "step_height_m": 0.107},
     "fit": {"objective", "mpjpe_m", "max_joint_error_m", "evaluations", "seconds", "seed", "threads"},
     "provenance": {"clip", "cycle_start_frame", "cycle_end_frame", "leg_length_m"}}

``fit`` and ``provenance`` are optional. Parameters whose unit is ``leg_length`` are stored as those
relative values (multiples of the skeleton's rest leg length), so one file fits every character. The
``coordinates`` are a step length and height in metres on the skeleton it was made for: those the gait
analysis measured on the MoCap cycle for a tuned set, else (a set from a library query, or written by
hand) those the parameters make. A gait library places a sample by its parameters' own step length and
height, which the procedure realises exactly (see library_file.sample_from_params).

Reading validates field by field and names the file and the field in every complaint. Writing checks
the same rules first and is atomic (temporary file, then rename). The parameter table comes from the
native core (the one place it is defined); it is loaded on first use, so importing this module needs
neither Blender nor the compiled module.
"""

import math

from .atomic import write_json_atomic
from .json_util import FormatError, optional, read_json, require, require_format

__all__ = [
    "FORMAT",
    "VERSION",
    "parameter_table",
    "parameter_names",
    "validate_params_document",
    "read_params",
    "write_params",
    "params_vector",
    "make_params_document",
    "FormatError",
]

FORMAT = "walktune.params"
VERSION = 1

_FIT_FIELDS = (
    ("objective", float),
    ("mpjpe_m", float),
    ("max_joint_error_m", float),
    ("evaluations", int),
    ("seconds", float),
    ("seed", int),
    ("threads", int),
)

_table_cache = []


def parameter_table():
    """Rows of the native parameter table (dicts with name, kind, unit, lower, upper, default, ...)."""
    if not _table_cache:
        from ..native import _native

        _table_cache.append(list(_native.param_table()))
    return _table_cache[0]


def parameter_names():
    return [row["name"] for row in parameter_table()]


def _number(value, source, field):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        kind = "a string" if isinstance(value, str) else ("null" if value is None else type(value).__name__)
        raise FormatError(source, field, "expected a number, found %s (%r)" % (kind, value))
    value = float(value)
    if not math.isfinite(value):
        raise FormatError(source, field, "expected a finite number, found %r" % value)
    return value


def _validate_parameters(doc, source):
    params = require(doc, "parameters", dict, source)
    table = parameter_table()
    known = {row["name"] for row in table}
    unknown = sorted(name for name in params if name not in known)
    if unknown:
        raise FormatError(source, "parameters." + unknown[0],
                          "unknown parameter%s (%s); this walktune has %d parameters, see `walktune params`"
                          % ("s" if len(unknown) > 1 else "", ", ".join(unknown[:5]), len(table)))
    missing = [row["name"] for row in table if row["name"] not in params]
    if missing:
        raise FormatError(source, "parameters." + missing[0],
                          "missing; %d of the %d parameters are absent (%s%s)"
                          % (len(missing), len(table), ", ".join(missing[:5]), ", ..." if len(missing) > 5 else ""))
    out = {}
    for row in table:
        name = row["name"]
        field = "parameters." + name
        value = _number(params[name], source, field)
        if not row["lower"] <= value <= row["upper"]:
            raise FormatError(source, field, "%r is outside its bounds [%r, %r] (%s)"
                              % (value, row["lower"], row["upper"], row["unit"]))
        out[name] = value
    return out


def validate_params_document(doc, source=""):
    """Checks a parameter-set document; returns a clean copy (numbers as floats, known fields only).

    Raises FormatError naming ``source`` and the field for an unknown format or version, a missing,
    extra, non-finite or out-of-bounds parameter, or a bad coordinates/fit/provenance field.
    """
    require_format(doc, FORMAT, (VERSION,), source)
    known_top = {"format", "version", "parameters", "coordinates", "fit", "provenance"}
    extra = sorted(k for k in doc if k not in known_top)
    if extra:
        raise FormatError(source, extra[0], "unknown field (a %s v%d file has %s)"
                          % (FORMAT, VERSION, ", ".join(sorted(known_top))))
    out = {"format": FORMAT, "version": VERSION, "parameters": _validate_parameters(doc, source)}

    coords = require(doc, "coordinates", dict, source)
    out["coordinates"] = {}
    for axis in ("step_length_m", "step_height_m"):
        value = _number(require(doc, "coordinates." + axis, float, source, finite=False), source,
                        "coordinates." + axis)
        if not value > 0.0:
            raise FormatError(source, "coordinates." + axis, "%r must be > 0 (metres)" % value)
        out["coordinates"][axis] = value
    extra = sorted(k for k in coords if k not in ("step_length_m", "step_height_m"))
    if extra:
        raise FormatError(source, "coordinates." + extra[0], "unknown field (expected step_length_m, step_height_m)")

    fit = optional(doc, "fit", dict, None, source)
    if fit is not None:
        out["fit"] = {}
        for name, kind in _FIT_FIELDS:
            field = "fit." + name
            value = require(doc, field, kind, source)
            if kind is float:
                value = _number(value, source, field)
            if name in ("mpjpe_m", "max_joint_error_m", "seconds", "objective") and value < 0:
                raise FormatError(source, field, "%r must not be negative" % value)
            if name in ("evaluations", "seed") and value < 0:
                raise FormatError(source, field, "%r must not be negative" % value)
            if name == "threads" and value < 1:
                raise FormatError(source, field, "%r must be at least 1" % value)
            out["fit"][name] = value
        extra = sorted(k for k in fit if k not in dict(_FIT_FIELDS))
        if extra:
            raise FormatError(source, "fit." + extra[0], "unknown field (expected %s)"
                              % ", ".join(n for n, _ in _FIT_FIELDS))

    prov = optional(doc, "provenance", dict, None, source)
    if prov is not None:
        clip = require(doc, "provenance.clip", str, source)
        start = require(doc, "provenance.cycle_start_frame", int, source, minimum=0)
        end = require(doc, "provenance.cycle_end_frame", int, source, minimum=0)
        if end <= start:
            raise FormatError(source, "provenance.cycle_end_frame",
                              "%d is not after cycle_start_frame %d" % (end, start))
        leg = _number(require(doc, "provenance.leg_length_m", float, source, finite=False), source,
                      "provenance.leg_length_m")
        if not leg > 0.0:
            raise FormatError(source, "provenance.leg_length_m", "%r must be > 0 (metres)" % leg)
        out["provenance"] = {"clip": clip, "cycle_start_frame": start, "cycle_end_frame": end,
                             "leg_length_m": leg}
        # The library records which parameter file a sample came from; keep that optional field.
        params_file = optional(doc, "provenance.params_file", str, None, source)
        if params_file is not None:
            out["provenance"]["params_file"] = params_file
        extra = sorted(k for k in prov
                       if k not in ("clip", "cycle_start_frame", "cycle_end_frame", "leg_length_m", "params_file"))
        if extra:
            raise FormatError(source, "provenance." + extra[0], "unknown field")
    return out


def read_params(path):
    """Reads and validates a walktune.params file; returns the clean document (see validate_params_document)."""
    return validate_params_document(read_json(path), str(path))


def write_params(path, doc):
    """Validates ``doc`` and writes it atomically; returns the path. Invalid documents are not written."""
    clean = validate_params_document(doc, str(path))
    return write_json_atomic(path, clean)


def params_vector(doc):
    """The 194 values of a (validated) document as a numpy array in table order."""
    import numpy as np

    params = doc["parameters"]
    return np.array([float(params[name]) for name in parameter_names()], dtype=float)


def make_params_document(values, leg_length_m, fit=None, provenance=None, coordinates=None):
    """A walktune.params document from a vector in table order, for a skeleton of ``leg_length_m``.

    ``coordinates`` ({"step_length_m", "step_height_m"}, metres, e.g. measured on a MoCap cycle)
    default to the step length and height the parameters make on that skeleton.
    """
    names = parameter_names()
    values = [float(v) for v in values]
    if len(values) != len(names):
        raise ValueError("expected %d parameter values, got %d" % (len(names), len(values)))
    if not (isinstance(leg_length_m, (int, float)) and leg_length_m > 0 and math.isfinite(leg_length_m)):
        raise ValueError("leg_length_m must be a positive number of metres, got %r" % (leg_length_m,))
    params = dict(zip(names, values))
    doc = {
        "format": FORMAT,
        "version": VERSION,
        "parameters": params,
        "coordinates": dict(coordinates) if coordinates is not None else {
            "step_length_m": params["step_length"] * leg_length_m,
            "step_height_m": params["step_height"] * leg_length_m,
        },
    }
    if fit is not None:
        doc["fit"] = dict(fit)
    if provenance is not None:
        doc["provenance"] = dict(provenance)
    return validate_params_document(doc, "<new parameter set>")
