"""Operators of the Path Walk panel: plan the footprints, bake the walk onto the rig, remove the bake,
and add or remove segments of the path.

The work is walktune.path_walk's (planner and walk synthesis, no bpy), rig_skeleton's (the rig's
skeleton as a Clip) and walk_bake's (keys in a new Action); these operators gather the inputs from
the scene, say clearly what is wrong with them, and store what the panel and the viewport show:
the plan or bake, or why it failed (walk_props.store_error), which the panel keeps showing.
"""

import time
import traceback

import bpy
from bpy.props import BoolProperty, StringProperty

from . import curve_path, ground_collection, library_store, scene_range, walk_props


class WalkInputError(Exception):
    """The scene does not hold what a path walk needs; the message is one line for the user.
    `field` names the Path Walk panel's field that fixes it (walk_props.INPUT_FIELDS) when a choice
    there is missing; the panel says it beside that field."""

    def __init__(self, message, field=None):
        super().__init__(message)
        self.field = field


def _input_errors():
    # Every error type that means "your input is wrong", as opposed to a bug: bad segments or path
    # (PathWalkError, PathError), a rig the roles cannot map or bake onto (RigError, and
    # walk_bake.BakeError, a RigError), a library file that does not validate.
    from .. import path_walk
    from ..io.json_util import FormatError
    from ..native import _native
    from .rig_skeleton import RigError

    return (WalkInputError, path_walk.PathWalkError, curve_path.PathError, RigError, FormatError, _native.Error,
            OSError, ground_collection.GroundError)


def _object(name, kind, fallback):
    if name:
        obj = bpy.data.objects.get(name)
        if obj is None:
            raise WalkInputError("no object named %r in this file" % name)
    else:
        obj = fallback
        if obj is None:
            if kind == 'ARMATURE':
                raise WalkInputError("Pick the rig (an armature) that walks.", field="rig")
            raise WalkInputError("Pick the path curve to walk along.", field="path")
    if obj.type != kind:
        raise WalkInputError("%r is a %s object, not %s" % (obj.name, obj.type.lower(),
                                                           "an armature" if kind == 'ARMATURE' else "a curve"))
    return obj


def _library(context, settings, library_file):
    """What path_walk takes as its library: None (the shipped default), a file path or a native index."""
    if library_file:
        return bpy.path.abspath(library_file), "file %s" % library_file
    if settings.library == 'DEFAULT':
        return None, "default library"
    if settings.library == 'FILE':
        if not settings.library_file:
            raise WalkInputError("Library is File but no library file is chosen: choose one.", field="library")
        path = bpy.path.abspath(settings.library_file)
        return path, "file %s" % settings.library_file
    if library_store.text_of(context.scene) is None:
        raise WalkInputError("The scene has no library yet: build one in the Library panel, or pick Default.",
                             field="library")
    return library_store.validated(context.scene).index, "scene library"


class WalkInputs:
    """Everything a plan or a bake reads from the scene, validated."""

    def __init__(self, context, rig_name="", path_name="", library_file=""):
        from .. import path_walk
        from . import rig_skeleton

        settings = context.scene.walktune_path_walk
        # A rig or curve moved by a script has a stale matrix_world until the view layer updates, and
        # the plan is made in the rig's space through it (footprints would float where it was).
        context.view_layer.update()
        self.rig = _object(rig_name, 'ARMATURE', settings.rig)
        self.path = _object(path_name, 'CURVE', settings.path)
        self.segments = walk_props.segments_of(self.path)
        if not self.segments:
            raise WalkInputError("path curve %r has no segments; add one in the Path Walk panel" % self.path.name)
        source = "segments of curve %r" % self.path.name
        path_walk.segments_from_json({"segments": self.segments}, source)
        self.points, self.scale = curve_path.armature_points(self.path, self.rig)
        self.armature_segments = curve_path.segments_in_armature_space(self.segments, self.scale)
        self.library, self.library_label = _library(context, settings, library_file)
        # What the plan is made with, kept with it so the panel can tell when the settings changed.
        self.settings = walk_props.plan_settings(settings, library_file)
        self.skeleton = rig_skeleton.rig_clip(self.rig)
        self.clamp = settings.clamp
        self.start, self.end, self.hold_start, self.hold_end = walk_props.walk_ends(settings)
        self.max_turn_deg = settings.max_turn_deg
        self.smoothing_s = settings.smoothing_s
        # The ground from the scene, in the rig's armature space, where the walk is made.
        self.ground_collection = settings.ground_collection
        self.ground = None
        if self.ground_collection is not None:
            self.ground = ground_collection.armature_ground(self.ground_collection, context.evaluated_depsgraph_get(),
                                                            self.rig)
        render = context.scene.render
        self.fps = render.fps / render.fps_base

    def walk(self, fps=None):
        """path_walk.walk with these inputs, at the scene's frame rate or at `fps`."""
        from .. import path_walk

        return path_walk.walk(self.skeleton.clip, self.points, self.armature_segments, library=self.library,
                              fps=self.fps if fps is None else fps, clamp=self.clamp, preset=self.skeleton.preset,
                              start=self.start, end=self.end, hold_start=self.hold_start, hold_end=self.hold_end,
                              max_turn_deg=self.max_turn_deg, ground=self.ground, smoothing_s=self.smoothing_s)


class Progress:
    """Reports a long job's progress through the window manager's cursor counter and, headless, as
    lines on stdout (one every ten percent)."""

    def __init__(self, context, label, print_lines):
        self.wm = context.window_manager
        self.label = label
        self.print_lines = print_lines
        self.last_printed = -1
        self.started = time.perf_counter()
        self.wm.progress_begin(0, 100)

    def update(self, fraction, what=""):
        percent = int(max(0.0, min(1.0, fraction)) * 100)
        self.wm.progress_update(percent)
        if self.print_lines and percent // 10 > self.last_printed // 10:
            self.last_printed = percent
            print("walktune %s: %3d%% %s (%.1f s)" % (self.label, percent, what, time.perf_counter() - self.started),
                  flush=True)

    def end(self):
        self.wm.progress_end()


def _store_failure(context, operation, rig_name, path_name, message, field=None, library_file=""):
    # A missing choice of the panel's on the scene, beside its field; anything else on the path the
    # operator ran on, with the segments it failed for.
    if field is not None and not rig_name and not path_name:
        walk_props.store_input_error(context.scene, operation, field, message)
        walk_props.redraw_viewports()
        return
    settings = context.scene.walktune_path_walk
    path = bpy.data.objects.get(path_name) if path_name else settings.path
    if path is None or path.type != 'CURVE':
        return
    rig = bpy.data.objects.get(rig_name) if rig_name else settings.rig
    walk_props.store_error(path, rig, operation, message, library_file)
    walk_props.redraw_viewports()


def _run(operator, context, operation, work):
    """`work()`'s result, or {'CANCELLED'} after reporting and storing why it failed: the message
    of an input error (the user's to fix) as it is, anything else as a bug."""
    field = None
    try:
        result = work()
        walk_props.clear_input_error(context.scene)
        return result
    except _input_errors() as exc:
        message = str(exc)
        field = getattr(exc, "field", None)
    except Exception as exc:  # A bug, not the user's input: keep the traceback for the report.
        traceback.print_exc()
        message = "walktune path walk %s failed unexpectedly (%s: %s); the traceback is in the system console" % (
            operation.lower(), type(exc).__name__, exc)
    operator.report({'ERROR'}, message)
    _store_failure(context, operation, operator.rig, operator.path, message, field,
                   getattr(operator, "library_file", ""))
    return {'CANCELLED'}


def _note_ground(result, inputs):
    # Which collection the stored plan stood on (the acceptance test rebuilds the ground from it).
    if inputs.ground_collection is not None:
        result["ground_collection"] = inputs.ground_collection.name


def _segment_lines(result):
    from ..cli.cmd_walk import turning_line

    return [turning_line(result).strip()] + [
        "segment %d: %d steps of %.3f m (asked %.3f, stretch %.3f), height %.3f m, rise %.3f m"
        % (s["index"], s["step_count"], s["step_length_m"], s["requested_step_length_m"], s["stretch"],
           s["step_height_m"], s["rise_m"]) for s in result.get("segments") or []]


class WALKTUNE_OT_walk_plan(bpy.types.Operator):
    """Plan the footprints of the rig along the path (drawn in the viewport) without baking"""

    bl_idname = "walktune.walk_plan"
    bl_label = "Plan Footprints"
    bl_description = ("Plan the footprints of the rig along the path curve from its segments and draw them in "
                      "the viewport; the panel lists steps per segment and how much they were stretched")
    bl_options = {'REGISTER', 'UNDO'}

    rig: StringProperty(name="Rig", description="Armature (empty: the Path Walk panel's rig)",
                        options={'HIDDEN', 'SKIP_SAVE'})
    path: StringProperty(name="Path", description="Path curve (empty: the Path Walk panel's path)",
                         options={'HIDDEN', 'SKIP_SAVE'})

    def execute(self, context):
        return _run(self, context, "Plan", lambda: self._plan(context))

    def _plan(self, context):
        from .. import path_walk

        inputs = WalkInputs(context, self.rig, self.path)
        result = path_walk.plan(inputs.skeleton.clip, inputs.points, inputs.armature_segments,
                                library=inputs.library, clamp=inputs.clamp, preset=inputs.skeleton.preset,
                                start=inputs.start, end=inputs.end, max_turn_deg=inputs.max_turn_deg,
                                ground=inputs.ground)
        _note_ground(result, inputs)
        walk_props.store_plan(inputs.path, inputs.rig, inputs.segments, result, inputs.settings)
        walk_props.redraw_viewports()
        for warning in result.get("warnings") or []:
            self.report({'WARNING'}, warning)
        self.report({'INFO'}, "Planned %d footprints along %s for %s" % (
            len(result.get("footsteps") or []), inputs.path.name, inputs.rig.name))
        return {'FINISHED'}


class WALKTUNE_OT_walk_bake(bpy.types.Operator):
    """Generate the walk along the path on the rig's own skeleton and bake it into a new Action"""

    bl_idname = "walktune.walk_bake"
    bl_label = "Bake Path Walk"
    bl_description = ("Generate the walk along the path curve, step by step from the gait library, on the rig's "
                      "own skeleton and key it into a new Action of the rig (its own Action is kept; baking "
                      "again replaces only what walktune baked)")
    bl_options = {'REGISTER', 'UNDO'}

    rig: StringProperty(name="Rig", description="Armature (empty: the Path Walk panel's rig)",
                        options={'HIDDEN', 'SKIP_SAVE'})
    path: StringProperty(name="Path", description="Path curve (empty: the Path Walk panel's path)",
                         options={'HIDDEN', 'SKIP_SAVE'})
    library_file: StringProperty(name="Library File", subtype='FILE_PATH', options={'HIDDEN', 'SKIP_SAVE'},
                                 description="walktune library JSON (empty: the panel's Library choice)")
    print_progress: BoolProperty(name="Print Progress", default=False, options={'HIDDEN', 'SKIP_SAVE'},
                                 description="Print progress lines on stdout (batch)")

    def execute(self, context):
        return _run(self, context, "Bake", lambda: self._bake(context))

    def _bake(self, context):
        from . import walk_bake

        settings = context.scene.walktune_path_walk
        progress = Progress(context, "bake", self.print_progress or bpy.app.background)
        try:
            progress.update(0.0, "reading the rig, the path and its segments")
            inputs = WalkInputs(context, self.rig, self.path, self.library_file)
            progress.update(0.05, "synthesising the walk (%s)" % inputs.library_label)
            result = inputs.walk()
            _note_ground(result, inputs)
            frames = result["frame_count"]
            progress.update(0.4, "keying %d frames on %d bones" % (frames, len(inputs.skeleton.bone_names)))
            report = walk_bake.bake_walk(
                inputs.rig, result["clip"], inputs.skeleton, frame_start=settings.frame_start,
                push_to_nla=settings.push_to_nla,
                progress=lambda fraction: progress.update(0.4 + 0.6 * fraction, "keying"))
        finally:
            progress.end()
        walk_props.store_plan(inputs.path, inputs.rig, inputs.segments, result, inputs.settings)
        warnings = list(result.get("warnings") or []) + list(report.warnings)
        walk_props.store_bake(inputs.rig, {
            "action": report.action_name, "path": inputs.path.name, "library": inputs.library_label,
            "frame_start": report.frame_start, "frame_count": frames, "fps": inputs.fps,
            "footsteps": len(result["footsteps"]), "segments": result["segments"], "warnings": warnings,
            "scale": inputs.scale, "nla_track": report.nla_track,
            "max_turn_deg": result["max_turn_deg"], "turning_steps": result["turning_steps"],
            "smoothing_s": result["smoothing_s"],
        })
        scene_range.cover(context.scene, report.frame_start, report.frame_end)
        if self.print_progress or bpy.app.background:
            for line in _segment_lines(result):
                print("walktune bake: " + line, flush=True)
        for warning in warnings:
            self.report({'WARNING'}, warning)
        self.report({'INFO'}, "Walked along '%s' (%d footprints, %s) in %.1f s. %s" % (
            inputs.path.name, len(result["footsteps"]), inputs.library_label, time.perf_counter() - progress.started,
            report.summary()))
        walk_props.redraw_viewports()
        return {'FINISHED'}


class WALKTUNE_OT_walk_remove_bake(bpy.types.Operator):
    """Remove the walk walktune baked onto the rig and give the rig back its own Action"""

    bl_idname = "walktune.walk_remove_bake"
    bl_label = "Remove Path Walk"
    bl_description = "Remove the Action (and NLA track) walktune baked onto the rig; the rig's own Action is restored"
    bl_options = {'REGISTER', 'UNDO'}

    rig: StringProperty(name="Rig", description="Armature (empty: the Path Walk panel's rig)",
                        options={'HIDDEN', 'SKIP_SAVE'})

    def execute(self, context):
        from . import walk_bake

        try:
            rig = _object(self.rig, 'ARMATURE', context.scene.walktune_path_walk.rig)
        except WalkInputError as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        try:
            outcome = walk_bake.remove_walk(rig)
        except walk_bake.RigError as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        walk_props.clear_bake(rig)
        if not outcome:
            self.report({'WARNING'}, outcome.message)
            return {'CANCELLED'}
        self.report({'INFO'}, outcome.message)
        return {'FINISHED'}


def _path_curve(context):
    path = context.scene.walktune_path_walk.path
    return path if path is not None and path.type == 'CURVE' else None


class WALKTUNE_OT_walk_segment_add(bpy.types.Operator):
    """Add a segment to the path, starting halfway between the active segment and the next"""

    bl_idname = "walktune.walk_segment_add"
    bl_label = "Add Segment"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return _path_curve(context) is not None

    def execute(self, context):
        path = _path_curve(context)
        segments = walk_props.segments_of(path)
        if not segments:
            segments = [{"start_m": 0.0, "step_length_m": 0.7, "step_height_m": 0.08, "rise_m": 0.0}]
            index = 0
        else:
            active = min(path.walktune_segment_index, len(segments) - 1)
            try:
                length = float(curve_path.path_length(path))
            except curve_path.PathError as exc:
                self.report({'ERROR'}, str(exc))
                return {'CANCELLED'}
            start = segments[active]["start_m"]
            end = segments[active + 1]["start_m"] if active + 1 < len(segments) else length
            if not end - start > 0.02:
                self.report({'ERROR'}, "no room after segment %d (it ends %.3f m after its start)" % (active, end - start))
                return {'CANCELLED'}
            new = dict(segments[active], start_m=round(0.5 * (start + end), 3))
            index = active + 1
            segments.insert(index, new)
        walk_props.set_segments(path, segments)
        path.walktune_segment_index = index
        return {'FINISHED'}


class WALKTUNE_OT_walk_segment_remove(bpy.types.Operator):
    """Remove the active segment of the path (the first keeps starting at 0)"""

    bl_idname = "walktune.walk_segment_remove"
    bl_label = "Remove Segment"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        path = _path_curve(context)
        return path is not None and len(path.walktune_segments) > 0

    def execute(self, context):
        path = _path_curve(context)
        segments = walk_props.segments_of(path)
        index = min(path.walktune_segment_index, len(segments) - 1)
        del segments[index]
        if segments:
            segments[0]["start_m"] = 0.0
        walk_props.set_segments(path, segments)
        path.walktune_segment_index = max(0, index - 1)
        return {'FINISHED'}


def _rig_length(rig, what):
    """The walk's clearance over a ground from the scene ("CLEARANCE") or how far above where it stands
    it looks for it ("REACH") for `rig`, in world metres; None without a rig that walks (the segments then
    keep their step heights, and the highest surface counts)."""
    from ..native import _native
    from . import rig_skeleton

    if rig is None:
        return None
    try:
        clip = rig_skeleton.rig_clip(rig).clip
        legs = _native.GROUND_CLEARANCE_LEGS if what == "CLEARANCE" else _native.GROUND_REACH_LEGS
        return legs * float(_native.leg_length(clip)) * curve_path.rig_scale(rig)
    except _input_errors():
        return None


class WALKTUNE_OT_walk_segments_from_ground(bpy.types.Operator):
    """Fill the path's segments from the Ground collection: a segment wherever the ground's height along
    the path changes, with its rise and a step height that clears it"""

    bl_idname = "walktune.walk_segments_from_ground"
    bl_label = "Segments from Ground"
    bl_description = ("Replace the path's segments with one per stretch of even ground under the path (from the "
                      "Ground collection): its rise, the step length of the segment that was there (one step on a "
                      "short tread) and a step height that clears it")
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return _path_curve(context) is not None and context.scene.walktune_path_walk.ground_collection is not None

    def execute(self, context):
        from .. import path_walk

        settings = context.scene.walktune_path_walk
        path, collection = _path_curve(context), settings.ground_collection
        try:
            context.view_layer.update()
            ground = ground_collection.world_ground(collection, context.evaluated_depsgraph_get(), settings.rig)
            points = curve_path.world_points(path)
            segments = path_walk.segments_from_ground(points, ground, template=walk_props.segments_of(path),
                                                      margin_m=_rig_length(settings.rig, "CLEARANCE"),
                                                      reach_m=_rig_length(settings.rig, "REACH"),
                                                      source="ground collection %r" % collection.name)
        except (curve_path.PathError, ground_collection.GroundError, path_walk.PathWalkError) as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        walk_props.set_segments(path, segments)
        path.walktune_segment_index = 0
        walk_props.redraw_viewports()
        rises = [s["rise_m"] for s in segments]
        self.report({'INFO'}, "%d segments along %s from ground %s (rise %.3f to %.3f m)" % (
            len(segments), path.name, collection.name, min(rises), max(rises)))
        return {'FINISHED'}


CLASSES = (WALKTUNE_OT_walk_plan, WALKTUNE_OT_walk_bake, WALKTUNE_OT_walk_remove_bake,
           WALKTUNE_OT_walk_segment_add, WALKTUNE_OT_walk_segment_remove, WALKTUNE_OT_walk_segments_from_ground)
