"""``walktune synth``: generate the procedural walk on a clip's skeleton and write it as BVH.

    walktune synth [--params P.json] [--set NAME=VALUE ...] --skeleton CLIP.bvh --cycles N
                   [--fps F] [--frames-per-cycle K] -o OUT.bvh

The parameters start from the defaults (or a walktune.params file) and --set overrides single ones;
NAME is a parameter of `walktune params` (leg_length ones in leg lengths), or such a name with ``_m``
appended to give it in metres on this skeleton (e.g. step_length_m=0.7). The output has the skeleton
file's joints, units, axes and channel layout, so any BVH reader opens it.
"""

import math
import os

from .common import CliError, add_clip_options, load_clip

DEFAULT_CYCLE_SECONDS = 1.1  # A relaxed adult cadence, about 109 steps a minute.


def register(subparsers):
    parser = subparsers.add_parser(
        "synth",
        prog="walktune synth",
        help="generate a procedural walk on a BVH skeleton and write it as BVH",
        description="Generate the procedural walk (defaults, a walktune.params file, and --set overrides) "
                    "on the skeleton of a BVH clip and write it as BVH in that file's layout.",
    )
    parser.add_argument("--skeleton", required=True, metavar="CLIP.bvh",
                        help="BVH file whose skeleton (joints, units, axes, channels) the walk uses")
    parser.add_argument("--params", metavar="P.json", help="walktune.params file to start from (default: defaults)")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", dest="overrides",
                        help="override one parameter; NAME_m gives a leg_length parameter in metres (repeatable)")
    parser.add_argument("--cycles", type=int, default=2, metavar="N", help="gait cycles to generate (default 2)")
    parser.add_argument("--fps", type=float, default=None, metavar="F",
                        help="frames per second of the output (default: the skeleton file's)")
    parser.add_argument("--frames-per-cycle", type=int, default=None, metavar="K",
                        help="frames per gait cycle (default: %.1f s of frames at --fps)" % DEFAULT_CYCLE_SECONDS)
    parser.add_argument("--preset", default="auto", help="joint-name preset for the role mapping (default: auto)")
    parser.add_argument("-o", "--output", required=True, metavar="OUT.bvh", help="BVH file to write")
    add_clip_options(parser)
    parser.set_defaults(func=run)
    return parser


def parse_override(text):
    """'NAME=VALUE' -> (name, float); CliError naming the option on anything else."""
    name, sep, value = text.partition("=")
    name = name.strip()
    if not sep or not name:
        raise CliError("--set: %r is not NAME=VALUE" % text)
    try:
        number = float(value)
    except ValueError:
        raise CliError("--set %s: %r is not a number" % (name, value.strip())) from None
    if not math.isfinite(number):
        raise CliError("--set %s: %r is not a finite number" % (name, value.strip()))
    return name, number


def apply_overrides(values, table, overrides, leg_length_m):
    """Applies --set overrides to ``values`` (in place); checks names and bounds."""
    index = {row["name"]: i for i, row in enumerate(table)}
    for text in overrides:
        name, number = parse_override(text)
        given, given_number = name, number
        if name not in index and name.endswith("_m") and name[:-2] in index \
                and table[index[name[:-2]]]["unit"] == "leg_length":
            name = name[:-2]
            number = number / leg_length_m
        if name not in index:
            raise CliError("--set: unknown parameter %r (`walktune params` lists them)" % given)
        row = table[index[name]]
        if not row["lower"] <= number <= row["upper"]:
            extra = ""
            if row["unit"] == "leg_length":
                extra = " (%.4g..%.4g m on this skeleton, leg %.4g m)" % (
                    row["lower"] * leg_length_m, row["upper"] * leg_length_m, leg_length_m)
            raise CliError("--set %s: %.6g is outside the bounds [%g, %g] %s%s"
                           % (given, given_number, row["lower"], row["upper"], row["unit"], extra))
        values[index[name]] = number
    return values


def check_options(args):
    if args.cycles < 1:
        raise CliError("--cycles: must be at least 1 (got %d)" % args.cycles)
    if args.fps is not None and not (math.isfinite(args.fps) and args.fps > 0):
        raise CliError("--fps: must be a positive number (got %r)" % args.fps)
    if args.frames_per_cycle is not None and args.frames_per_cycle < 4:
        raise CliError("--frames-per-cycle: must be at least 4 (got %d)" % args.frames_per_cycle)
    folder = os.path.dirname(os.path.abspath(args.output))
    if not os.path.isdir(folder):
        raise CliError("-o: folder %s does not exist" % folder)


def run(args):
    from ..native import _native
    from ..io import params_file

    check_options(args)
    clip = load_clip(args.skeleton, args.unit_scale, args.axis_forward, args.axis_up)
    roles = _native.map_roles(clip.joint_names, clip.parents, args.preset)
    if not roles["complete"]:
        raise CliError("%s: the skeleton's joints do not map to every role the walk needs (preset %s); "
                       "missing: %s" % (args.skeleton, roles["preset"], ", ".join(roles["missing"])))
    leg = _native.leg_length(clip, args.preset)
    table = _native.param_table()
    if args.params:
        values = params_file.params_vector(params_file.read_params(args.params))
    else:
        values = _native.default_params()
    values = apply_overrides(values.copy(), table, args.overrides, leg)

    fps = args.fps if args.fps is not None else (clip.fps if clip.fps > 0 else 30.0)
    frames_per_cycle = args.frames_per_cycle or max(4, int(round(DEFAULT_CYCLE_SECONDS * fps)))
    walk = _native.synthesize(clip, values, args.cycles, frames_per_cycle, fps, args.preset)
    if walk.raw is None:
        raise CliError("%s: the skeleton has no BVH layout to write the walk in" % args.skeleton)
    _native.write_bvh(walk.raw, args.output)
    step_length = values[[r["name"] for r in table].index("step_length")] * leg
    step_height = values[[r["name"] for r in table].index("step_height")] * leg
    print("wrote %s: %d cycles x %d frames at %g fps (%d frames, %.2f s); step length %.3f m, step height "
          "%.3f m, leg %.3f m, speed %.2f m/s"
          % (args.output, args.cycles, frames_per_cycle, fps, args.cycles * frames_per_cycle,
             args.cycles * frames_per_cycle / fps, step_length, step_height, leg,
             2.0 * step_length * fps / frames_per_cycle))
    return 0
