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
        draw_tune(self.layout, context)


def draw_tune(layout, context):
    """The Tune panel's content, into `layout`; every line fits the sidebar at its default width."""
    obj = context.active_object
    info = clip_info.load(obj) if obj is not None and obj.type == 'ARMATURE' else None
    if info is None:
        col = layout.column(align=True)
        col.label(text="Select an armature", icon='INFO')
        col.label(text="imported with walktune.", icon='BLANK1')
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
    # The preference a 0 stands for, said in the field's name.
    col.prop(settings, "budget", text="Budget" if settings.budget else "Budget (0 = %d)" % prefs.budget)
    col.prop(settings, "seed")
    col.prop(settings, "threads", text="Threads" if settings.threads else "Threads (0 = %d)" % prefs.threads)

    running = tune_ops.RUNNING
    if running:
        _draw_running(layout, running)
    else:
        row = layout.row()
        row.enabled = bool(cycles)
        op = row.operator(tune_ops.WALKTUNE_OT_tune.bl_idname, text="Tune", icon='PLAY')
        op.cycle = _selected_cycle(settings)
        op.all_cycles = settings.all_cycles
        op.budget = settings.budget
        op.seed = settings.seed
        op.threads = settings.threads
        if not cycles:
            layout.label(text="No gait cycle to tune", icon='ERROR')

    entries = tuned_sets.load_or_empty(obj)
    if not entries:
        layout.label(text="No tuned set yet.")
        return
    cycle = _selected_cycle(settings)
    entry = tuned_sets.find(obj, cycle) if not settings.all_cycles else None
    entry = entry or max(entries, key=lambda e: int(e.get("serial", 0)))
    _draw_fit(layout, entry, entries)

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


def _draw_running(layout, running):
    progress = running.get("progress") or {}
    col = layout.box().column(align=True)
    col.label(text="Tuning cycle %d (%d/%d)" % (running["cycle"], running["index"], running["count"]),
              icon='SORTTIME')
    budget = max(1, progress.get("budget") or 1)
    evaluations = progress.get("evaluations", 0)
    col.label(text="%d%% of %d tries" % (int(100.0 * evaluations / budget), budget))
    best = progress.get("best_mpjpe_m")
    col.label(text="Best error %s" % ("%.2f cm" % (100 * best) if best is not None and best == best else "-"))
    col.operator(tune_ops.WALKTUNE_OT_tune_cancel.bl_idname, text="Cancel (Esc)", icon='CANCEL')


def _draw_fit(layout, entry, entries):
    fit = entry["params"]["fit"]
    col = layout.box().column(align=True)
    col.label(text="Cycle %d%s" % (entry["cycle"], ", cancelled" if entry.get("stop") == "cancelled" else ""),
              icon='CHECKMARK')
    # The mean and the worst distance of the procedure's joints from the MoCap's over the cycle.
    col.label(text="Mean error %.2f cm" % (100 * fit["mpjpe_m"]))
    col.label(text="Worst %.2f cm, at" % (100 * fit["max_joint_error_m"]))
    col.label(text="  %s" % (entry.get("worst_joint") or "?"))
    col.label(text="%d tries, %.1f s" % (fit["evaluations"], fit["seconds"]))
    if len(entries) > 1:
        col.label(text="Tuned: %s" % ", ".join(str(e["cycle"]) for e in entries))
    _draw_step_sizes(layout, entry["params"])


def _draw_step_sizes(layout, params):
    """The step the MoCap cycle made beside the one the tuned set makes: the library places a set by
    its own (library_file.sample_from_params), so the Library panel's figures are the second row."""
    from ..io.library_file import own_step

    measured = params["coordinates"]
    rows = [("MoCap", measured["step_length_m"], measured["step_height_m"])]
    if params.get("provenance"):
        rows.append(("Set", *own_step(params)))
    layout.label(text="Step (m)")
    grid = layout.grid_flow(row_major=True, columns=3, even_columns=True, align=True)
    for text in ("", "Length", "Height"):
        grid.label(text=text)
    for name, length, height in rows:
        grid.label(text=name)
        grid.label(text="%.3f" % length)
        grid.label(text="%.3f" % height)


CLASSES = (WALKTUNE_PT_tune,)
