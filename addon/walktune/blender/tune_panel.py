"""The "Tune" panel of the Walk tab: cycle, budget, seed, threads, the Tune button, live progress of a
running tune, the fit of the stored set and Preview / MoCap switching."""

import bpy

from . import clip_info, preferences, tune_ops, tuned_sets


def _selected_cycle(settings):
    try:
        return int(settings.cycle)
    except (TypeError, ValueError):
        return -1


class WALKTUNE_PT_tune(bpy.types.Panel):
    """Tune the procedural walk to the active armature's MoCap clip"""

    bl_idname = "WALKTUNE_PT_tune"
    bl_label = "Tune"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "Walk"

    def draw(self, context):
        layout = self.layout
        obj = context.active_object
        info = clip_info.load(obj) if obj is not None and obj.type == 'ARMATURE' else None
        if info is None:
            layout.label(text="Select an armature imported with walktune.", icon='INFO')
            return
        settings = context.scene.walktune_tune
        prefs = preferences.get(context)
        cycles = (info.get("gait") or {}).get("cycles") or []

        col = layout.column(align=True)
        row = col.row(align=True)
        row.enabled = bool(cycles) and not settings.all_cycles
        row.prop(settings, "cycle", text="")
        col.prop(settings, "all_cycles")
        col = layout.column(align=True)
        col.prop(settings, "budget", text="Budget (0 = %d)" % prefs.budget)
        col.prop(settings, "seed")
        col.prop(settings, "threads", text="Threads (0 = %d)" % prefs.threads)

        running = tune_ops.RUNNING
        if running:
            box = layout.box()
            progress = running.get("progress") or {}
            box.label(text="Tuning %s cycle %d (%d/%d)" % (running["armature"], running["cycle"],
                                                          running["index"], running["count"]), icon='SORTTIME')
            budget = max(1, progress.get("budget") or 1)
            box.label(text="%d / %d evaluations (%.0f%%)" % (
                progress.get("evaluations", 0), budget, 100.0 * progress.get("evaluations", 0) / budget))
            best = progress.get("best_mpjpe_m")
            box.label(text="Best MPJPE %s, f %s" % (
                "%.2f cm" % (100 * best) if best == best else "-",
                "%.3f" % progress["best_f"] if progress.get("best_f") == progress.get("best_f") else "-"))
            box.operator(tune_ops.WALKTUNE_OT_tune_cancel.bl_idname, text="Cancel (Esc)", icon='CANCEL')
        else:
            row = layout.row()
            row.enabled = bool(cycles)
            op = row.operator(tune_ops.WALKTUNE_OT_tune.bl_idname, text="Tune", icon='PLAY')
            op.cycle = _selected_cycle(settings)
            op.all_cycles = settings.all_cycles
            op.budget = settings.budget
            op.seed = settings.seed
            op.threads = settings.threads

        entries = tuned_sets.load_or_empty(obj)
        if not entries:
            layout.label(text="No tuned set yet.")
            return
        cycle = _selected_cycle(settings)
        entry = tuned_sets.find(obj, cycle) if not settings.all_cycles else None
        entry = entry or max(entries, key=lambda e: int(e.get("serial", 0)))
        fit = entry["params"]["fit"]
        box = layout.box()
        col = box.column(align=True)
        col.label(text="Cycle %d fit%s" % (entry["cycle"], " (cancelled)" if entry.get("stop") == "cancelled" else ""),
                  icon='CHECKMARK')
        col.label(text="MPJPE %.2f cm" % (100 * fit["mpjpe_m"]))
        col.label(text="Worst %s %.2f cm" % (entry.get("worst_joint") or "?", 100 * fit["max_joint_error_m"]))
        col.label(text="%d evaluations, %.2f s" % (fit["evaluations"], fit["seconds"]))
        coords = entry["params"]["coordinates"]
        col.label(text="Step L %.3f m, H %.3f m" % (coords["step_length_m"], coords["step_height_m"]))
        if len(entries) > 1:
            col.label(text="Tuned cycles: %s" % ", ".join(str(e["cycle"]) for e in entries))

        col = layout.column(align=True)
        row = col.row(align=True)
        row.prop(settings, "preview_cycles", text="Cycles")
        op = row.operator(tune_ops.WALKTUNE_OT_preview.bl_idname, text="Preview", icon='ARMATURE_DATA')
        op.cycle = entry["cycle"]
        op.cycles = settings.preview_cycles
        if tune_ops.preview_action(obj) is not None:
            current = obj.animation_data.action if obj.animation_data else None
            row = col.row(align=True)
            mocap = tune_ops.mocap_action(obj)
            op = row.operator(tune_ops.WALKTUNE_OT_show_action.bl_idname, text="MoCap",
                              depress=current is not None and current == mocap)
            op.which = 'MOCAP'
            op = row.operator(tune_ops.WALKTUNE_OT_show_action.bl_idname, text="Procedure",
                              depress=current is not None and current == tune_ops.preview_action(obj))
            op.which = 'PREVIEW'


CLASSES = (WALKTUNE_PT_tune,)
