"""``library build [--selected] [-o LIB.json]``, ``library load LIB.json``, ``library save -o LIB.json``:
the scene's gait library through walktune.build_library / load_library / save_library; may save."""

import json
import sys

import bpy

NAME = "library"
HELP = "Build, load or save the scene's gait library (a Text datablock in the .blend)"


def add_arguments(parser):
    parser.add_argument("action", choices=("build", "load", "save", "show"),
                        help="build: from the tuned sets of the scene's armatures; load: read LIB.json; "
                             "save: write it to -o; show: print its summary")
    parser.add_argument("file", nargs="?", metavar="LIB.json", help="library file to read (load)")
    parser.add_argument("-o", "--output", metavar="LIB.json", help="also write the library to this file")
    parser.add_argument("--selected", action="store_true", help="build from the selected armatures only")
    parser.add_argument("--save", metavar="OUT.blend", help="save the scene to this .blend file afterwards")


def check_arguments(args):
    import os

    from . import ArgumentError, check_save

    if args.action == "load":
        if not args.file:
            raise ArgumentError("walktune batch library load: LIB.json is required")
        if not os.path.isfile(args.file):
            raise ArgumentError("walktune batch library load: %r is not a file" % args.file)
    elif args.file:
        raise ArgumentError("walktune batch library %s: unexpected argument %r (use -o to write a file)"
                            % (args.action, args.file))
    if args.action == "save" and not args.output:
        raise ArgumentError("walktune batch library save: -o LIB.json is required")
    if args.output:
        folder = os.path.dirname(os.path.abspath(args.output))
        if not os.path.isdir(folder):
            raise ArgumentError("walktune batch library: -o folder %r does not exist" % folder)
    check_save("library", args.save)


def run(args):
    import os

    from .. import library_store
    from . import operator_message, save_if_asked

    try:
        if args.action == "build":
            bpy.ops.walktune.build_library(selected_only=args.selected)
        elif args.action == "load":
            bpy.ops.walktune.load_library(filepath=os.path.abspath(args.file))
        if args.output:
            bpy.ops.walktune.save_library(filepath=os.path.abspath(args.output))
    except RuntimeError as exc:
        print("walktune library: %s" % operator_message(exc, "library %s failed" % args.action),
              file=sys.stderr, flush=True)
        return 1
    doc = library_store.document(bpy.context.scene)
    if doc is None:
        print("walktune library: the scene has no gait library", file=sys.stderr, flush=True)
        return 1
    count, lengths, heights = library_store.summary(doc)
    print("walktune library: %d samples, step length %.3f-%.3f m, step height %.3f-%.3f m%s" % (
        count, lengths[0], lengths[1], heights[0], heights[1],
        ", written to %s" % os.path.abspath(args.output) if args.output else ""), flush=True)
    if args.action == "show":
        print(json.dumps([{"id": s["id"], "clip": s["provenance"]["clip"], **s["coordinates"],
                           "mpjpe_m": s["fit"].get("mpjpe_m")} for s in doc["samples"]]), flush=True)
    return save_if_asked("library", args.save)
