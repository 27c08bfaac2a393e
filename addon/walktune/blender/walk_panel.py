"""The "Path Walk" panel of the Walk tab: pick the rig and the path curve, edit the path's segments
(start along the path, step length, step height, rise), plan the footprints (drawn in the viewport),
bake the walk with progress, remove it; shows the baked Action, the planner's warnings, how much
each segment's steps were stretched, why the last Plan or Bake failed, and a rig that cannot walk
for its scale."""

import textwrap

import bpy

from . import curve_path, walk_ops, walk_props

_MAX_WARNINGS = 6
# A failure's message is cut after this many lines (the whole of it is in the Info editor).
_MAX_ERROR_LINES = 16


def _short(metres):
    return ("%.3f" % metres).rstrip("0").rstrip(".")


class WALKTUNE_UL_walk_segments(bpy.types.UIList):
    """The path's segments, one row each, by where they start; the active one is edited below"""

    bl_idname = "WALKTUNE_UL_walk_segments"

    def draw_item(self, _context, layout, _data, item, _icon, _active_data, _active_prop, index=0):
        # Four number columns do not fit the sidebar's default width (their values were cut), so a
        # row names the segment and the fields below edit it.
        layout.label(text="%d: from %s m" % (index, _short(item.start_m)))


def _draw_active_segment(layout, path):
    index = path.walktune_segment_index
    if not 0 <= index < len(path.walktune_segments):
        return
    segment = path.walktune_segments[index]
    col = layout.column(align=True)
    col.label(text="Segment %d" % index)
    start = col.row(align=True)
    start.enabled = index > 0  # The first segment starts where the path does.
    start.prop(segment, "start_m")
    col.prop(segment, "step_length_m")
    col.prop(segment, "step_height_m")
    col.prop(segment, "rise_m")


def _draw_plan(layout, context, settings, path, plan):
    col = layout.box().column(align=True)
    # As walk_props.plan_is_current, saying what made the plan old: a failure (with these segments and
    # settings) first, since planning again is what failed.
    changed = walk_props.plan_changes(path, plan, settings)
    failed = walk_props.current_error(path, bpy.data.objects.get(plan.get("rig", "")), settings)
    col.label(text="%d footprints" % len(plan.get("footsteps") or []),
              icon='ERROR' if changed or failed else 'CHECKMARK')
    if failed:
        col.label(text="Old plan: %s failed" % failed.get("operation", "Plan"), icon='BLANK1')
    elif changed:
        _draw_lines(col, "%s changed: plan again" % ", ".join(changed), context, _MAX_ERROR_LINES,
                    first_icon='BLANK1')
    col.prop(settings, "show_footprints")
    for seg in plan.get("segments") or []:
        stretch = seg.get("stretch", 1.0)
        percent = int(round(100.0 * (stretch - 1.0)))
        col.label(text="%d: %d steps, %.3f m" % (seg.get("index", 0), seg.get("step_count", 0),
                                                 seg.get("step_length_m", 0.0)),
                  icon='ERROR' if abs(stretch - 1.0) > 0.1 else 'BLANK1')
        # The stretch only where there is one; its own line, so the lines fit the default width.
        if percent:
            col.label(text="stretched %+d%%" % percent, icon='BLANK1')
    if plan.get("turning_steps"):
        col.label(text="%d turning steps" % plan["turning_steps"], icon='BLANK1')
    _draw_warnings(col, plan.get("warnings") or [], context)


def _draw_lines(col, text, context, limit, first_icon='ERROR'):
    """`text` wrapped, at most `limit` lines, the first with `first_icon`."""
    lines = _wrapped(text, context)
    if len(lines) > limit:
        lines = lines[:limit - 1] + ["... (all in Info editor)"]
    for k, line in enumerate(lines):
        col.label(text=line, icon=first_icon if k == 0 else 'BLANK1')


def _draw_failure(layout, context, error):
    """Why a Plan or Bake failed, in the alert colour, where `layout` is: beside what fixes it."""
    col = layout.column(align=True)
    col.alert = True
    col.label(text="%s failed:" % error.get("operation", "Plan"), icon='ERROR')
    _draw_lines(col, error.get("message", "?"), context, _MAX_ERROR_LINES, first_icon='BLANK1')


def rig_problem(rig):
    """Why `rig` cannot walk as it is placed (a scale that differs between axes, a mirror), or None.
    Cheap (one matrix), for the panel to say it before Plan is pressed."""
    if rig is None or rig.type != 'ARMATURE':
        return None
    try:
        curve_path.rig_scale(rig)
    except curve_path.PathError as exc:
        return str(exc)
    return None


# The room for a line of text in a box beside an icon: the region's width less the margins (the tab
# strip, the panel's, the box's, the icon's); a little less than Blender leaves, so no line is cut.
_MARGIN_PX = 95
# Without a window blf has no font to measure with: about 7 px a character (a wide estimate).
_CHAR_PX = 7.0
# The interface font's size in points at UI scale 1.
_FONT_POINTS = 11.0

# Characters of an object's name on a line of its own in a box, beside an icon's room.
_NAME_CHARS = 18


def _wrapped(text, context):
    """`text` in lines that fit the sidebar inside a box beside an icon: labels do not wrap, and a
    message cut in the middle (Blender elides there) loses the part that says what to do."""
    scale = context.preferences.system.ui_scale or 1.0  # 0 in a Blender without a window.
    region = context.region
    width = region.width if region is not None and region.type == 'UI' else 220 * scale
    room = width - _MARGIN_PX * scale
    measure = _text_width(scale)
    if measure is None:
        return textwrap.wrap(text, max(16, int(room / (_CHAR_PX * scale)))) or [""]
    lines = [""]
    for word in text.split():
        joined = lines[-1] + " " + word if lines[-1] else word
        if measure(joined) <= room:
            lines[-1] = joined
            continue
        lines.append("")
        # A word wider than a line (a long field name) goes in pieces, each on a line of its own.
        while measure(word) > room and len(word) > 1:
            cut = max([1] + [k for k in range(2, len(word)) if measure(word[:k]) <= room])
            lines[-1], word = word[:cut], word[cut:]
            lines.append("")
        lines[-1] = word
    return [line for line in lines if line] or [""]


def _text_width(scale):
    """A function giving a text's width in pixels in the interface font, or None without a window
    (blf then has no font loaded and measures every text 0 wide)."""
    import blf

    blf.size(0, _FONT_POINTS * scale)
    if blf.dimensions(0, "walk")[0] <= 0:
        return None
    return lambda text: blf.dimensions(0, text)[0]


def _draw_warnings(col, warnings, context):
    for warning in warnings[:_MAX_WARNINGS]:
        _draw_lines(col, warning, context, _MAX_ERROR_LINES)
    if len(warnings) > _MAX_WARNINGS:
        col.label(text="... %d more warnings" % (len(warnings) - _MAX_WARNINGS))


def _draw_bake(layout, context, bake, plan):
    col = layout.box().column(align=True)
    action = bake.get("action", "?")
    present = action in bpy.data.actions
    col.label(text="Baked Action:" if present else "Baked Action (missing):", icon='ACTION' if present else 'ERROR')
    for line in textwrap.wrap(action, _NAME_CHARS, break_on_hyphens=False) or ["?"]:
        col.label(text=line, icon='BLANK1')
    start = int(bake.get("frame_start", 1))
    col.label(text="Frames %d-%d" % (start, start + int(bake.get("frame_count", 1)) - 1), icon='BLANK1')
    col.label(text="%d footprints" % bake.get("footsteps", 0), icon='BLANK1')
    col.label(text="Library: %s" % _library_name(bake.get("library", "?")), icon='BLANK1')
    # The planner's warnings are the plan's too, and said there; these are the bake's own.
    planned = set((plan or {}).get("warnings") or [])
    _draw_warnings(col, [w for w in bake.get("warnings") or [] if w not in planned], context)


def _library_name(label):
    return {"default library": "default", "scene library": "scene"}.get(label, label)


class WALKTUNE_PT_path_walk(bpy.types.Panel):
    """Walk a rig along a path curve with per-segment step length, step height and rise"""

    bl_idname = "WALKTUNE_PT_path_walk"
    bl_label = "Path Walk"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "Walk"

    def draw(self, context):
        draw_path_walk(self.layout, context)


def _draw_hint(layout, context, field, missing, hint, input_error):
    """Under the field `field`: why the last Plan or Bake failed for want of it, or else, while it
    is missing, what to pick there. Said once, here, and not again by the buttons."""
    if input_error is not None and input_error.get("field") == field:
        _draw_failure(layout, context, input_error)
    elif missing:
        layout.label(text=hint, icon='INFO')


def draw_path_walk(layout, context):
    """The Path Walk panel's content, into `layout`; every line fits the sidebar at its default width."""
    settings = context.scene.walktune_path_walk
    input_error = walk_props.current_input_error(context.scene)
    col = layout.column(align=True)
    col.prop(settings, "rig", icon='ARMATURE_DATA')
    _draw_hint(col, context, "rig", settings.rig is None, "Pick the rig that walks", input_error)
    problem = rig_problem(settings.rig)
    if problem is not None:
        sub = col.column(align=True)
        sub.alert = True
        _draw_lines(sub, problem, context, _MAX_ERROR_LINES)
    col = layout.column(align=True)
    col.prop(settings, "path", icon='CURVE_DATA')
    _draw_hint(col, context, "path", settings.path is None, "Pick a curve to walk on", input_error)
    path = settings.path

    if path is not None:
        layout.label(text="Segments (metres)")
        row = layout.row()
        row.template_list(WALKTUNE_UL_walk_segments.bl_idname, "", path, "walktune_segments",
                          path, "walktune_segment_index", rows=3)
        side = row.column(align=True)
        side.operator(walk_ops.WALKTUNE_OT_walk_segment_add.bl_idname, text="", icon='ADD')
        side.operator(walk_ops.WALKTUNE_OT_walk_segment_remove.bl_idname, text="", icon='REMOVE')
        if not path.walktune_segments:
            layout.label(text="Add a segment (+)", icon='INFO')
        _draw_active_segment(layout, path)
        col = layout.column(align=True)
        # Its own label: beside the field, as the rig's and the path's, "Ground" is cut at the
        # sidebar's default width.
        row = col.row(align=True)
        row.label(text="Ground:")
        row.prop(settings, "ground_collection", text="")
        row = col.row(align=True)
        row.enabled = settings.ground_collection is not None
        row.operator(walk_ops.WALKTUNE_OT_walk_segments_from_ground.bl_idname, icon='MESH_DATA')
        if settings.ground_collection is not None:
            # The ground gives the heights: a segment's rise is ignored, its step height is a minimum.
            col.label(text="Segments' rise not used", icon='INFO')

    col = layout.column(align=True)
    col.prop(settings, "library")
    if settings.library == 'FILE':
        col.prop(settings, "library_file", text="File")
    _draw_hint(col, context, "library", False, "", input_error)
    col = layout.column(align=True)
    col.prop(settings, "frame_start")
    col.prop(settings, "push_to_nla")
    col.prop(settings, "clamp", text="Clamp Overlong Steps")
    col.prop(settings, "max_turn_deg", text="Max Turn/Step")
    col.prop(settings, "smoothing_s")
    # Each end with its hold, which only a standing end has.
    for mode, hold in (("start_mode", "hold_start"), ("end_mode", "hold_end")):
        col = layout.column(align=True)
        col.prop(settings, mode)
        row = col.row(align=True)
        row.enabled = getattr(settings, mode) == 'STANDING'
        row.prop(settings, hold)

    # The buttons stay in place when something is missing; the hint beside that field says what.
    ready = settings.rig is not None and path is not None and len(path.walktune_segments) > 0
    col = layout.column(align=True)
    row = col.row(align=True)
    row.enabled = ready
    row.operator(walk_ops.WALKTUNE_OT_walk_plan.bl_idname, text="Plan", icon='VIEW_PERSPECTIVE')
    row.operator(walk_ops.WALKTUNE_OT_walk_bake.bl_idname, text="Bake", icon='RENDER_ANIMATION')
    bake = walk_props.stored_bake(settings.rig) if settings.rig is not None else None
    row = col.row(align=True)
    row.enabled = bake is not None
    row.operator(walk_ops.WALKTUNE_OT_walk_remove_bake.bl_idname, text="Remove Walk", icon='TRASH')

    if path is None:
        return
    error = walk_props.current_error(path, settings.rig, settings)
    if error is not None:
        _draw_failure(layout.box(), context, error)
    plan = walk_props.stored_plan(path)
    if plan is not None:
        _draw_plan(layout, context, settings, path, plan)
    if bake is not None:
        _draw_bake(layout, context, bake, plan)


CLASSES = (WALKTUNE_UL_walk_segments, WALKTUNE_PT_path_walk)
