"""Draws the planned footprints of the Path Walk panel's path in the 3D viewport (before and after a bake).

The plan stored on the curve (walk_props.stored_plan) holds footprints in the armature space of the
rig it was planned for; they are drawn through that rig's current matrix_world, so they follow the
rig when it moves. Each footprint is the outline of the sole rectangle the planner kept the soles apart
with (the plan's ``sole_m``: from behind the heel to beyond the toes), on the ground it stands on
(pitched with it on a slope), blue for the left foot and orange for the right, paler when the segments
or the panel's settings changed or a Plan or Bake failed since the plan.

Nothing is drawn, and no handler is added, in a Blender without a window (blender -b).
"""

import math

import bpy
from mathutils import Matrix, Vector

from .. import walk_checks
from . import walk_props

_COLORS = {"L": (0.25, 0.55, 1.0, 0.9), "R": (1.0, 0.55, 0.15, 0.9)}
# An old plan (segments or settings changed, or a Plan or Bake failed since) in paler colours of the
# same feet: still plain on the ground, where a failed step's footprints are what the artist looks at.
_STALE_COLORS = {foot: tuple(0.5 * c + 0.5 for c in rgba[:3]) + (0.9,) for foot, rgba in _COLORS.items()}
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


def footprint_outline(step, sole):
    """The closed outline of one footprint (list of (x, y, z) in the plan's space, as line pairs): the
    sole rectangle `sole` ([heel_m, front_m, half_width_m], walk_checks.plan_soles) about the ground
    point under its ankle, along its heading, on its ground's slope (pitch_rad, toes up > 0)."""
    heading = float(step.get("heading_rad", 0.0))
    position = step["position"]
    # The path module's heading: about +Z from +Y, so heading 0 walks along +Y.
    forward = (-math.sin(heading), math.cos(heading))
    slope = math.tan(float(step.get("pitch_rad", 0.0)))
    corners = []
    for x, y in walk_checks.sole_corners(position, heading, sole):
        along = (x - position[0]) * forward[0] + (y - position[1]) * forward[1]
        corners.append((float(x), float(y), position[2] + slope * along + _LIFT_M))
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
    try:
        soles = walk_checks.plan_soles(plan)
    except walk_checks.WalkCheckError:
        soles = None  # A plan stored before it kept its soles: the panel asks to plan again.
    for step in (plan.get("footsteps") or []) if soles is not None else []:
        if step.get("foot") not in soles:
            continue
        color = (_STALE_COLORS if stale else _COLORS)[step["foot"]]
        outline = footprint_outline(step, soles[step["foot"]])
        lines.setdefault(color, []).extend(tuple(matrix @ Vector(p)) for p in outline)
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
