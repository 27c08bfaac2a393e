"""The "Path Walk" panel of the Walk tab: pick the rig and the path curve, edit the path's segments
(start along the path, step length, step height, rise), plan the footprints (drawn in the viewport),
bake the walk with progress, remove it; shows the baked Action, the planner's warnings and how much
each segment's steps were stretched."""

import bpy

from . import walk_ops, walk_props

_MAX_WARNINGS = 6


class WALKTUNE_UL_walk_segments(bpy.types.UIList):
    """The path's segments, one row each: start, step length, step height, rise"""

    bl_idname = "WALKTUNE_UL_walk_segments"

    def draw_item(self, _context, layout, _data, item, _icon, _active_data, _active_prop, index=0):
        row = layout.row(align=True)
        row.label(text="%d" % index)
        for field in walk_props.SEGMENT_FIELDS:
            row.prop(item, field, text="", emboss=False)


def _segment_header(layout):
    row = layout.row(align=True)
    row.label(text="#")
    for text in ("Start", "Length", "Height", "Rise"):
        row.label(text=text)


def _draw_plan(layout, path, plan):
    box = layout.box()
    col = box.column(align=True)
    current = walk_props.plan_is_current(path, plan)
    col.label(text="%d footprints planned for %s%s" % (len(plan.get("footsteps") or []), plan.get("rig", "?"),
                                                      "" if current else " (segments changed since)"),
              icon='CHECKMARK' if current else 'ERROR')
    for seg in plan.get("segments") or []:
        stretched = abs(seg.get("stretch", 1.0) - 1.0) > 0.1
        col.label(text="%d: %d x %.3f m (asked %.3f, x%.2f)" % (
            seg.get("index", 0), seg.get("step_count", 0), seg.get("step_length_m", 0.0),
            seg.get("requested_step_length_m", 0.0), seg.get("stretch", 1.0)),
            icon='ERROR' if stretched else 'BLANK1')
    _draw_warnings(col, plan.get("warnings") or [])


def _draw_warnings(col, warnings):
    for warning in warnings[:_MAX_WARNINGS]:
        col.label(text=warning, icon='ERROR')
    if len(warnings) > _MAX_WARNINGS:
        col.label(text="... %d more warnings" % (len(warnings) - _MAX_WARNINGS))


def _draw_bake(layout, rig, bake):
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
    _draw_warnings(col, bake.get("warnings") or [])


class WALKTUNE_PT_path_walk(bpy.types.Panel):
    """Walk a rig along a path curve with per-segment step length, step height and rise"""

    bl_idname = "WALKTUNE_PT_path_walk"
    bl_label = "Path Walk"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "Walk"

    def draw(self, context):
        layout = self.layout
        settings = context.scene.walktune_path_walk
        col = layout.column(align=True)
        col.prop(settings, "rig", icon='ARMATURE_DATA')
        col.prop(settings, "path", icon='CURVE_DATA')
        path = settings.path
        if path is None:
            layout.label(text="Pick a path curve to edit its segments.", icon='INFO')
            return

        layout.label(text="Segments of %s" % path.name)
        _segment_header(layout)
        row = layout.row()
        row.template_list(WALKTUNE_UL_walk_segments.bl_idname, "", path, "walktune_segments",
                          path, "walktune_segment_index", rows=3)
        side = row.column(align=True)
        side.operator(walk_ops.WALKTUNE_OT_walk_segment_add.bl_idname, text="", icon='ADD')
        side.operator(walk_ops.WALKTUNE_OT_walk_segment_remove.bl_idname, text="", icon='REMOVE')

        col = layout.column(align=True)
        col.row(align=True).prop(settings, "library", expand=True)
        if settings.library == 'FILE':
            col.prop(settings, "library_file", text="")
        col = layout.column(align=True)
        col.prop(settings, "frame_start")
        col.prop(settings, "push_to_nla")
        col.prop(settings, "clamp")
        col.prop(settings, "show_footprints")

        ready = settings.rig is not None and len(path.walktune_segments) > 0
        row = layout.row(align=True)
        row.enabled = ready
        row.operator(walk_ops.WALKTUNE_OT_walk_plan.bl_idname, text="Plan", icon='VIEW_PERSPECTIVE')
        row.operator(walk_ops.WALKTUNE_OT_walk_bake.bl_idname, text="Bake", icon='RENDER_ANIMATION')
        bake = walk_props.stored_bake(settings.rig) if settings.rig is not None else None
        sub = row.row(align=True)
        sub.enabled = bake is not None
        sub.operator(walk_ops.WALKTUNE_OT_walk_remove_bake.bl_idname, text="Remove", icon='TRASH')

        plan = walk_props.stored_plan(path)
        if plan is not None:
            _draw_plan(layout, path, plan)
        if bake is not None:
            _draw_bake(layout, settings.rig, bake)


CLASSES = (WALKTUNE_UL_walk_segments, WALKTUNE_PT_path_walk)
