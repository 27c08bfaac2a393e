"""``import CLIP.bvh``: imports a clip with walktune.import_bvh, prints its gait analysis, may save."""

import json
import os
import sys
import time

import bpy

NAME = "import"
HELP = "Import a BVH clip as an animated armature and print its gait analysis"


def add_arguments(parser):
    parser.add_argument("clip", metavar="CLIP.bvh", help="BVH file to import")
    parser.add_argument("--scale", type=float, default=0.0,
                        help="metres per file unit (default 0: detect from the leg bones and the motion)")
    parser.add_argument("--axis-forward", default="AUTO", choices=("AUTO", "X", "Y", "Z", "-X", "-Y", "-Z"),
                        help="file axis pointing forward (default AUTO: -Z for Y up, Y for Z up)")
    parser.add_argument("--axis-up", default="AUTO", choices=("AUTO", "X", "Y", "Z", "-X", "-Y", "-Z"),
                        help="file axis pointing up (default AUTO: detected from the motion)")
    parser.add_argument("--rotate-mode", default="NATIVE",
                        choices=("QUATERNION", "NATIVE", "XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"),
                        help="pose bone rotation mode (default NATIVE: each joint's order from the file)")
    parser.add_argument("--frame-start", type=int, default=1, help="scene frame of the clip's first frame")
    parser.add_argument("--save", metavar="OUT.blend", help="save the scene to this .blend file afterwards")
    parser.add_argument("--json", action="store_true",
                        help="print the stored clip info as one JSON line (the last line of stdout) "
                             "instead of tables; progress goes to stderr")


def check_arguments(args):
    from . import ArgumentError

    if not os.path.isfile(args.clip):
        raise ArgumentError("walktune batch import: CLIP.bvh %r is not a file" % args.clip)
    if not args.scale >= 0.0:
        raise ArgumentError("walktune batch import: --scale must be 0 (detect) or positive, got %r" % args.scale)
    if "AUTO" not in (args.axis_forward, args.axis_up) and args.axis_forward[-1] == args.axis_up[-1]:
        raise ArgumentError("walktune batch import: --axis-forward %s and --axis-up %s use the same axis"
                            % (args.axis_forward, args.axis_up))
    if args.save is not None:
        if not args.save.endswith(".blend"):
            raise ArgumentError("walktune batch import: --save %r must end in .blend" % args.save)
        folder = os.path.dirname(os.path.abspath(args.save))
        if not os.path.isdir(folder):
            raise ArgumentError("walktune batch import: --save folder %r does not exist" % folder)


def _steps_table(info):
    from ..clip_info import scene_frame, step_summary

    gait = info.get("gait")
    if not gait:
        return ["gait analysis unavailable: %s" % info.get("gait_error")]
    count, mean_length, mean_height = step_summary(info)
    lines = [
        "gait: %d steps, %d cycles, speed %.3f m/s, leg length %.3f m, mean step length %.3f m, "
        "mean step height %.3f m" % (count, len(gait.get("cycles") or []), gait.get("speed_mps", 0.0),
                                     gait.get("leg_length_m", 0.0), mean_length, mean_height),
        "steps:",
        "  %4s  %4s  %8s  %12s  %12s  %10s" % ("#", "foot", "frame", "length (m)", "height (m)", "rise (m)"),
    ]
    for index, step in enumerate(gait.get("steps") or []):
        lines.append("  %4d  %4s  %8g  %12.4f  %12.4f  %10.4f" % (
            index + 1, step["foot"], scene_frame(info, step["contact_frame"]), step["step_length_m"],
            step["step_height_m"], step.get("rise_m", 0.0)))
    lines.append("cycles:")
    lines.append("  %4s  %4s  %8s  %8s" % ("#", "foot", "start", "end"))
    for index, cycle in enumerate(gait.get("cycles") or []):
        lines.append("  %4d  %4s  %8g  %8g" % (index + 1, cycle["foot"], scene_frame(info, cycle["start_frame"]),
                                               scene_frame(info, cycle["end_frame"])))
    return lines


def run(args):
    from .. import clip_info

    progress = sys.stderr if args.json else sys.stdout
    path = os.path.abspath(args.clip)
    print("walktune import: reading %s" % path, file=progress, flush=True)
    started = time.perf_counter()
    try:
        bpy.ops.walktune.import_bvh(
            filepath=path, scale=args.scale, axis_forward=args.axis_forward, axis_up=args.axis_up,
            rotate_mode=args.rotate_mode, frame_start=args.frame_start)
    except RuntimeError as exc:
        # The operator's ERROR report, as "Error: <message>".
        message = str(exc).strip().splitlines()[-1] if str(exc).strip() else "import failed"
        print("walktune import: %s" % message, file=sys.stderr, flush=True)
        return 1
    obj = bpy.context.view_layer.objects.active
    info = clip_info.load(obj)
    if info is None:
        print("walktune import: the operator finished but left no walktune clip on the active object",
              file=sys.stderr, flush=True)
        return 1
    print("walktune import: armature %r, %d joints, %d frames at %g fps, %s, in %.2f s" % (
        obj.name, info["joint_count"], info["frame_count"], info["fps"], clip_info.units_summary(info),
        time.perf_counter() - started), file=progress, flush=True)
    if args.save:
        out = os.path.abspath(args.save)
        bpy.ops.wm.save_as_mainfile(filepath=out, check_existing=False)
        print("walktune import: saved %s" % out, file=progress, flush=True)
    if args.json:
        print(json.dumps(info, separators=(",", ":")), flush=True)
    else:
        print("\n".join(_steps_table(info)), flush=True)
    return 0
