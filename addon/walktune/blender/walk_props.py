"""Settings of the path walk: its segments, stored on the path curve, and what the Path Walk panel picks.

The segments belong to the path (a scene may hold several paths, each with its own stepping stones
or stairs), so they are a collection on the curve object and travel with it when it is appended to
another file. The rig, the path and the bake options are the scene's.

What a Plan computed is kept on the curve as JSON (``["walktune_plan"]``, see PLAN_PROPERTY), with
the segments and the panel's settings it was planned with, so the viewport can draw its footprints and
the panel can say when they have changed since. What a Bake did is kept on the rig (``["walktune_path_walk"]``).
Why the last Plan or Bake of the path failed is kept on the curve too (``["walktune_walk_error"]``),
so the panel keeps saying it, and that the plan it shows is older, after the status bar has moved on
and after the file is saved and reopened. A Plan or Bake that failed for want of a rig, a path or a
library is kept on the scene (``["walktune_walk_input_error"]``, there may be no path to keep it on),
with the field that fixes it, so the panel says it beside that field until the field changes.
"""

import json

import bpy
from bpy.props import (BoolProperty, CollectionProperty, EnumProperty, FloatProperty, IntProperty,
                       PointerProperty, StringProperty)

PLAN_PROPERTY = "walktune_plan"
PLAN_FORMAT = "walktune.path_plan"
BAKE_PROPERTY = "walktune_path_walk"
BAKE_FORMAT = "walktune.path_walk_bake"
ERROR_PROPERTY = "walktune_walk_error"
ERROR_FORMAT = "walktune.path_walk_error"
INPUT_ERROR_PROPERTY = "walktune_walk_input_error"
INPUT_ERROR_FORMAT = "walktune.path_walk_input_error"
# The Path Walk panel's fields a missing input is picked in (walk_ops.WalkInputError.field).
INPUT_FIELDS = ("rig", "path", "library")
SEGMENT_FIELDS = ("start_m", "step_length_m", "step_height_m", "rise_m")


def redraw_viewports(_self=None, _context=None):
    """Redraws every 3D viewport (the footprint overlay); also a property update callback."""
    wm = getattr(bpy.context, "window_manager", None)
    for window in (wm.windows if wm is not None else ()):
        for area in window.screen.areas:
            if area.type == 'VIEW_3D':
                area.tag_redraw()


class WalktuneWalkSegment(bpy.types.PropertyGroup):
    """One stretch of the path, from its start to the next segment's, with its own steps and ground."""

    start_m: FloatProperty(
        name="Start",
        description="Arc length along the path (horizontal, world metres) where this segment begins; "
                    "the first segment starts at 0",
        default=0.0, min=0.0, soft_max=100.0, precision=3, unit='LENGTH', update=redraw_viewports,
    )
    step_length_m: FloatProperty(
        name="Step Length",
        description="Distance from one footprint to the next (left to right); the planner fits a whole "
                    "number of steps into the segment and reports how much it stretched them",
        default=0.7, min=0.05, soft_max=1.5, precision=3, unit='LENGTH', update=redraw_viewports,
    )
    step_height_m: FloatProperty(
        name="Step Height",
        description="How high the swing ankle rises above its planted height, over the higher of the two "
                    "footprints it leaves and reaches (raise it to step over an obstacle)",
        default=0.08, min=0.0, soft_max=0.6, precision=3, unit='LENGTH', update=redraw_viewports,
    )
    rise_m: FloatProperty(
        name="Rise",
        description="Height of this segment's ground above the path curve (a stair tread, a block)",
        default=0.0, soft_min=-1.0, soft_max=1.0, precision=3, unit='LENGTH', update=redraw_viewports,
    )


def _is_armature(_self, obj):
    return obj.type == 'ARMATURE'


def _is_curve(_self, obj):
    return obj.type == 'CURVE'


LIBRARY_ITEMS = (
    ('DEFAULT', "Default", "The gait library shipped with walktune (tuned on CMU walks)"),
    ('SCENE', "Scene", "The scene's own gait library (the Library panel)"),
    ('FILE', "File", "A walktune library JSON file"),
)


# Enum identifiers of the walk's ends and the names walktune.path_walk takes.
WALK_END_ITEMS = (
    ('STANDING', "Standing", "Both feet side by side, every joint at rest; shorter steps into and out of the gait"),
    ('MID_STRIDE', "Mid-Stride", "Cut out of a steady gait (for loops and cuts)"),
)
WALK_END_NAMES = {'STANDING': "standing", 'MID_STRIDE': "mid-stride"}


def walk_ends(settings):
    """start, end, hold_start, hold_end of the panel's settings as walktune.path_walk takes them; the
    holds count only at a standing end."""
    start, end = WALK_END_NAMES[settings.start_mode], WALK_END_NAMES[settings.end_mode]
    return (start, end, settings.hold_start if start == "standing" else 0,
            settings.hold_end if end == "standing" else 0)


class WalktunePathWalkSettings(bpy.types.PropertyGroup):
    """What the Path Walk panel plans and bakes: which rig walks which path, and how it is baked."""

    rig: PointerProperty(
        type=bpy.types.Object, name="Rig", poll=_is_armature, update=redraw_viewports,
        description="Armature that walks the path (imported from BVH, a Rigify metarig or a generated Rigify rig)",
    )
    path: PointerProperty(
        type=bpy.types.Object, name="Path", poll=_is_curve, update=redraw_viewports,
        description="Curve the walk follows, from its first point; its segments are stored on it",
    )
    library: EnumProperty(
        name="Library", items=LIBRARY_ITEMS, default='DEFAULT',
        description="Gait library that gives each step its parameters for its length and height",
    )
    library_file: StringProperty(
        name="Library File", subtype='FILE_PATH',
        description="walktune library JSON used when Library is File",
    )
    frame_start: IntProperty(
        name="Start Frame", default=1, description="Scene frame of the walk's first frame",
    )
    push_to_nla: BoolProperty(
        name="Push to NLA", default=False,
        description="Put the baked Action on an NLA track of the rig instead of leaving it active",
    )
    clamp: BoolProperty(
        name="Clamp Infeasible Steps", default=False,
        description="Clamp steps longer or higher than the legs allow (with a warning) instead of refusing them",
    )
    max_turn_deg: FloatProperty(
        name="Max Turn per Step", default=40.0, min=10.0, max=90.0, precision=1, update=redraw_viewports,
        description="Largest change of foot heading from one footprint to the next, degrees: corners are "
                    "rounded for it, and sharper ones get short turning steps (or a turn on the spot)",
    )
    # default and max: _native.DEFAULT_SMOOTHING_S and MAX_SMOOTHING_S (tests/blender/test_walk_ui.py holds
    # them equal), written out for the same reason as the holds' limit below.
    smoothing_s: FloatProperty(
        name="Smoothing (s)", default=0.05, min=0.0, max=0.2, precision=3, step=0.5,
        description="How much the body and the swinging feet are smoothed over time: the standard deviation "
                    "of a Gaussian, seconds. 0 keeps the procedure's curves as they are; planted feet stay "
                    "exact either way",
    )
    show_footprints: BoolProperty(
        name="Show Footprints", default=True, update=redraw_viewports,
        description="Draw the planned footprints of the path in the viewport",
    )
    start_mode: EnumProperty(
        name="Start", items=WALK_END_ITEMS, default='STANDING',
        description="How the walk begins: from standing, feet side by side, or already mid-stride",
    )
    end_mode: EnumProperty(
        name="End", items=WALK_END_ITEMS, default='STANDING',
        description="How the walk ends: stopping to stand, feet side by side, or still mid-stride",
    )
    # max: walktune.path_walk.MAX_HOLD_FRAMES, the native walk's (tests/blender/test_walk_ui.py holds
    # them equal); written out, as the settings register before the native module is ever loaded.
    hold_start: IntProperty(
        name="Hold Start", default=0, min=0, max=100000,
        description="Frames of the standing pose before the walk (with a standing start)",
    )
    hold_end: IntProperty(
        name="Hold End", default=0, min=0, max=100000,
        description="Frames of the standing pose after the walk (with a standing end)",
    )
    ground_collection: PointerProperty(
        type=bpy.types.Collection, name="Ground", update=redraw_viewports,
        description=("Collection of the objects the walk steps on (evaluated meshes, modifiers applied): each "
                     "footprint is cast onto them and each swing clears them; the segments' rise is then not used"),
    )


CLASSES = (WalktuneWalkSegment, WalktunePathWalkSettings)

POINTERS = (
    (bpy.types.Object, "walktune_segments",
     lambda: CollectionProperty(type=WalktuneWalkSegment, name="walktune Path Segments")),
    (bpy.types.Object, "walktune_segment_index",
     lambda: IntProperty(name="Active Segment", default=0, min=0)),
    (bpy.types.Scene, "walktune_path_walk",
     lambda: PointerProperty(type=WalktunePathWalkSettings, name="walktune Path Walk")),
)


def segments_of(curve_obj):
    """The curve's segments as plain dicts ({"start_m", "step_length_m", "step_height_m", "rise_m"}).

    Blender stores the values in single precision; they are rounded to micrometres so that 0.7 reads
    back as 0.7 in SEG.json files and messages, not 0.699999988."""
    return [{field: round(float(getattr(seg, field)), 6) for field in SEGMENT_FIELDS}
            for seg in curve_obj.walktune_segments]


def set_segments(curve_obj, segments):
    """Replaces the curve's segments with `segments` (dicts; rise_m optional)."""
    curve_obj.walktune_segments.clear()
    for values in segments:
        seg = curve_obj.walktune_segments.add()
        for field in SEGMENT_FIELDS:
            setattr(seg, field, float(values.get(field, 0.0)))
    curve_obj.walktune_segment_index = max(0, min(curve_obj.walktune_segment_index, len(segments) - 1))


def segments_document(curve_obj):
    """The curve's segments as a SEG.json document."""
    return {"segments": segments_of(curve_obj)}


def _stored_json(obj, key, fmt):
    text = obj.get(key) if obj is not None else None
    if not isinstance(text, str):
        return None
    try:
        doc = json.loads(text)
    except ValueError:
        return None
    return doc if isinstance(doc, dict) and doc.get("format") == fmt else None


def stored_plan(curve_obj):
    """The plan stored on the curve (dict with rig, segments, footsteps, warnings...) or None."""
    return _stored_json(curve_obj, PLAN_PROPERTY, PLAN_FORMAT)


# What a plan is made from besides the path and its segments: (key in plan_settings, the panel's
# property that sets it), in the panel's order.
PLAN_SETTINGS = (("library", "library"), ("library_file", "library_file"), ("clamp", "clamp"),
                 ("max_turn_deg", "max_turn_deg"), ("start", "start_mode"), ("hold_start", "hold_start"),
                 ("end", "end_mode"), ("hold_end", "hold_end"), ("ground_collection", "ground_collection"))


def plan_settings(settings, library_file=""):
    """The Path Walk panel's settings a plan or a bake is made with, as plain values (kept with the plan
    and with a failure, to tell when they changed since). library_file: a library file an operator
    was given instead of the panel's Library choice."""
    start, end, hold_start, hold_end = walk_ends(settings)
    library = ('FILE', library_file) if library_file else (
        settings.library, settings.library_file if settings.library == 'FILE' else "")
    ground = settings.ground_collection
    return {"library": library[0], "library_file": library[1], "clamp": bool(settings.clamp),
            # Single precision, as the segments: rounded so that a value reads back as it was set.
            "max_turn_deg": round(float(settings.max_turn_deg), 6), "start": start, "hold_start": hold_start,
            "end": end, "hold_end": hold_end, "ground_collection": ground.name if ground is not None else ""}


def store_plan(curve_obj, rig_obj, segments, result, settings):
    """Keeps a plan or walk `result` on the curve (all of it but the walk's Clip): what the viewport
    draws and the panel shows, and what walktune.walk_checks measures a baked walk against; with the
    segments and the settings (plan_settings) it was made with."""
    doc = {key: value for key, value in result.items() if key != "clip"}
    doc.update({"format": PLAN_FORMAT, "version": 1, "rig": rig_obj.name, "requested_segments": segments,
                "requested_settings": settings})
    from ..io.json_util import to_jsonable

    curve_obj[PLAN_PROPERTY] = json.dumps(to_jsonable(doc))
    clear_error(curve_obj)


def _panel_settings(settings):
    return settings if settings is not None else bpy.context.scene.walktune_path_walk


def plan_changes(curve_obj, plan, settings=None):
    """What the plan (or a failure's record) was made from that differs now, as the panel's field names
    ("Segments", "Start", "Max Turn per Step", ...), in the panel's order; [] when nothing does.
    `settings`: the Path Walk panel's (default: the context scene's)."""
    changed = [] if plan.get("requested_segments") == segments_of(curve_obj) else ["Segments"]
    was, now = plan.get("requested_settings"), plan_settings(_panel_settings(settings))
    if not isinstance(was, dict):
        return changed + ["Settings"]  # Made before the settings were kept with it.
    fields = _panel_settings(settings).bl_rna.properties
    for key, prop in PLAN_SETTINGS:
        name = fields[prop].name
        if was.get(key) != now[key] and name not in changed:
            changed.append(name)
    return changed


def plan_is_current(curve_obj, plan, settings=None):
    """True when the curve's segments and the panel's settings are those the plan was made with
    (plan_changes) and no Plan or Bake of the plan's rig along the curve has failed since."""
    if plan is None or plan_changes(curve_obj, plan, settings):
        return False
    return current_error(curve_obj, bpy.data.objects.get(plan.get("rig", "")), settings) is None


def store_error(curve_obj, rig_obj, operation, message, library_file=""):
    """Keeps why `operation` ("Plan" or "Bake") of `rig_obj` (None: no rig was picked) along the
    curve failed, with the segments and the panel's settings it failed with (library_file: the
    operator's own library file, as for plan_settings); the next successful plan (store_plan) clears it."""
    curve_obj[ERROR_PROPERTY] = json.dumps({
        "format": ERROR_FORMAT, "version": 1, "operation": operation, "message": message,
        "rig": rig_obj.name if rig_obj is not None else "", "requested_segments": segments_of(curve_obj),
        "requested_settings": plan_settings(bpy.context.scene.walktune_path_walk, library_file),
    })


def clear_error(curve_obj):
    if ERROR_PROPERTY in curve_obj:
        del curve_obj[ERROR_PROPERTY]


def current_error(curve_obj, rig_obj, settings=None):
    """The stored failure ({"operation", "message", "rig", ...}) of the last Plan or Bake of `rig_obj`
    along the curve, or None: none failed, or the segments or the panel's settings were changed since
    (the change may be the fix), or it was another rig's."""
    error = _stored_json(curve_obj, ERROR_PROPERTY, ERROR_FORMAT)
    if error is None or plan_changes(curve_obj, error, settings):
        return None
    return error if error.get("rig", "") == (rig_obj.name if rig_obj is not None else "") else None


def stored_bake(rig_obj):
    """What the last path-walk bake of the rig recorded (dict with action, path, warnings...) or None."""
    return _stored_json(rig_obj, BAKE_PROPERTY, BAKE_FORMAT)


def store_bake(rig_obj, record):
    rig_obj[BAKE_PROPERTY] = json.dumps(dict(record, format=BAKE_FORMAT, version=1))


def clear_bake(rig_obj):
    if BAKE_PROPERTY in rig_obj:
        del rig_obj[BAKE_PROPERTY]


def _input_choice(settings):
    return {"rig": settings.rig.name if settings.rig is not None else "",
            "path": settings.path.name if settings.path is not None else "",
            "library": settings.library, "library_file": settings.library_file}


def store_input_error(scene, operation, field, message):
    """Keeps why `operation` failed for want of the Path Walk panel's `field` (one of INPUT_FIELDS)."""
    settings = scene.walktune_path_walk
    scene[INPUT_ERROR_PROPERTY] = json.dumps(dict(
        _input_choice(settings), format=INPUT_ERROR_FORMAT, version=1, operation=operation, field=field,
        message=message))


def clear_input_error(scene):
    if INPUT_ERROR_PROPERTY in scene:
        del scene[INPUT_ERROR_PROPERTY]


def current_input_error(scene):
    """The stored missing-input failure ({"operation", "field", "message"}) while the panel's rig,
    path and library are still those it failed with (a change may be the fix), else None."""
    error = _stored_json(scene, INPUT_ERROR_PROPERTY, INPUT_ERROR_FORMAT)
    if error is None or error.get("field") not in INPUT_FIELDS:
        return None
    choice = _input_choice(scene.walktune_path_walk)
    return error if all(error.get(key) == value for key, value in choice.items()) else None
