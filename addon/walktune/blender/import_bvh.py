"""The ``walktune.import_bvh`` operator: File > Import > MoCap BVH (walktune).

The operator is thin: the native core reads, converts and analyses the clip (walktune._native),
armature_build and motion_keys turn it into Blender data, clip_info stores what the panel shows.
Everything that can fail on the user's input (reading, unit detection, options) happens before the
first datablock is created, and anything created is removed again if a later step fails, so a bad
file leaves the scene exactly as it was.
"""

import json
import math
import os
import time
import traceback

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, StringProperty
from bpy_extras.io_utils import ImportHelper

from . import armature_build, clip_info, motion_keys

# Relative tolerance under which a file's frame rate is taken as the whole number it rounds to: BVH
# frame times are written with about 7 decimals (0.0083333 for 120 fps), so their reciprocal is off
# by a few parts per million, while real non-integer rates (29.97) are off by parts per thousand.
_INTEGER_RATE_TOLERANCE = 1e-4


class ImportFailed(Exception):
    """The clip could not be imported; the message is one line for the user."""


def scene_rate(frame_time):
    """Blender (fps, fps_base) for a BVH frame time in seconds, fps an integer as Blender needs.

    Near-integer rates snap to fps_base 1 (120 for a frame time of 0.0083333); other rates keep
    fps = round(rate) and carry the rest in fps_base, as fps / fps_base is the real rate.
    """
    if not frame_time > 0.0:
        raise ImportFailed("the frame time must be positive, got %r" % frame_time)
    rate = 1.0 / frame_time
    nearest = int(round(rate))
    if nearest >= 1 and abs(rate - nearest) <= _INTEGER_RATE_TOLERANCE * rate:
        return nearest, 1.0
    fps = max(1, nearest)
    return fps, fps / rate


def _native():
    # walktune.native raises NativeModuleError (an ImportError) with what to rebuild; that is the
    # user's message, not a bug report.
    try:
        from ..native import _native
    except ImportError as exc:
        raise ImportFailed(str(exc)) from None
    return _native


def _json_default(value):
    # The core returns plain Python containers, but numpy scalars and arrays may slip in.
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError("%r is not JSON serialisable" % (value,))


def _remove_datablocks(created):
    for block in reversed(created):
        try:
            if isinstance(block, bpy.types.Object):
                bpy.data.objects.remove(block, do_unlink=True)
            elif isinstance(block, bpy.types.Armature):
                bpy.data.armatures.remove(block, do_unlink=True)
            elif isinstance(block, bpy.types.Action):
                bpy.data.actions.remove(block, do_unlink=True)
        except ReferenceError:
            pass  # Already gone with its owner.


def import_bvh_file(context, filepath, *, scale=0.0, axis_forward="AUTO", axis_up="AUTO", rotate_mode="NATIVE",
                    frame_start=1, use_fps_scale=False, update_scene_fps=True, update_scene_duration=True,
                    still_channels_one_key=True):
    """Imports one BVH file into the active collection; returns (armature object, info, warnings).

    Raises ImportFailed with a one-line message, with the scene unchanged, when the clip cannot be
    imported. "AUTO" axes (or "") are detected from the motion; the axes used are stored in the info.
    """
    native = _native()
    started = time.perf_counter()
    warnings = []
    if scale < 0.0:
        raise ImportFailed("scale must be 0 (detect) or a positive number of metres per file unit, got %g" % scale)
    try:
        raw = native.read_bvh(filepath)
        clip = native.import_clip(raw, unit_scale=float(scale), axis_forward=_native_axis(axis_forward),
                                  axis_up=_native_axis(axis_up))
    except native.Error as exc:
        raise ImportFailed(str(exc)) from None
    except OSError as exc:
        raise ImportFailed("%s: %s" % (filepath, exc.strerror or exc)) from None
    if clip.frame_count < 1:
        raise ImportFailed("%s: the MOTION section has no frames" % filepath)
    warnings.extend(clip.warnings)

    try:
        # The standing pose from the clip's frames, kept per bone so that a walk baked on this armature
        # later stands as this clip does (the armature itself keeps the file's rest pose).
        standing = native.standing_offsets(clip)
    except native.Error as exc:
        standing = None
        warnings.append("Standing pose unavailable: %s" % exc)
    try:
        gait = native.analyze_gait(clip)
        gait_error = None
    except native.Error as exc:
        gait = None
        gait_error = str(exc)
        warnings.append("Gait analysis unavailable: %s" % gait_error)

    scene = context.scene
    fps, fps_base = scene_rate(raw.frame_time)
    if update_scene_fps or not use_fps_scale:
        time_scale = 1.0
    else:
        time_scale = (scene.render.fps / scene.render.fps_base) * raw.frame_time
    times = motion_keys.key_times(clip.frame_count, frame_start, time_scale)
    name = bpy.path.display_name_from_filepath(filepath)

    created = []
    try:
        built = armature_build.build_armature(context, name, clip, rotate_mode, created)
        motion_keys.write_motion(built, clip, name, times, created, still_channels_one_key=still_channels_one_key)
        info = {
            "source": filepath,
            "name": os.path.basename(filepath),
            "unit_scale": float(clip.unit_scale),
            "unit_detected": bool(clip.unit_detected),
            "unit_rule": clip.unit_evidence["rule"],
            "axis_forward": clip.axis_forward,
            "axis_up": clip.axis_up,
            "axis_up_detected": clip.up_evidence["rule"] == "motion",
            "rotate_mode": rotate_mode,
            "joint_count": len(clip.joint_names),
            "frame_count": int(clip.frame_count),
            "frame_time": float(raw.frame_time),
            "fps": float(clip.fps),
            "frame_start": int(frame_start),
            "time_scale": float(time_scale),
            "gait": gait,
            "gait_error": gait_error,
        }
        if standing is not None:
            info["standing"] = {bone: [float(v) for v in q] for bone, q in zip(built.bone_names, standing)}
        clip_info.store(built.obj, json.loads(json.dumps(info, default=_json_default)))
    except Exception:
        _remove_datablocks(created)
        raise

    if update_scene_fps:
        scene.render.fps = fps
        scene.render.fps_base = fps_base
    if update_scene_duration:
        scene.frame_start = int(frame_start)
        scene.frame_end = int(frame_start) + int(math.ceil((clip.frame_count - 1) * time_scale - 1e-9))
        scene.frame_set(int(frame_start))
    info["seconds"] = time.perf_counter() - started
    return built.obj, info, warnings


_AXES = (
    ('AUTO', "Detect", "Detect the up axis from the motion (feet to head); forward follows it"),
    ('X', "X", "Positive X axis"),
    ('Y', "Y", "Positive Y axis"),
    ('Z', "Z", "Positive Z axis"),
    ('-X', "-X", "Negative X axis"),
    ('-Y', "-Y", "Negative Y axis"),
    ('-Z', "-Z", "Negative Z axis"),
)


def _native_axis(axis):
    return "" if axis in ("AUTO", "") else axis


def _next_axis(axis):
    # Forward and up must differ in their axis letter; move the other one to the next letter.
    letters = "XYZ"
    sign = "-" if axis.startswith("-") else ""
    return sign + letters[(letters.index(axis[-1]) + 1) % 3]


def _same_axis(forward, up):
    return "AUTO" not in (forward, up) and forward[-1] == up[-1]


# The importer's Unit menu: metres per file unit of each choice (Automatic detects it, Custom is the
# Scale field). A number field alone cannot say "automatic", it shows 0.000000.
_UNITS = (
    ('AUTO', "Automatic", "Detect the unit from the leg bones, checked against the pelvis height over the motion", 0.0),
    ('CMU', "CMU", "CMU cgspeed conversions: 1 unit = 0.056444 m", 0.056444),
    ('CENTIMETRE', "Centimetres", "1 unit = 0.01 m", 0.01),
    ('METRE', "Metres", "1 unit = 1 m", 1.0),
    ('MILLIMETRE', "Millimetres", "1 unit = 0.001 m", 0.001),
    ('INCH', "Inches", "1 unit = 0.0254 m", 0.0254),
    ('CUSTOM', "Custom", "Metres per file unit given in the Scale field", 0.0),
)
_UNIT_METRES = {u[0]: u[3] for u in _UNITS}


def _unit_changed(self, _context):
    # A Scale left from a custom choice would otherwise outrank the unit picked now.
    if self.unit != 'CUSTOM':
        self.scale = 0.0


def unit_scale_of(unit, scale):
    """Metres per file unit the import uses: a given Scale (scripts set it) wins, else the Unit menu's
    (0 = detect)."""
    return float(scale) if scale > 0.0 else _UNIT_METRES[unit]


def _forward_changed(self, _context):
    if _same_axis(self.axis_forward, self.axis_up):
        self.axis_up = _next_axis(self.axis_up)


def _up_changed(self, _context):
    if _same_axis(self.axis_forward, self.axis_up):
        self.axis_forward = _next_axis(self.axis_forward)


class WALKTUNE_OT_import_bvh(bpy.types.Operator, ImportHelper):
    """Import a motion-capture BVH file as an armature with its motion and its gait analysis"""

    bl_idname = "walktune.import_bvh"
    bl_label = "Import MoCap BVH"
    bl_description = ("Import a motion-capture BVH file as an animated armature and analyse its walk "
                      "(foot contacts, steps, gait cycles)")
    bl_options = {'REGISTER', 'UNDO'}

    filename_ext = ".bvh"
    filter_glob: StringProperty(default="*.bvh", options={'HIDDEN'})

    unit: EnumProperty(
        name="Unit",
        description="Length unit of the file",
        items=[u[:3] for u in _UNITS], default='AUTO', update=_unit_changed,
    )
    scale: FloatProperty(
        name="Scale",
        description=("Metres per file unit (Unit: Custom). From a script, a value above 0 wins over "
                     "Unit; 0 leaves it to Unit"),
        default=0.0, min=0.0, soft_max=10.0, precision=6, options={'SKIP_SAVE'},
    )
    axis_forward: EnumProperty(
        name="Forward",
        description=("Axis of the file that points forward; Detect uses -Z for a Y-up file (as Blender's "
                     "bundled BVH importer) and Y for a Z-up one"),
        items=_AXES, default='AUTO', update=_forward_changed,
    )
    axis_up: EnumProperty(
        name="Up",
        description="Axis of the file that points up; Detect finds it from the motion (Y for most BVH files)",
        items=_AXES, default='AUTO', update=_up_changed,
    )
    rotate_mode: EnumProperty(
        name="Rotation",
        description="Rotation mode of the pose bones",
        items=(
            ('QUATERNION', "Quaternion", "Convert rotations to quaternions"),
            ('NATIVE', "Euler (Native)", "Use each joint's rotation order from the file"),
            ('XYZ', "Euler (XYZ)", "Convert rotations to Euler XYZ"),
            ('XZY', "Euler (XZY)", "Convert rotations to Euler XZY"),
            ('YXZ', "Euler (YXZ)", "Convert rotations to Euler YXZ"),
            ('YZX', "Euler (YZX)", "Convert rotations to Euler YZX"),
            ('ZXY', "Euler (ZXY)", "Convert rotations to Euler ZXY"),
            ('ZYX', "Euler (ZYX)", "Convert rotations to Euler ZYX"),
        ),
        default='NATIVE',
    )
    frame_start: IntProperty(
        name="Start Frame",
        description="Scene frame of the file's first frame",
        default=1,
    )
    use_fps_scale: BoolProperty(
        name="Scale FPS",
        description=("Space the keys so the clip plays at its own speed at the scene's frame rate "
                     "(only when the scene frame rate is not updated)"),
        default=False,
    )
    update_scene_fps: BoolProperty(
        name="Update Scene FPS",
        description="Set the scene's frame rate to the file's (non-integer rates use the FPS base)",
        default=True,
    )
    update_scene_duration: BoolProperty(
        name="Update Scene Duration",
        description="Set the scene's frame range to the clip's frames",
        default=True,
    )
    still_channels_one_key: BoolProperty(
        name="One Key for Still Channels",
        description=("A channel whose value never changes over the clip gets a single key instead of "
                     "one per frame: the same motion, a lighter Action"),
        default=True,
    )

    def execute(self, context):
        try:
            obj, info, warnings = import_bvh_file(
                context, self.filepath, scale=unit_scale_of(self.unit, self.scale), axis_forward=self.axis_forward,
                axis_up=self.axis_up, rotate_mode=self.rotate_mode, frame_start=self.frame_start,
                use_fps_scale=self.use_fps_scale, update_scene_fps=self.update_scene_fps,
                update_scene_duration=self.update_scene_duration,
                still_channels_one_key=self.still_channels_one_key)
        except ImportFailed as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        except Exception as exc:  # A bug, not the user's file: keep the traceback for the report.
            traceback.print_exc()
            self.report({'ERROR'}, "walktune import failed unexpectedly: %s" % exc)
            return {'CANCELLED'}
        for warning in warnings:
            self.report({'WARNING'}, warning)
        steps, _, _ = clip_info.step_summary(info)
        self.report({'INFO'}, "Imported %s: %d joints, %d frames at %g fps, %s, %d steps (%.2f s)" % (
            info["name"], info["joint_count"], info["frame_count"], info["fps"], clip_info.units_summary(info),
            steps, info["seconds"]))
        return {'FINISHED'}

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        layout.prop(self, "unit")
        if self.unit == 'CUSTOM':
            layout.prop(self, "scale")
        layout.prop(self, "axis_forward")
        layout.prop(self, "axis_up")
        layout.prop(self, "rotate_mode")
        layout.prop(self, "frame_start")
        layout.prop(self, "update_scene_fps")
        row = layout.row()
        row.enabled = not self.update_scene_fps
        row.prop(self, "use_fps_scale")
        layout.prop(self, "update_scene_duration")


def menu_func_import(self, context):
    self.layout.operator(WALKTUNE_OT_import_bvh.bl_idname, text="MoCap BVH (walktune)")


CLASSES = (WALKTUNE_OT_import_bvh,)

# Menu entries added by registration, as (menu type, draw function).
MENUS = ((bpy.types.TOPBAR_MT_file_import, menu_func_import),)
