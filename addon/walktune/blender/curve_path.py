"""A Blender curve as the polyline a path walk follows, in the armature space of the rig that walks it.

The path is the curve's one spline as drawn (Bezier sampled at the curve's own preview resolution,
Poly through its points, NURBS through Blender's evaluation), in world space through the curve
object's matrix_world, then mapped into the rig's armature space through the inverse of the rig
object's matrix_world: the walk is generated in armature space, where the rig's rest pose lives.

The planner's lengths (step lengths, the segments' arc lengths) are in that space too. A uniformly
scaled rig has its metres divided by its scale there, which segments_in_armature_space undoes on the
segments; a rig with non-uniform scale, shear or a mirror has no length that means the same in every
direction, so it is refused with a message saying what to apply.
"""

import bpy
import numpy as np
from mathutils import Vector, geometry

# Relative spread of the rig's axis scales tolerated as "uniform" (float noise of rotated matrices).
_UNIFORM_TOLERANCE = 1e-4
# Consecutive points closer than this (metres, world) are one point; a polyline needs distinct points.
_MERGE_DISTANCE = 1e-6


class PathError(ValueError):
    """The curve or the rig cannot carry a path walk; the message names the object and what to fix."""


def _bezier_points(spline, resolution):
    points = spline.bezier_points
    pairs = list(zip(points[:-1], points[1:]))
    if spline.use_cyclic_u and len(points) > 1:
        pairs.append((points[-1], points[0]))
    out = [points[0].co.copy()]
    for a, b in pairs:
        samples = geometry.interpolate_bezier(a.co, a.handle_right, b.handle_left, b.co, resolution + 1)
        out.extend(samples[1:])
    return out


def _evaluated_points(curve_obj):
    # NURBS: Blender's own evaluation. The evaluated mesh is the spline's wire only when the curve
    # has no surface (bevel, extrude), so those are refused rather than read as a jumble of vertices.
    data = curve_obj.data
    if data.bevel_depth > 0.0 or data.extrude > 0.0 or getattr(data, "bevel_object", None) is not None:
        raise PathError("path curve %r: a NURBS path with bevel or extrude cannot be read as a line; "
                        "remove the bevel/extrude or convert the curve to Bezier" % curve_obj.name)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    evaluated = curve_obj.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    try:
        count = len(mesh.vertices)
        flat = np.empty(count * 3)
        mesh.vertices.foreach_get("co", flat)
        return [Vector(p) for p in flat.reshape(-1, 3)]
    finally:
        evaluated.to_mesh_clear()


def local_points(curve_obj):
    """The curve's single spline as a list of points in the curve object's local space."""
    if curve_obj is None or curve_obj.type != 'CURVE':
        raise PathError("path %r is not a curve object" % getattr(curve_obj, "name", curve_obj))
    splines = curve_obj.data.splines
    if len(splines) != 1:
        raise PathError("path curve %r has %d splines; a path is one spline (separate or join them)"
                        % (curve_obj.name, len(splines)))
    spline = splines[0]
    if spline.type == 'BEZIER':
        if len(spline.bezier_points) < 2:
            raise PathError("path curve %r: its spline has fewer than 2 points" % curve_obj.name)
        return _bezier_points(spline, max(1, curve_obj.data.resolution_u))
    if spline.type == 'POLY':
        if len(spline.points) < 2:
            raise PathError("path curve %r: its spline has fewer than 2 points" % curve_obj.name)
        points = [Vector(p.co[:3]) for p in spline.points]
        if spline.use_cyclic_u:
            points.append(points[0].copy())
        return points
    if spline.type == 'NURBS':
        return _evaluated_points(curve_obj)
    raise PathError("path curve %r: spline type %s is not supported (use Bezier, Poly or NURBS)"
                    % (curve_obj.name, spline.type))


def _merged(points):
    keep = [points[0]]
    for p in points[1:]:
        if np.linalg.norm(p - keep[-1]) > _MERGE_DISTANCE:
            keep.append(p)
    return np.array(keep)


def world_points(curve_obj):
    """(N, 3) world-space points of the path curve, consecutive duplicates merged."""
    matrix = curve_obj.matrix_world if curve_obj is not None and curve_obj.type == 'CURVE' else None
    points = local_points(curve_obj)
    world = np.array([tuple(matrix @ p) for p in points], dtype=float)
    if not np.all(np.isfinite(world)):
        raise PathError("path curve %r: its points are not finite" % curve_obj.name)
    world = _merged(world)
    if len(world) < 2:
        raise PathError("path curve %r: all its points coincide" % curve_obj.name)
    return world


def path_length(curve_obj):
    """Horizontal arc length of the path in world metres: what the segments' start_m measure."""
    points = world_points(curve_obj)
    return float(np.linalg.norm(np.diff(points[:, :2], axis=0), axis=1).sum())


def rig_scale(rig_obj):
    """The rig object's uniform world scale; PathError for non-uniform scale, shear or a mirror."""
    if rig_obj is None or rig_obj.type != 'ARMATURE':
        raise PathError("rig %r is not an armature object" % getattr(rig_obj, "name", rig_obj))
    basis = np.array(rig_obj.matrix_world.to_3x3(), dtype=float)
    gram = basis.T @ basis
    scales = np.sqrt(np.diag(gram))
    if not np.all(np.isfinite(basis)) or scales.min() <= 0.0:
        raise PathError("rig %r has a degenerate transform (a zero scale)" % rig_obj.name)
    uniform = scales.max() - scales.min() <= _UNIFORM_TOLERANCE * scales.max()
    # Off-diagonal terms of B^T B are zero exactly when the axes stay perpendicular (no shear).
    sheared = np.abs(gram - np.diag(np.diag(gram))).max() > _UNIFORM_TOLERANCE * scales.max() ** 2
    if not uniform or sheared:
        raise PathError(
            "rig %r has non-uniform scale %s in world space (it or a parent); a walk needs the same "
            "scale on every axis: apply the scale (Object > Apply > Scale) or scale it uniformly"
            % (rig_obj.name, "(%s)" % ", ".join("%.4g" % s for s in scales)))
    if np.linalg.det(basis) < 0.0:
        raise PathError("rig %r is mirrored (negative scale); left and right would swap: apply the scale "
                        "or remove the negative scale" % rig_obj.name)
    return float(scales.mean())


def armature_points(curve_obj, rig_obj):
    """(points, scale): the path in the rig's armature space ((N, 3) array) and the rig's world scale."""
    scale = rig_scale(rig_obj)
    world = world_points(curve_obj)
    inverse = np.array(rig_obj.matrix_world.inverted(), dtype=float)
    local = world @ inverse[:3, :3].T + inverse[:3, 3]
    return local, scale


def segments_in_armature_space(segments, scale):
    """Segments (metres, world) with every length divided by the rig's world `scale`."""
    keys = ("start_m", "step_length_m", "step_height_m", "rise_m")
    return [dict(seg, **{k: float(seg[k]) / scale for k in keys if k in seg}) for seg in segments]
