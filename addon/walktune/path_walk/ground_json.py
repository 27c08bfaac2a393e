"""The "ground" of a PATH.json (or of plan()/walk(ground=...)): a triangle mesh or a regular height
field the footprints are cast onto, validated with the field and index named.

    {"mesh": {"vertices": [[x, y, z], ...], "triangles": [[i, j, k], ...]}}
    {"height_field": {"origin": [x0, y0], "cell_m": c, "heights": [[h00, h01, ...], [h10, ...], ...]}}

Metres, Z up, in the path's space. heights[i][j] is the ground at (x0 + j * c, y0 + i * c): rows run
along +Y, columns along +X. Triangle indices count from 0. Triangles with no area are skipped.
"""

import math

import numpy as np

from .errors import PathWalkError

KINDS = ("mesh", "height_field")
_FIELDS = {"mesh": ("vertices", "triangles"), "height_field": ("origin", "cell_m", "heights")}


def _is_number(v):
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool) and math.isfinite(float(v))


def _rows(value, width, where, what):
    """An (N, width) array of `value`, or an error naming the first entry that is not `what`."""
    if (isinstance(value, np.ndarray) and value.ndim == 2 and len(value) and (width is None or value.shape[1] == width)
            and np.issubdtype(value.dtype, np.number) and np.isfinite(value).all()):
        return value  # A scene's mesh arrays: checked whole, not row by row.
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if not isinstance(value, (list, tuple)) or not value:
        raise PathWalkError("%s: expected a non-empty list of %s" % (where, what))
    for i, row in enumerate(value):
        if isinstance(row, np.ndarray):
            row = row.tolist()
        ok = isinstance(row, (list, tuple)) and (width is None or len(row) == width)
        ok = ok and all(_is_number(v) for v in row)
        if not ok:
            raise PathWalkError("%s[%d]: expected %s, found %r" % (where, i, what, row))
    return value


def _mesh(obj, where):
    vertices = np.asarray(_rows(obj.get("vertices"), 3, where + ".vertices",
                                "[x, y, z], three finite numbers in metres"), dtype=float)
    triangles = _rows(obj.get("triangles"), 3, where + ".triangles", "[i, j, k], three vertex indices")
    triangles = np.asarray(triangles, dtype=float)
    if not np.all(triangles == np.round(triangles)):
        i, k = np.argwhere(triangles != np.round(triangles))[0]
        raise PathWalkError("%s.triangles[%d][%d]: %r is not a whole vertex index" % (where, i, k, triangles[i, k]))
    bad = np.argwhere((triangles < 0) | (triangles >= len(vertices)))
    if len(bad):
        i, k = bad[0]
        raise PathWalkError("%s.triangles[%d][%d]: %d is not a vertex index (there are %d vertices)"
                            % (where, i, k, int(triangles[i, k]), len(vertices)))
    return {"vertices": vertices, "triangles": triangles.astype(np.int64)}


def _height_field(obj, where):
    origin = obj.get("origin")
    if not (isinstance(origin, (list, tuple, np.ndarray)) and len(origin) == 2 and all(_is_number(v) for v in origin)):
        raise PathWalkError("%s.origin: expected [x0, y0], two finite numbers in metres, found %r" % (where, origin))
    cell = obj.get("cell_m")
    if not (_is_number(cell) and float(cell) > 0):
        raise PathWalkError("%s.cell_m: expected a positive number of metres, found %r" % (where, cell))
    heights = _rows(obj.get("heights"), None, where + ".heights", "a row of finite heights in metres")
    if len(heights) < 2:
        raise PathWalkError("%s.heights: at least 2 rows are needed, found %d" % (where, len(heights)))
    for i, row in enumerate(heights):
        if len(row) != len(heights[0]) or len(row) < 2:
            raise PathWalkError("%s.heights[%d]: %d values; every row needs the same count, at least 2 (row 0 has %d)"
                                % (where, i, len(row), len(heights[0])))
    return {"origin": [float(origin[0]), float(origin[1])], "cell_m": float(cell),
            "heights": np.asarray(heights, dtype=float)}


def ground_from_json(doc, source="path", where="ground"):
    """The validated ground of a document's "ground" field: {"mesh": {...}} or {"height_field": {...}},
    with numpy arrays in it. Unknown fields, a missing or second kind, bad numbers or indices are
    refused with `source` and the field named."""
    prefix = "%s: %s" % (source, where)
    if not isinstance(doc, dict):
        raise PathWalkError("%s: expected an object with \"mesh\" or \"height_field\"" % prefix)
    kinds = [k for k in KINDS if k in doc]
    unknown = sorted(set(doc) - set(KINDS))
    if unknown:
        raise PathWalkError("%s: unknown field %s (known: %s)" % (prefix, ", ".join(repr(u) for u in unknown),
                                                                   ", ".join(KINDS)))
    if len(kinds) != 1:
        raise PathWalkError("%s: expected exactly one of \"mesh\" and \"height_field\", found %s"
                            % (prefix, " and ".join(kinds) if kinds else "neither"))
    kind = kinds[0]
    body = doc[kind]
    if not isinstance(body, dict):
        raise PathWalkError("%s.%s: expected an object with %s" % (prefix, kind, ", ".join(_FIELDS[kind])))
    unknown = sorted(set(body) - set(_FIELDS[kind]))
    if unknown:
        raise PathWalkError("%s.%s: unknown field %s (known: %s)" % (prefix, kind, ", ".join(repr(u) for u in unknown),
                                                                      ", ".join(_FIELDS[kind])))
    for field in _FIELDS[kind]:
        if field not in body:
            raise PathWalkError("%s.%s.%s: missing" % (prefix, kind, field))
    parse = _mesh if kind == "mesh" else _height_field
    return {kind: parse(body, "%s.%s" % (prefix, kind))}


def ground_surface(ground, source="path"):
    """A native GroundSurface from a ground document (validated here) or a GroundSurface itself; None
    for None."""
    from ..native import _native

    if ground is None or isinstance(ground, _native.GroundSurface):
        return ground
    ground = ground_from_json(ground, source)
    try:
        if "mesh" in ground:
            m = ground["mesh"]
            return _native.ground_from_mesh(np.ascontiguousarray(m["vertices"]), np.ascontiguousarray(m["triangles"]),
                                            "%s: ground.mesh" % source)
        h = ground["height_field"]
        return _native.ground_from_height_field(h["origin"][0], h["origin"][1], h["cell_m"],
                                                np.ascontiguousarray(h["heights"]), "%s: ground.height_field" % source)
    except _native.Error as exc:
        raise PathWalkError(str(exc)) from None
