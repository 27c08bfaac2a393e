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
_MAX_ERROR_LINES = 10
# Share of a segment row the index takes; the four values split the rest evenly.
_INDEX_FACTOR = 0.12
_COLUMNS = ("Start", "Length", "Height", "Rise")


def _segment_columns(layout):
    """The index cell and the cells of the four values, the same split for the header and each row."""
    split = layout.split(factor=_INDEX_FACTOR, align=True)
    return split.row(), split.row(align=True)


def _short(metres):
    # Number fields too narrow for "0.680 m" draw no text at all (the sidebar's default width), so the
    # list shows the values as text that fits, and the active segment is edited in full below.
    return ("%.3f" % metres).rstrip("0").rstrip(".")


class WALKTUNE_UL_walk_segments(bpy.types.UIList):
    """The path's segments, one row each: start, step length, step height, rise (metres)"""

    bl_idname = "WALKTUNE_UL_walk_segments"

    def draw_item(self, _context, layout, _data, item, _icon, _active_data, _active_prop, index=0):
        index_cell, values = _segment_columns(layout)
        index_cell.label(text="%d" % index)
        for field in walk_props.SEGMENT_FIELDS:
            cell = values.row()
            cell.alignment = 'CENTER'
            cell.label(text=_short(getattr(item, field)))


def _segment_header(layout):
    # Laid out like the list beside its +/- column, so each title sits over its column.
    row = layout.row()
    index_cell, values = _segment_columns(row.row())
    index_cell.label(text="#")
    for text in _COLUMNS:
        cell = values.row()
        cell.alignment = 'CENTER'
        cell.label(text=text)
    row.label(text="", icon='BLANK1')


def _draw_active_segment(layout, path):
    index = path.walktune_segment_index
    if not 0 <= index < len(path.walktune_segments):
        return
    segment = path.walktune_segments[index]
    col = layout.column(align=True)
    start = col.row(align=True)
    start.enabled = index > 0  # The first segment starts where the path does.
    start.prop(segment, "start_m", text="Segment %d Start" % index)
    col.prop(segment, "step_length_m")
    col.prop(segment, "step_height_m")
    col.prop(segment, "rise_m")


def _draw_plan(layout, context, settings, path, plan):
    box = layout.box()
    col = box.column(align=True)
    # As walk_props.plan_is_current, saying what made the plan old: a failure (for these segments)
    # first, since planning again is what failed.
    edited = plan.get("requested_segments") != walk_props.segments_of(path)
    failed = walk_props.current_error(path, bpy.data.objects.get(plan.get("rig", "")))
    col.label(text="%d footprints for %s" % (len(plan.get("footsteps") or []), plan.get("rig", "?")),
              icon='ERROR' if edited or failed else 'CHECKMARK')
    if failed:
        col.label(text="Old plan: the last %s failed" % failed.get("operation", "Plan"), icon='BLANK1')
    elif edited:
        col.label(text="Segments changed since: plan again", icon='BLANK1')
    col.prop(settings, "show_footprints")
    for seg in plan.get("segments") or []:
        stretch = seg.get("stretch", 1.0)
        # The stretch is said only where there is one, so the lines fit the sidebar's default width.
        percent = int(round(100.0 * (stretch - 1.0)))
        col.label(text="%d: %d steps of %.3f m%s" % (
            seg.get("index", 0), seg.get("step_count", 0), seg.get("step_length_m", 0.0),
            ", stretched %+d%%" % percent if percent else ""),
            icon='ERROR' if abs(stretch - 1.0) > 0.1 else 'BLANK1')
    _draw_warnings(col, plan.get("warnings") or [], context)


def _draw_lines(col, text, context, limit, first_icon='ERROR'):
    """`text` wrapped, at most `limit` lines, the first with `first_icon`."""
    lines = _wrapped(text, context)
    if len(lines) > limit:
        lines = lines[:limit - 1] + ["... (the whole message is in the Info editor)"]
    for k, line in enumerate(lines):
        col.label(text=line, icon=first_icon if k == 0 else 'BLANK1')


def _draw_error(layout, context, error):
    col = layout.box().column(align=True)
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


def _wrapped(text, context):
    """`text` in lines that fit the sidebar: labels do not wrap, and a warning cut in the middle
    (Blender elides there) loses the part that says what to do."""
    scale = context.preferences.system.ui_scale or 1.0  # 0 in a Blender without a window.
    width = context.region.width if context.region is not None else 300
    # About 6.5 px a character in the UI font at scale 1, less the box's margins and the icon.
    return textwrap.wrap(text, max(24, int((width - 70 * scale) / (6.5 * scale)))) or [""]


def _draw_warnings(col, warnings, context):
    for warning in warnings[:_MAX_WARNINGS]:
        _draw_lines(col, warning, context, _MAX_ERROR_LINES)
    if len(warnings) > _MAX_WARNINGS:
        col.label(text="... %d more warnings" % (len(warnings) - _MAX_WARNINGS))


def _draw_bake(layout, context, bake):
    box = layout.box()
    col = box.column(align=True)
    action = bake.get("action", "?")
    present = action in bpy.data.actions
    col.label(text="Action: %s%s" % (action, "" if present else " (missing)"),
              icon='ACTION' if present else 'ERROR')
    start = int(bake.get("frame_start", 1))
    col.label(text="Frames %d-%d, %d footprints along %s" % (
        start, start + int(bake.get("frame_count", 1)) - 1, bake.get("footsteps", 0), bake.get("path", "?")))
    col.label(text="Library: %s" % bake.get("library", "?"))
    _draw_warnings(col, bake.get("warnings") or [], context)


class WALKTUNE_PT_path_walk(bpy.types.Panel):
    """Walk a rig along a path curve with per-segment step length, step height and rise"""

    bl_idname = "WALKTUNE_PT_path_walk"
    bl_label = "Path Walk"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "Walk"

    def draw(self, context):
        draw_path_walk(self.layout, context)


def draw_path_walk(layout, context):
    """The Path Walk panel's content, into `layout`."""
    settings = context.scene.walktune_path_walk
    col = layout.column(align=True)
    col.prop(settings, "rig", icon='ARMATURE_DATA')
    problem = rig_problem(settings.rig)
    if problem is not None:
        sub = col.column(align=True)
        sub.alert = True
        _draw_lines(sub, problem, context, _MAX_ERROR_LINES)
    col.prop(settings, "path", icon='CURVE_DATA')
    path = settings.path
    if path is None:
        layout.label(text="Pick a path curve to edit its segments.", icon='INFO')
        return

    layout.label(text="Segments of %s (metres)" % path.name)
    _segment_header(layout)
    row = layout.row()
    row.template_list(WALKTUNE_UL_walk_segments.bl_idname, "", path, "walktune_segments",
                      path, "walktune_segment_index", rows=3)
    side = row.column(align=True)
    side.operator(walk_ops.WALKTUNE_OT_walk_segment_add.bl_idname, text="", icon='ADD')
    side.operator(walk_ops.WALKTUNE_OT_walk_segment_remove.bl_idname, text="", icon='REMOVE')
    _draw_active_segment(layout, path)

    col = layout.column(align=True)
    col.prop(settings, "library")
    if settings.library == 'FILE':
        col.prop(settings, "library_file", text="File")
    col = layout.column(align=True)
    col.prop(settings, "frame_start")
    col.prop(settings, "push_to_nla")
    col.prop(settings, "clamp")

    if settings.rig is None:
        layout.label(text="Pick the rig to plan or bake.", icon='INFO')
    elif not path.walktune_segments:
        layout.label(text="Add a segment (+) to plan or bake.", icon='INFO')
    ready = settings.rig is not None and len(path.walktune_segments) > 0
    row = layout.row(align=True)
    row.enabled = ready
    row.operator(walk_ops.WALKTUNE_OT_walk_plan.bl_idname, text="Plan", icon='VIEW_PERSPECTIVE')
    row.operator(walk_ops.WALKTUNE_OT_walk_bake.bl_idname, text="Bake", icon='RENDER_ANIMATION')
    bake = walk_props.stored_bake(settings.rig) if settings.rig is not None else None
    sub = row.row(align=True)
    sub.enabled = bake is not None
    sub.operator(walk_ops.WALKTUNE_OT_walk_remove_bake.bl_idname, text="Remove", icon='TRASH')

    error = walk_props.current_error(path, settings.rig)
    if error is not None:
        _draw_error(layout, context, error)
    plan = walk_props.stored_plan(path)
    if plan is not None:
        _draw_plan(layout, context, settings, path, plan)
    if bake is not None:
        _draw_bake(layout, context, bake)


CLASSES = (WALKTUNE_UL_walk_segments, WALKTUNE_PT_path_walk)
