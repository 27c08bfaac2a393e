"""``tune [--armature NAME | --all] [--cycle K | --all-cycles] [--budget N] [--seed S] [--threads T]``:
tunes walktune armatures of the scene with walktune.tune and stores the sets on them; may save."""

import sys

import bpy

NAME = "tune"
HELP = "Tune the procedural walk to gait cycles of walktune armatures (stores the sets on them)"


def add_arguments(parser):
    which = parser.add_mutually_exclusive_group()
    which.add_argument("--armature", metavar="NAME", help="armature to tune (default: the active object)")
    which.add_argument("--all", action="store_true", help="tune every armature imported with walktune")
    cycles = parser.add_mutually_exclusive_group()
    cycles.add_argument("--cycle", type=int, default=-1, metavar="K",
                        help="gait cycle to tune (0-based; default: the steadiest one)")
    cycles.add_argument("--all-cycles", action="store_true", help="tune every gait cycle of each clip")
    parser.add_argument("--budget", type=int, default=0, metavar="EVALS",
                        help="objective evaluations per cycle (default: the add-on preference)")
    parser.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    parser.add_argument("--threads", type=int, default=0,
                        help="annealing threads (default: the add-on preference); the result does not depend on it")
    parser.add_argument("--save", metavar="OUT.blend", help="save the scene to this .blend file afterwards")


def check_arguments(args):
    from . import ArgumentError, check_save

    if args.cycle < -1:
        raise ArgumentError("walktune batch tune: --cycle %d must be a cycle index (0 or more)" % args.cycle)
    if args.budget < 0:
        raise ArgumentError("walktune batch tune: --budget %d must be positive" % args.budget)
    if args.seed < 0:
        raise ArgumentError("walktune batch tune: --seed %d must not be negative" % args.seed)
    if args.threads < 0:
        raise ArgumentError("walktune batch tune: --threads %d must be at least 1" % args.threads)
    check_save("tune", args.save)


def _targets(args):
    from .. import clip_info

    if args.all:
        return sorted((o for o in bpy.context.scene.objects if o.type == 'ARMATURE' and clip_info.load(o)),
                      key=lambda o: o.name)
    if args.armature:
        obj = bpy.data.objects.get(args.armature)
        return [obj] if obj is not None else args.armature
    obj = bpy.context.view_layer.objects.active
    return [obj] if obj is not None else []


def run(args):
    from . import operator_message, save_if_asked

    targets = _targets(args)
    if isinstance(targets, str):
        print("walktune tune: there is no object named %r" % targets, file=sys.stderr, flush=True)
        return 1
    if not targets:
        print("walktune tune: no walktune armature to tune (import a clip first)", file=sys.stderr, flush=True)
        return 1
    for obj in targets:
        try:
            bpy.ops.walktune.tune(armature=obj.name, cycle=args.cycle, all_cycles=args.all_cycles,
                                  budget=args.budget, seed=args.seed, threads=args.threads, print_progress=True)
        except RuntimeError as exc:
            print("walktune tune: %s" % operator_message(exc, "tune failed"), file=sys.stderr, flush=True)
            return 1
    return save_if_asked("tune", args.save)
