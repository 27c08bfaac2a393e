"""The "Walk" sidebar tab: the MoCap panel shows the active armature's imported clip and its gait."""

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
        layout = self.layout
        obj = context.active_object
        info = _info(obj) if obj is not None and obj.type == 'ARMATURE' else None
        if info is None:
            col = layout.column(align=True)
            col.label(text="No walktune clip on the active object.", icon='INFO')
            col.operator(WALKTUNE_OT_import_bvh.bl_idname, text="Import MoCap BVH", icon='IMPORT')
            return

        col = layout.column(align=True)
        col.label(text=info.get("name", "?"), icon='ARMATURE_DATA')
        col.label(text="%d joints, %d frames at %g fps" % (
            info.get("joint_count", 0), info.get("frame_count", 0), info.get("fps", 0.0)))
        col.label(text="Scale " + clip_info.units_summary(info))

        gait = info.get("gait")
        if not gait:
            box = layout.box()
            box.label(text="No gait analysis", icon='ERROR')
            if info.get("gait_error"):
                box.label(text=info["gait_error"])
            return

        count, mean_length, mean_height = clip_info.step_summary(info)
        box = layout.box()
        col = box.column(align=True)
        col.label(text="Speed %.2f m/s, leg %.2f m" % (gait.get("speed_mps", 0.0), gait.get("leg_length_m", 0.0)))
        col.label(text="%d steps, mean length %.2f m, height %.3f m" % (count, mean_length, mean_height))
        col.label(text="%d gait cycles, from frame %s" % (
            len(gait.get("cycles") or []), _clip_frame_label(info, gait.get("first_frame", 0))))
        roles = gait.get("roles") or {}
        if roles:
            missing = roles.get("missing") or []
            col.label(text="Roles: %s%s" % (roles.get("preset", "?"), "" if not missing else
                                            ", missing " + ", ".join(missing)),
                      icon='CHECKMARK' if roles.get("complete") else 'ERROR')

        settings = getattr(context.scene, "walktune_mocap_panel", None)
        if settings is None:
            return
        row = layout.row(align=True)
        row.prop(settings, "show_steps", toggle=True)
        row.prop(settings, "show_cycles", toggle=True)
        row.prop(settings, "max_rows")
        if settings.show_steps:
            self._draw_steps(layout, info, gait.get("steps") or [], settings.max_rows)
        if settings.show_cycles:
            self._draw_cycles(layout, info, gait.get("cycles") or [], settings.max_rows)

    @staticmethod
    def _draw_steps(layout, info, steps, max_rows):
        box = layout.box()
        grid = box.grid_flow(row_major=True, columns=4, even_columns=True, align=True)
        for heading in ("Foot", "Frame", "Length", "Height"):
            grid.label(text=heading)
        for step in steps[:max_rows]:
            grid.label(text=step.get("foot", "?"))
            grid.label(text=_clip_frame_label(info, step.get("contact_frame", 0)))
            grid.label(text="%.3f" % step.get("step_length_m", 0.0))
            grid.label(text="%.3f" % step.get("step_height_m", 0.0))
        if len(steps) > max_rows:
            box.label(text="... %d more" % (len(steps) - max_rows))

    @staticmethod
    def _draw_cycles(layout, info, cycles, max_rows):
        box = layout.box()
        grid = box.grid_flow(row_major=True, columns=3, even_columns=True, align=True)
        for heading in ("Foot", "Start", "End"):
            grid.label(text=heading)
        for cycle in cycles[:max_rows]:
            grid.label(text=cycle.get("foot", "?"))
            grid.label(text=_clip_frame_label(info, cycle.get("start_frame", 0)))
            grid.label(text=_clip_frame_label(info, cycle.get("end_frame", 0)))
        if len(cycles) > max_rows:
            box.label(text="... %d more" % (len(cycles) - max_rows))


CLASSES = (WALKTUNE_PT_mocap,)
