"""Operators of the Tune panel: walktune.tune (modal), walktune.tune_cancel, walktune.preview and
walktune.show_action.

walktune.tune runs the native annealer on a worker thread (tune_job) and polls it from a window-manager
timer, so Blender stays responsive and the panel and status bar show evaluations and the best error;
Esc or the Cancel button stops it with the best set found so far. Without a window (``blender -b``,
the batch) invoke falls back to execute, which runs the same job on the calling thread. Results are
stored only from the main thread, on the armature (tuned_sets), so they are saved with the file.
"""

import time
import traceback

import bpy
from bpy.props import BoolProperty, EnumProperty, IntProperty, StringProperty

from . import clip_info, fcurves, preferences, preview_place, scene_range, tune_job, tuned_sets

# What the running modal tune shows in the panel: {"armature", "cycle", "index", "count", "progress"}.
# Module state rather than an ID property: it is transient and written many times a second.
RUNNING = {}


class OperatorFailed(Exception):
    """A one-line message for self.report."""


def _armature(context, name):
    if name:
        obj = bpy.data.objects.get(name)
        if obj is None:
            raise OperatorFailed("there is no object named %r" % name)
    else:
        obj = context.active_object
        if obj is None:
            raise OperatorFailed("no active object; select an armature imported with walktune")
    if obj.type != 'ARMATURE':
        raise OperatorFailed("%r is a %s, not an armature" % (obj.name, obj.type.lower()))
    info = clip_info.load(obj)
    if info is None:
        raise OperatorFailed("%r has no walktune clip; import its BVH with walktune first" % obj.name)
    return obj, info


def _store(obj, job):
    doc = job.document
    entry = dict(job.summary)
    entry["params"] = doc
    tuned_sets.store(obj, entry)
    return entry


def _describe(obj, entry):
    fit = entry["params"]["fit"]
    note = {"budget": "", "time_limit": " (time limit)", "cancelled": " (cancelled: best so far)"}.get(entry["stop"], "")
    return ("%s cycle %d: MPJPE %.2f cm, worst joint %s %.2f cm, %d evaluations in %.2f s%s" % (
        obj.name, entry["cycle"], 100 * fit["mpjpe_m"], entry.get("worst_joint") or "?",
        100 * fit["max_joint_error_m"], fit["evaluations"], fit["seconds"], note))


class WALKTUNE_OT_tune(bpy.types.Operator):
    """Tune the procedural walk's 194 parameters to a gait cycle of the armature's MoCap clip"""

    bl_idname = "walktune.tune"
    bl_label = "Tune Walk"
    bl_description = ("Fit the procedural walk to a gait cycle of the active armature's MoCap clip by "
                      "simulated annealing and store the tuned parameter set on the armature (Esc cancels, "
                      "keeping the best set so far)")
    bl_options = {'REGISTER', 'UNDO'}

    armature: StringProperty(name="Armature", description="Armature to tune (empty: the active object)",
                             options={'HIDDEN', 'SKIP_SAVE'})
    cycle: IntProperty(name="Cycle", description="Gait cycle to tune; -1 tunes the steadiest one", default=-1, min=-1)
    all_cycles: BoolProperty(name="All Cycles", description="Tune every gait cycle of the clip", default=False)
    budget: IntProperty(name="Budget", description="Evaluations per cycle; 0 uses the add-on preference",
                        default=0, min=0)
    seed: IntProperty(name="Seed", description="Random seed; the same seed gives the same parameters",
                      default=1, min=0)
    threads: IntProperty(name="Threads", description="Annealing threads; 0 uses the add-on preference",
                         default=0, min=0, max=64)
    print_progress: BoolProperty(name="Print Progress", description="Print progress lines on stdout (batch)",
                                 default=False, options={'HIDDEN', 'SKIP_SAVE'})

    # -- shared by execute and modal ------------------------------------------------------------

    def _plan(self, context):
        """[(armature object, info, cycle)] to tune, checked before any work starts."""
        obj, info = _armature(context, self.armature)
        cycles = ((info.get("gait") or {}).get("cycles")) or []
        if not cycles:
            raise OperatorFailed("%s has no gait cycles to tune (%s)" % (
                obj.name, info.get("gait_error") or "no complete cycle was found"))
        if self.all_cycles:
            return [(obj, info, k) for k in range(len(cycles))]
        if self.cycle >= len(cycles):
            raise OperatorFailed("%s has %d gait cycles (0..%d), there is no cycle %d"
                                 % (obj.name, len(cycles), len(cycles) - 1, self.cycle))
        return [(obj, info, self.cycle)]

    def _make_job(self, context, obj, info, cycle, clip_cache):
        prefs = preferences.get(context)
        clip = clip_cache.get(obj.name)
        if clip is None:
            clip = clip_cache[obj.name] = tune_job.load_source_clip(info)
        return tune_job.TuneJob(clip, cycle, self.budget or prefs.budget, self.seed,
                                self.threads or prefs.threads, info.get("name") or obj.name)

    def _print(self, text):
        if self.print_progress:
            print("walktune tune: " + text, flush=True)

    def _finish_job(self, obj, job):
        if job.error:
            raise OperatorFailed("%s cycle %d: %s" % (obj.name, job.cycle, job.error))
        entry = _store(obj, job)
        message = _describe(obj, entry)
        self._print(message)
        return entry, message

    def execute(self, context):
        try:
            plan = self._plan(context)
            clips = {}
            messages = []
            for obj, info, cycle in plan:
                job = self._make_job(context, obj, info, cycle, clips)
                self._print("%s cycle %d: %d evaluations, seed %d, %d threads"
                            % (obj.name, job.cycle, job.budget, job.seed, job.threads))
                if self.print_progress:
                    job.add_listener(self._progress_printer(obj, job))
                job.run()
                messages.append(self._finish_job(obj, job)[1])
        except (OperatorFailed, tune_job.TuneFailed) as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        except Exception as exc:
            traceback.print_exc()
            self.report({'ERROR'}, "walktune tune failed unexpectedly: %s" % exc)
            return {'CANCELLED'}
        for message in messages:
            self.report({'INFO'}, "Tuned " + message)
        return {'FINISHED'}

    def _progress_printer(self, obj, job):
        state = {"last": 0.0}

        def report(p):
            # At most twice a second: a pipeline's log wants a heartbeat, not ten lines a second.
            now = time.perf_counter()
            if now - state["last"] >= 0.5:
                state["last"] = now
                print("walktune tune: %s cycle %d: %d/%d evaluations, best f %.3f, MPJPE %.2f cm" % (
                    obj.name, job.cycle, p["evaluations"], p["budget"], p["best_f"], 100 * p["best_mpjpe_m"]),
                    flush=True)
        return report

    # -- modal ------------------------------------------------------------------------------------

    def invoke(self, context, _event):
        if context.window is None or bpy.app.background:
            return self.execute(context)
        if RUNNING:
            self.report({'WARNING'}, "A walktune tune is already running (Esc or Cancel stops it)")
            return {'CANCELLED'}
        try:
            self._queue = self._plan(context)
        except OperatorFailed as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        self._clips = {}
        self._messages = []
        self._count = len(self._queue)
        self._job = None
        if not self._start_next(context):
            return {'CANCELLED'}
        self._timer = context.window_manager.event_timer_add(0.1, window=context.window)
        context.window_manager.modal_handler_add(self)
        return {'RUNNING_MODAL'}

    def _start_next(self, context):
        obj, info, cycle = self._queue.pop(0)
        try:
            job = self._make_job(context, obj, info, cycle, self._clips)
        except tune_job.TuneFailed as exc:
            self.report({'ERROR'}, str(exc))
            return False
        self._obj_name = obj.name
        self._job = job
        RUNNING.clear()
        RUNNING.update({"armature": obj.name, "cycle": job.cycle, "index": self._count - len(self._queue),
                        "count": self._count, "progress": job.snapshot(), "job": job})
        job.start()
        return True

    def _status(self, context, text):
        workspace = getattr(context, "workspace", None)
        if workspace is not None:
            workspace.status_text_set(text)
        screen = getattr(context, "screen", None)
        for area in (screen.areas if screen is not None else ()):
            if area.type == 'VIEW_3D':
                area.tag_redraw()

    def _end(self, context):
        context.window_manager.event_timer_remove(self._timer)
        RUNNING.clear()
        self._status(context, None)

    def modal(self, context, event):
        job = self._job
        if event.type == 'ESC' and event.value == 'PRESS':
            job.cancel()
            self._queue = []  # Esc stops the whole run; the current cycle keeps its best set.
            return {'RUNNING_MODAL'}
        if event.type != 'TIMER':
            return {'PASS_THROUGH'}
        progress = job.snapshot()
        RUNNING["progress"] = progress
        if job.is_alive():
            self._status(context, "walktune: tuning %s cycle %d (%d/%d): %d/%d evaluations, best MPJPE %.2f cm%s  "
                         "- Esc to stop" % (
                             self._obj_name, job.cycle, RUNNING["index"], self._count, progress["evaluations"],
                             progress["budget"], 100 * progress["best_mpjpe_m"],
                             ", stopping..." if job.cancelled else ""))
            return {'RUNNING_MODAL'}
        job.join()
        obj = bpy.data.objects.get(self._obj_name)
        try:
            if obj is None:
                raise OperatorFailed("the armature %r was removed while it was being tuned" % self._obj_name)
            self._messages.append(self._finish_job(obj, job)[1])
        except OperatorFailed as exc:
            self._end(context)
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        if job.cancelled:
            self._queue = []
        if self._queue and self._start_next(context):
            return {'RUNNING_MODAL'}
        self._end(context)
        for message in self._messages:
            self.report({'INFO'}, "Tuned " + message)
        return {'FINISHED'}

    def cancel(self, context):
        # Blender calls this when the window closes or the file is reloaded mid-run.
        if self._job is not None:
            self._job.cancel()
            self._job.join()
        self._end(context)


class WALKTUNE_OT_tune_cancel(bpy.types.Operator):
    """Stop the running tune, keeping the best parameter set found so far"""

    bl_idname = "walktune.tune_cancel"
    bl_label = "Cancel Tune"
    bl_description = "Stop the running walktune tune; the best parameter set found so far is stored"

    @classmethod
    def poll(cls, _context):
        return bool(RUNNING)

    def execute(self, _context):
        job = RUNNING.get("job")
        if job is None:
            return {'CANCELLED'}
        job.cancel()
        self.report({'INFO'}, "Stopping the tune of %s cycle %d" % (RUNNING["armature"], RUNNING["cycle"]))
        return {'FINISHED'}


# -- Preview ---------------------------------------------------------------------------------------

MOCAP_ACTION = "walktune_mocap_action"
PREVIEW_ACTION = "walktune_preview_action"


def mocap_action(obj):
    """The MoCap Action of `obj`, remembered the first time a preview replaces it on the object."""
    name = obj.get(MOCAP_ACTION)
    if isinstance(name, str):
        return bpy.data.actions.get(name)
    anim = obj.animation_data
    return anim.action if anim is not None else None


def preview_action(obj):
    name = obj.get(PREVIEW_ACTION)
    return bpy.data.actions.get(name) if isinstance(name, str) else None


def _built_from_object(obj, clip):
    from . import armature_build
    from .. import rotations

    import numpy as np

    bones = obj.data.bones
    names = list(clip.joint_names)
    missing = [n for n in names if n not in bones]
    if missing:
        raise OperatorFailed("%s lacks bones for the clip's joints %s; re-import the clip"
                             % (obj.name, ", ".join(missing[:3])))
    parents = [int(p) for p in clip.parents]
    heads, rest_rotations = rotations.rest_world(parents, clip.rest_translations, clip.rest_rotations)
    bone_rest = np.array([np.array(bones[n].matrix_local.to_3x3()) for n in names])
    has_location = np.array([any(c.lower().endswith("position") for c in chans) for chans in clip.raw.channels])
    modes = [obj.pose.bones[n].rotation_mode for n in names]
    if "AXIS_ANGLE" in modes:
        raise OperatorFailed("%s has axis-angle bones; walktune keys quaternion or Euler rotations" % obj.name)
    return armature_build.BuiltArmature(obj, names, bone_rest, heads, rest_rotations, has_location, modes)


class WALKTUNE_OT_preview(bpy.types.Operator):
    """Key the tuned procedural walk on the armature as a new Action beside its MoCap Action"""

    bl_idname = "walktune.preview"
    bl_label = "Preview Tuned Walk"
    bl_description = ("Generate the tuned procedural walk on the armature's own skeleton and key it in a new "
                      "Action (the MoCap Action is kept; switch between them with MoCap / Procedure)")
    bl_options = {'REGISTER', 'UNDO'}

    armature: StringProperty(name="Armature", description="Armature to preview on (empty: the active object)",
                             options={'HIDDEN', 'SKIP_SAVE'})
    cycle: IntProperty(name="Cycle", description="Tuned cycle whose set is used; -1: the last tuned",
                       default=-1, min=-1)
    cycles: IntProperty(name="Cycles", description="Gait cycles of walk to key", default=4, min=1, max=100)

    def execute(self, context):
        from . import motion_keys
        from ..io import params_file

        created = []
        try:
            obj, info = _armature(context, self.armature)
            entry = tuned_sets.find(obj, self.cycle)
            if entry is None:
                raise OperatorFailed("%s has no tuned set%s; run Tune first" % (
                    obj.name, "" if self.cycle < 0 else " for cycle %d" % self.cycle))
            clip = tune_job.load_source_clip(info)
            native = tune_job._native()
            prov = entry["params"]["provenance"]
            # The tuned cycle's own duration, in the clip's frames, so the preview walks at its pace.
            frames_per_cycle = max(8, int(prov["cycle_end_frame"]) - int(prov["cycle_start_frame"]))
            fps = float(info.get("fps") or clip.fps)
            walk = native.synthesize(clip, params_file.params_vector(entry["params"]), self.cycles,
                                     frames_per_cycle, fps)
            # Over the MoCap and heading its way, so switching MoCap / Procedure compares like with like.
            pelvis = native.map_roles(list(clip.joint_names), list(clip.parents))["pelvis"]
            walk = preview_place.placed_walk(walk, clip, prov["cycle_start_frame"], prov["cycle_end_frame"], pelvis)
            built = _built_from_object(obj, clip)
            mocap = mocap_action(obj)
            if mocap is not None:
                obj[MOCAP_ACTION] = mocap.name
                mocap.use_fake_user = True  # Kept in the file while the preview is shown.
            old = preview_action(obj)
            times = motion_keys.key_times(walk.frame_count, info.get("frame_start", 1), info.get("time_scale", 1.0))
            action = motion_keys.write_motion(built, walk, "%s_walktune" % obj.name, times, created)
            action.use_fake_user = True
            if old is not None and old != action:
                # Re-previewing replaces only what walktune keyed, never the MoCap Action.
                bpy.data.actions.remove(old)
            action.name = "%s_walktune" % obj.name
            obj[PREVIEW_ACTION] = action.name
            scene_range.cover(context.scene, times[0], times[-1])
        except (OperatorFailed, tune_job.TuneFailed) as exc:
            self._undo(created)
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        except Exception as exc:
            self._undo(created)
            traceback.print_exc()
            self.report({'ERROR'}, "walktune preview failed unexpectedly: %s" % exc)
            return {'CANCELLED'}
        self.report({'INFO'}, "Keyed %d cycles of the tuned walk (cycle %d set) on %s in Action %r" % (
            self.cycles, entry["cycle"], obj.name, action.name))
        return {'FINISHED'}

    @staticmethod
    def _undo(created):
        for block in created:
            try:
                bpy.data.actions.remove(block)
            except ReferenceError:
                pass


class WALKTUNE_OT_show_action(bpy.types.Operator):
    """Show the armature's MoCap or its tuned-walk preview Action"""

    bl_idname = "walktune.show_action"
    bl_label = "Show Action"
    bl_description = "Switch the armature between its MoCap Action and the tuned walk's preview Action"
    bl_options = {'REGISTER', 'UNDO'}

    armature: StringProperty(name="Armature", description="Armature (empty: the active object)",
                             options={'HIDDEN', 'SKIP_SAVE'})
    which: EnumProperty(
        name="Action",
        items=(('MOCAP', "MoCap", "The imported motion-capture Action"),
               ('PREVIEW', "Procedure", "The tuned procedural walk keyed by Preview")),
        default='MOCAP',
    )

    def execute(self, context):
        try:
            obj, _ = _armature(context, self.armature)
        except OperatorFailed as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        action = mocap_action(obj) if self.which == 'MOCAP' else preview_action(obj)
        if action is None:
            self.report({'ERROR'}, "%s has no %s Action" % (obj.name, "MoCap" if self.which == 'MOCAP' else "preview"))
            return {'CANCELLED'}
        if self.which == 'PREVIEW' and not isinstance(obj.get(MOCAP_ACTION), str):
            current = mocap_action(obj)
            if current is not None:
                obj[MOCAP_ACTION] = current.name
        fcurves.assign_action(obj, action)
        return {'FINISHED'}


CLASSES = (WALKTUNE_OT_tune, WALKTUNE_OT_tune_cancel, WALKTUNE_OT_preview, WALKTUNE_OT_show_action)
