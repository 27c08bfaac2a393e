"""Draws the planned footprints of the Path Walk panel's path in the 3D viewport (before and after a bake).

The plan stored on the curve (walk_props.stored_plan) holds footprints in the armature space of the
rig it was planned for; they are drawn through that rig's current matrix_world, so they follow the
rig when it moves. Each footprint is an outline from behind the ankle to beyond the toe point, blue
for the left foot and orange for the right, paler when the segments or the panel's settings changed
or a Plan or Bake failed since the plan.

Nothing is drawn, and no handler is added, in a Blender without a window (blender -b).
"""

import math

import bpy
from mathutils import Matrix, Vector

from . import walk_props

_COLORS = {"L": (0.25, 0.55, 1.0, 0.9), "R": (1.0, 0.55, 0.15, 0.9)}
# An old plan (segments or settings changed, or a Plan or Bake failed since) in paler colours of the
# same feet: still plain on the ground, where a failed step's footprints are what the artist looks at.
_STALE_COLORS = {foot: tuple(0.5 * c + 0.5 for c in rgba[:3]) + (0.9,) for foot, rgba in _COLORS.items()}
# Outline of a footprint beyond its two planned points (the ankle's and the toe's ground points),
# in metres of the rig's armature space: the heel sits behind the ankle, the tips of the toes ahead.
_HEEL_BACK_M = 0.07
_TOE_AHEAD_M = 0.05
_HALF_WIDTH_M = 0.045
# Lifted off the ground a little so the outline is not hidden in the floor it stands on.
_LIFT_M = 0.003

CLASSES = ()

_handle = None
# Outline vertices per (plan text, rig matrix) so a redraw does not re-parse the JSON.
_cache = {"key": None, "lines": {}}


def _shader():
    import gpu

    # The built-in's name lost its "3D_" prefix in Blender 4.0.
    for name in ("UNIFORM_COLOR", "3D_UNIFORM_COLOR"):
        try:
            return gpu.shader.from_builtin(name)
        except (ValueError, TypeError):
            continue
    return None


def footprint_outline(step):
    """The closed outline of one footprint (list of (x, y, z) in the plan's space), as line pairs."""
    heading = float(step.get("heading_rad", 0.0))
    # The path module's heading: about +Z from +Y, so heading 0 walks along +Y.
    forward = (-math.sin(heading), math.cos(heading))
    side = (forward[1], -forward[0])
    ankle, toe = step["position"], step.get("toe_position") or step["position"]
    back = (ankle[0] - forward[0] * _HEEL_BACK_M, ankle[1] - forward[1] * _HEEL_BACK_M, ankle[2])
    front = (toe[0] + forward[0] * _TOE_AHEAD_M, toe[1] + forward[1] * _TOE_AHEAD_M, toe[2])
    corners = []
    for base, sign in ((back, 1.0), (front, 1.0), (front, -1.0), (back, -1.0)):
        corners.append((base[0] + sign * side[0] * _HALF_WIDTH_M, base[1] + sign * side[1] * _HALF_WIDTH_M,
                        base[2] + _LIFT_M))
    lines = []
    for i in range(4):
        lines += [corners[i], corners[(i + 1) % 4]]
    return lines


def _lines_for(scene):
    settings = getattr(scene, "walktune_path_walk", None)
    if settings is None or not settings.show_footprints or settings.path is None:
        return {}
    path = settings.path
    text = path.get(walk_props.PLAN_PROPERTY)
    plan = walk_props.stored_plan(path)
    if plan is None:
        return {}
    rig = bpy.data.objects.get(plan.get("rig", ""))
    # Without its rig (renamed or deleted) the plan's space is unknown; draw it where it was planned.
    matrix = rig.matrix_world if rig is not None else Matrix.Identity(4)
    stale = not walk_props.plan_is_current(path, plan, settings)
    key = (text, tuple(tuple(row) for row in matrix), stale)
    if _cache["key"] == key:
        return _cache["lines"]
    lines = {}
    for step in plan.get("footsteps") or []:
        color = (_STALE_COLORS if stale else _COLORS).get(step.get("foot"), _STALE_COLORS["L"])
        lines.setdefault(color, []).extend(tuple(matrix @ Vector(p)) for p in footprint_outline(step))
    _cache["key"], _cache["lines"] = key, lines
    return lines


def draw():
    """The POST_VIEW draw callback."""
    lines = _lines_for(bpy.context.scene)
    if not lines:
        return
    import gpu
    from gpu_extras.batch import batch_for_shader

    shader = _shader()
    if shader is None:
        return
    gpu.state.blend_set('ALPHA')
    gpu.state.line_width_set(2.0)
    for color, coords in lines.items():
        batch = batch_for_shader(shader, 'LINES', {"pos": coords})
        shader.bind()
        shader.uniform_float("color", color)
        batch.draw(shader)
    gpu.state.line_width_set(1.0)
    gpu.state.blend_set('NONE')


def add_handlers():
    global _handle
    if bpy.app.background or _handle is not None:
        return
    _handle = bpy.types.SpaceView3D.draw_handler_add(draw, (), 'WINDOW', 'POST_VIEW')


def remove_handlers():
    global _handle
    if _handle is not None:
        bpy.types.SpaceView3D.draw_handler_remove(_handle, 'WINDOW')
        _handle = None
    _cache["key"], _cache["lines"] = None, {}
