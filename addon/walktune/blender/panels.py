"""The "Walk" sidebar tab: the MoCap panel shows the active armature's imported clip and its gait."""

import textwrap

import bpy

from . import clip_info
from .import_bvh import WALKTUNE_OT_import_bvh

# Parsed info per object, re-parsed only when the stored text changes: panels redraw often and the
# analysis of a long clip is tens of kilobytes of JSON.
_cache = {}


def _info(obj):
    text = obj.get(clip_info.PROPERTY) if obj is not None else None
    if not isinstance(text, str):
        return None
    key = obj.name_full
    cached = _cache.get(key)
    if cached is None or cached[0] != text:
        cached = (text, clip_info.load(obj))
        _cache[key] = cached
    return cached[1]


def _clip_frame_label(info, clip_frame):
    frame = clip_info.scene_frame(info, clip_frame)
    return "%d" % round(frame) if abs(frame - round(frame)) < 1e-6 else "%.1f" % frame


class WALKTUNE_PT_mocap(bpy.types.Panel):
    """The active armature's imported MoCap clip: source, units and the analysed walk"""

    bl_idname = "WALKTUNE_PT_mocap"
    bl_label = "MoCap"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "Walk"

    def draw(self, context):
        draw_mocap(self.layout, context)


# What the role presets' names mean to an artist: whose bone names the legs and hips were found by.
_PRESET_NAMES = {"cmu_cgspeed": "CMU", "mixamo": "Mixamo", "rigify_metarig": "Rigify metarig",
                 "rigify_generated": "Rigify rig", "generic": "their shape"}


def draw_mocap(layout, context):
    """The MoCap panel's content, into `layout`. Every line fits the sidebar at its default width
    (tests/blender/label_fit.py): values in rows of their own rather than in sentences."""
    obj = context.active_object
    info = _info(obj) if obj is not None and obj.type == 'ARMATURE' else None
    if info is None:
        col = layout.column(align=True)
        col.label(text="Select an imported clip,", icon='INFO')
        col.label(text="or import one:", icon='BLANK1')
        col.operator(WALKTUNE_OT_import_bvh.bl_idname, text="Import MoCap BVH", icon='IMPORT')
        return

    col = layout.column(align=True)
    # A clip's file name can be longer than the sidebar (cmu_03_01_walk_uneven_terrain.bvh).
    for line in textwrap.wrap(info.get("name", "?"), _NAME_CHARS, break_on_hyphens=False) or ["?"]:
        col.label(text=line)
    col.label(text="%d frames at %g fps" % (info.get("frame_count", 0), info.get("fps", 0.0)))
    col.label(text="%d joints" % info.get("joint_count", 0))
    col.label(text="Unit %.4g m%s" % (info.get("unit_scale", 0.0), " (found)" if info.get("unit_detected") else ""))
    if info.get("axis_up"):
        col.label(text="Up %s%s" % (info["axis_up"], " (found)" if info.get("axis_up_detected") else ""))

    gait = info.get("gait")
    if not gait:
        col = layout.box().column(align=True)
        col.label(text="No walk found", icon='ERROR')
        if info.get("gait_error"):
            for line in textwrap.wrap(info["gait_error"], _WRAP_CHARS):
                col.label(text=line)
        return

    count, mean_length, mean_height = clip_info.step_summary(info)
    col = layout.box().column(align=True)
    col.label(text="Speed %.2f m/s" % gait.get("speed_mps", 0.0))
    col.label(text="Leg length %.2f m" % gait.get("leg_length_m", 0.0))
    col.label(text="%d steps, mean:" % count)
    col.label(text="  %.3f m long" % mean_length)
    col.label(text="  %.3f m high" % mean_height)
    col.label(text="%d cycles from frame %s" % (
        len(gait.get("cycles") or []), _clip_frame_label(info, gait.get("first_frame", 0))))
    roles = gait.get("roles") or {}
    if roles:
        missing = roles.get("missing") or []
        preset = roles.get("preset", "?")
        if roles.get("complete"):
            col.label(text="Legs found (%s)" % _PRESET_NAMES.get(preset, preset), icon='CHECKMARK')
        else:
            col.label(text="Bones not found:", icon='ERROR')
            for line in textwrap.wrap(", ".join(missing) or "?", _WRAP_CHARS):
                col.label(text=line, icon='BLANK1')

    settings = getattr(context.scene, "walktune_mocap_panel", None)
    if settings is None:
        return
    row = layout.row(align=True)
    row.prop(settings, "show_steps", toggle=True)
    row.prop(settings, "show_cycles", text="Cycles", toggle=True)
    if settings.show_steps or settings.show_cycles:
        layout.prop(settings, "max_rows")
    if settings.show_steps:
        _draw_steps(layout, info, gait.get("steps") or [], settings.max_rows)
    if settings.show_cycles:
        _draw_cycles(layout, info, gait.get("cycles") or [], settings.max_rows)


# Characters of a wrapped line: the narrowest (a box with an icon) holds about 20 at the default
# width, a line of the panel itself about 24 (of wide characters, as in file names).
_WRAP_CHARS = 20
_NAME_CHARS = 22


def _draw_steps(layout, info, steps, max_rows):
    # Three even columns, no box: four, or a box's margins, leave no room for "Length".
    layout.label(text="Steps (metres)")
    grid = layout.grid_flow(row_major=True, columns=3, even_columns=True, align=True)
    for heading in ("Frame", "Length", "Height"):
        grid.label(text=heading)
    for step in steps[:max_rows]:
        grid.label(text="%s %s" % (step.get("foot", "?"), _clip_frame_label(info, step.get("contact_frame", 0))))
        grid.label(text="%.3f" % step.get("step_length_m", 0.0))
        grid.label(text="%.3f" % step.get("step_height_m", 0.0))
    if len(steps) > max_rows:
        layout.label(text="... %d more" % (len(steps) - max_rows))


def _draw_cycles(layout, info, cycles, max_rows):
    layout.label(text="Gait cycles (frames)")
    grid = layout.grid_flow(row_major=True, columns=3, even_columns=True, align=True)
    for heading in ("Foot", "Start", "End"):
        grid.label(text=heading)
    for cycle in cycles[:max_rows]:
        grid.label(text=cycle.get("foot", "?"))
        grid.label(text=_clip_frame_label(info, cycle.get("start_frame", 0)))
        grid.label(text=_clip_frame_label(info, cycle.get("end_frame", 0)))
    if len(cycles) > max_rows:
        layout.label(text="... %d more" % (len(cycles) - max_rows))


CLASSES = (WALKTUNE_PT_mocap,)
