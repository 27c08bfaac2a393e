"""Validated JSON reading: every complaint names the file and the field path.

Parameter sets and libraries are JSON files that users edit and pipelines generate; when one is wrong
the message must say where, e.g. ``walk.json: fit.mpjpe_m: expected a number, found a string ('abc')``.
Field paths are dotted names with list indices: ``samples[3].params``.

    doc = read_json(path)
    version = require_format(doc, "walktune.params", (1,), source=path)
    mpjpe = require(doc, "fit.mpjpe_m", float, source=path, minimum=0.0)
"""

import json
import math
import re

__all__ = [
    "FormatError",
    "read_json",
    "loads_json",
    "require",
    "optional",
    "require_numbers",
    "require_format",
    "to_jsonable",
    "stable_floats",
]


class FormatError(ValueError):
    """A file's content is not what its format requires. ``source`` and ``field`` say where."""

    def __init__(self, source, field, message):
        self.source = source or ""
        self.field = field or ""
        self.message = message
        super().__init__(": ".join(part for part in (self.source, self.field, message) if part))


def loads_json(text, source=""):
    """Parses JSON text; a syntax error becomes a FormatError naming ``source``, line and column."""
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        where = "%s:%d:%d" % (source or "<json>", exc.lineno, exc.colno)
        raise FormatError(where, "", "invalid JSON: %s" % exc.msg) from None


def read_json(path):
    """Reads and parses a UTF-8 JSON file. OSError propagates; bad content raises FormatError."""
    with open(path, "rb") as f:
        data = f.read()
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise FormatError(str(path), "", "not UTF-8 text (byte %d)" % exc.start) from None
    return loads_json(text, str(path))


_TOKEN = re.compile(r"([^.\[\]]+)|\[(\d+)\]")


def _split_path(field):
    parts = []
    pos = 0
    while pos < len(field):
        if field[pos] == "." and parts:
            pos += 1
        match = _TOKEN.match(field, pos)
        if not match:
            raise ValueError("invalid field path %r" % field)
        parts.append(match.group(1) if match.group(1) is not None else int(match.group(2)))
        pos = match.end()
    if not parts:
        raise ValueError("empty field path")
    return parts


_MISSING = object()


def _lookup(obj, field, source):
    """The value at ``field`` or _MISSING when the last part is absent; a wrong container is an error."""
    current = obj
    walked = ""
    for part in _split_path(field):
        if isinstance(part, int):
            if not isinstance(current, list):
                raise FormatError(source, walked, "expected a list, found %s" % _describe(current))
            if part >= len(current):
                return _MISSING
            current = current[part]
            walked += "[%d]" % part
        else:
            if not isinstance(current, dict):
                raise FormatError(source, walked or "(top level)",
                                  "expected an object, found %s" % _describe(current))
            if part not in current:
                return _MISSING
            current = current[part]
            walked = part if not walked else walked + "." + part
    return current


_KIND_NAMES = {float: "a number", int: "an integer", str: "a string", bool: "true or false",
               list: "a list", dict: "an object", type(None): "null"}


def _kind_name(kind):
    if isinstance(kind, tuple):
        return " or ".join(_kind_name(k) for k in kind)
    return _KIND_NAMES.get(kind, kind.__name__)


def _describe(value):
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "a boolean (%s)" % ("true" if value else "false")
    if isinstance(value, (int, float)):
        return "a number (%r)" % value
    if isinstance(value, str):
        return "a string (%r)" % (value if len(value) <= 40 else value[:37] + "...")
    if isinstance(value, list):
        return "a list of %d" % len(value)
    if isinstance(value, dict):
        return "an object"
    return type(value).__name__


def _matches(value, kind):
    # JSON has one number type: an int is a valid float, but a bool is neither.
    if isinstance(value, bool):
        return kind is bool
    if kind is float:
        return isinstance(value, (int, float))
    if kind is int:
        return isinstance(value, int)
    return isinstance(value, kind)


def _check(value, field, kind, source, minimum, maximum, choices, length, finite):
    kinds = kind if isinstance(kind, tuple) else (kind,)
    if not any(_matches(value, k) for k in kinds):
        raise FormatError(source, field, "expected %s, found %s" % (_kind_name(kind), _describe(value)))
    if kind is float and not isinstance(value, bool):
        value = float(value)
    if isinstance(value, float) and finite and not math.isfinite(value):
        raise FormatError(source, field, "expected a finite number, found %r" % value)
    if minimum is not None and value < minimum:
        raise FormatError(source, field, "%r is below the minimum %r" % (value, minimum))
    if maximum is not None and value > maximum:
        raise FormatError(source, field, "%r is above the maximum %r" % (value, maximum))
    if choices is not None and value not in choices:
        raise FormatError(source, field, "%r is not one of %s" % (value, ", ".join(repr(c) for c in choices)))
    if length is not None and len(value) != length:
        raise FormatError(source, field, "expected %d entries, found %d" % (length, len(value)))
    return value


def require(obj, field, kind, source="", *, minimum=None, maximum=None, choices=None, length=None,
            finite=True):
    """The value at ``field`` (a path like ``"fit.mpjpe_m"``), checked; FormatError when absent or wrong.

    ``kind`` is a type or a tuple of types (float accepts JSON integers and returns a float; int and
    float refuse booleans). ``minimum``/``maximum`` bound numbers, ``choices`` lists allowed values,
    ``length`` fixes the size of a list or string, and non-finite floats are refused unless
    ``finite=False``.
    """
    value = _lookup(obj, field, source)
    if value is _MISSING:
        raise FormatError(source, field, "missing (expected %s)" % _kind_name(kind))
    return _check(value, field, kind, source, minimum, maximum, choices, length, finite)


def optional(obj, field, kind, default=None, source="", **checks):
    """Like require(), but returns ``default`` when the field is absent (not when it is null)."""
    value = _lookup(obj, field, source)
    if value is _MISSING:
        return default
    return _check(value, field, kind, source, checks.get("minimum"), checks.get("maximum"),
                  checks.get("choices"), checks.get("length"), checks.get("finite", True))


def require_numbers(obj, field, source="", *, length=None, minimum=None, maximum=None):
    """A list of finite numbers at ``field``, as floats; each bad entry is named by its index."""
    values = require(obj, field, list, source, length=length)
    return [
        _check(v, "%s[%d]" % (field, i), float, source, minimum, maximum, None, None, True)
        for i, v in enumerate(values)
    ]


def require_format(obj, name, versions, source=""):
    """Checks the ``format`` and ``version`` fields of a document; returns the version.

    ``versions`` lists the versions this code reads, so a file from a newer release says so instead of
    failing somewhere inside.
    """
    if not isinstance(obj, dict):
        raise FormatError(source, "(top level)", "expected an object, found %s" % _describe(obj))
    found = require(obj, "format", str, source)
    if found != name:
        raise FormatError(source, "format", "expected %r, found %r (not a %s file)" % (name, found, name))
    version = require(obj, "version", int, source)
    if version not in versions:
        raise FormatError(source, "version", "version %d is not supported (this walktune reads %s)"
                          % (version, ", ".join(str(v) for v in versions)))
    return version


def to_jsonable(obj):
    """A copy of ``obj`` made of dicts, lists, str, int, float, bool and None.

    Converts numpy arrays and scalars (numpy is not imported here; they are recognised by their
    ``tolist``), tuples and sets (sorted), and os.PathLike paths.
    """
    if obj is None or isinstance(obj, (bool, int, float, str)):
        return obj
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, (set, frozenset)):
        return sorted(to_jsonable(v) for v in obj)
    if hasattr(obj, "tolist"):
        return to_jsonable(obj.tolist())
    if hasattr(obj, "__fspath__"):
        return obj.__fspath__()
    raise TypeError("cannot write %s as JSON" % type(obj).__name__)


def stable_floats(obj, digits=10):
    """``obj`` (made JSON-able) with every float rounded to ``digits`` significant digits.

    For printed reports: values that differ only by floating-point noise print the same, so outputs
    can be compared across runs and machines. NaN and infinity become None (they are not JSON).
    Not for files that must round-trip exactly (write_json_atomic keeps full precision).
    """
    obj = to_jsonable(obj)
    if isinstance(obj, float):
        if not math.isfinite(obj):
            return None
        rounded = float("%.*g" % (digits, obj))
        return 0.0 if rounded == 0.0 else rounded  # Drops the sign of -0.0.
    if isinstance(obj, dict):
        return {k: stable_floats(v, digits) for k, v in obj.items()}
    if isinstance(obj, list):
        return [stable_floats(v, digits) for v in obj]
    return obj
