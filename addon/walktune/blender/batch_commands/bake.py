"""``bake --rig OBJECT --path CURVE [--segments SEG.json] [--library LIB.json] [--ground COLLECTION]
[--segments-from-ground] [--max-turn-deg D] [--start/--end standing|mid-stride] [--hold-start N] [--hold-end N]``: walks the rig
along the path curve with walktune.walk_bake (the Path Walk panel's Bake), printing progress; may save.

Without --segments the segments stored on the curve are used; with it, the file's segments replace
the curve's, so the saved scene shows (and re-bakes) what was baked. Without --library the shipped
default library is used. --ground sets the Path Walk panel's Ground collection (kept in the saved
scene): the walk steps on its meshes. --segments-from-ground then fills the curve's segments from that
ground, as the panel's Segments from Ground does.
"""

import os
import sys

import bpy

NAME = "bake"
HELP = "Bake a walk along a path curve onto a rig (segments from the curve or SEG.json)"


def add_arguments(parser):
    parser.add_argument("--rig", required=True, metavar="OBJECT", help="armature object that walks")
    parser.add_argument("--path", required=True, metavar="CURVE", help="curve object the walk follows")
    parser.add_argument("--segments", metavar="SEG.json",
                        help='segments {"segments": [{"start_m", "step_length_m", "step_height_m", "rise_m"}]} '
                             "(default: the segments stored on the curve); they replace the curve's")
    parser.add_argument("--library", metavar="LIB.json", help="walktune gait library (default: the shipped one)")
    parser.add_argument("--frame-start", type=int, default=1, help="scene frame of the walk's first frame (default 1)")
    parser.add_argument("--push-to-nla", action="store_true", help="put the baked Action on an NLA track")
    parser.add_argument("--clamp", action="store_true",
                        help="clamp infeasible steps (with a warning) instead of failing on them")
    parser.add_argument("--ground", metavar="COLLECTION",
                        help="collection whose meshes the walk steps on (default: the Path Walk panel's Ground)")
    parser.add_argument("--segments-from-ground", action="store_true",
                        help="fill the curve's segments from the Ground collection before baking "
                             "(the panel's Segments from Ground)")
    from ...cli.cmd_walk import add_walk_shape_options

    add_walk_shape_options(parser)
    parser.add_argument("--save", metavar="OUT.blend", help="save the scene to this .blend file afterwards")


def check_arguments(args):
    from . import ArgumentError, check_save

    from ...cli.cmd_walk import walk_shape_problem

    problem = walk_shape_problem(args)
    if problem:
        raise ArgumentError("walktune batch bake: %s" % problem)
    if args.segments is not None:
        args.segments_list = _read_segments(args.segments, ArgumentError)
    if args.segments is not None and args.segments_from_ground:
        raise ArgumentError("walktune batch bake: --segments and --segments-from-ground both set the segments; "
                            "give one")
    if args.library is not None:
        from ...io.json_util import FormatError
        from ...io.library_file import load_library

        if not os.path.isfile(args.library):
            raise ArgumentError("walktune batch bake: --library %r is not a file" % args.library)
        try:
            load_library(args.library)
        except (FormatError, OSError) as exc:
            raise ArgumentError("walktune batch bake: --library: %s" % exc) from None
    check_save("bake", args.save)


def _read_segments(path, error):
    from ...io.json_util import FormatError, read_json
    from ...path_walk import PathWalkError, segments_from_json

    if not os.path.isfile(path):
        raise error("walktune batch bake: --segments %r is not a file" % path)
    try:
        return segments_from_json(read_json(path), path)
    except (FormatError, PathWalkError, OSError) as exc:
        raise error("walktune batch bake: --segments: %s" % exc) from None


def _object(name, kind, option):
    obj = bpy.data.objects.get(name)
    if obj is None:
        known = sorted(o.name for o in bpy.data.objects if o.type == kind)
        return None, "--%s %r: no such object in the scene (%s objects: %s)" % (
            option, name, kind.lower(), ", ".join(known) or "none")
    if obj.type != kind:
        return None, "--%s %r is not %s (it is %s)" % (option, name, _a(kind), _a(obj.type))
    return obj, None


def _a(kind):
    word = kind.lower().replace("_", " ")
    return ("an " if word[0] in "aeiou" else "a ") + word


def run(args):
    from .. import walk_props
    from . import operator_message, save_if_asked

    rig, error = _object(args.rig, 'ARMATURE', "rig")
    path, error = (None, error) if error else _object(args.path, 'CURVE', "path")
    if error:
        print("walktune bake: %s" % error, file=sys.stderr, flush=True)
        return 1
    scene = bpy.context.scene
    settings = scene.walktune_path_walk
    if args.ground is not None:
        collection = bpy.data.collections.get(args.ground)
        if collection is None:
            print("walktune bake: --ground %r: no such collection in the scene (collections: %s)" % (
                args.ground, ", ".join(sorted(c.name for c in bpy.data.collections)) or "none"),
                file=sys.stderr, flush=True)
            return 2
        settings.ground_collection = collection
    if args.segments is not None:
        walk_props.set_segments(path, args.segments_list)
        print("walktune bake: %d segments from %s stored on %s" % (len(path.walktune_segments), args.segments,
                                                                   path.name), flush=True)
    settings.rig, settings.path = rig, path
    if args.segments_from_ground:
        if settings.ground_collection is None:
            print("walktune bake: --segments-from-ground: no ground collection (give --ground COLLECTION or set "
                  "the Path Walk panel's Ground)", file=sys.stderr, flush=True)
            return 2
        try:
            bpy.ops.walktune.walk_segments_from_ground()
        except RuntimeError as exc:
            print("walktune bake: %s" % operator_message(exc, "segments from the ground failed"), file=sys.stderr,
                  flush=True)
            return 1
        print("walktune bake: %d segments from the ground of collection %s stored on %s" % (
            len(path.walktune_segments), settings.ground_collection.name, path.name), flush=True)
    settings.frame_start = args.frame_start
    settings.push_to_nla = args.push_to_nla
    settings.clamp = args.clamp
    settings.start_mode = args.start.upper().replace("-", "_")
    settings.end_mode = args.end.upper().replace("-", "_")
    settings.hold_start, settings.hold_end = args.hold_start, args.hold_end
    settings.max_turn_deg = args.max_turn_deg
    if args.smoothing is not None:
        settings.smoothing_s = args.smoothing
    library = os.path.abspath(args.library) if args.library else ""
    if not library:
        settings.library = 'DEFAULT'
    print("walktune bake: %s along %s (%d segments), library %s" % (
        rig.name, path.name, len(path.walktune_segments), library or "default"), flush=True)
    if settings.ground_collection is not None:
        print("walktune bake: on the ground of collection %s" % settings.ground_collection.name, flush=True)
    try:
        bpy.ops.walktune.walk_bake(rig=rig.name, path=path.name, library_file=library, print_progress=True)
    except RuntimeError as exc:
        print("walktune bake: %s" % operator_message(exc, "bake failed"), file=sys.stderr, flush=True)
        return 1
    bake = walk_props.stored_bake(rig)
    print("walktune bake: action %s, frames %d-%d, %d footprints" % (
        bake["action"], bake["frame_start"], bake["frame_start"] + bake["frame_count"] - 1, bake["footsteps"]),
        flush=True)
    for warning in bake.get("warnings") or []:
        print("walktune bake: warning: %s" % warning, flush=True)
    return save_if_asked("bake", args.save)
