"""``walktune walk``: a walk along a path with per-segment step constraints, written as BVH.

    walktune walk [--library LIB.json] --path PATH.json --skeleton CLIP.bvh -o OUT.bvh
                  [--footsteps-json F.json] [--fps F] [--clamp] [--max-turn-deg D]
                  [--start standing|mid-stride] [--end standing|mid-stride] [--hold-start N] [--hold-end N]

PATH.json is ``{"points": [[x, y, z], ...], "segments": [{"start_m", "step_length_m", "step_height_m",
"rise_m"}, ...]}`` in metres, Z up. The walk is generated on the skeleton of CLIP.bvh, with parameters
per step interpolated from the gait library (default: the shipped one), and written in that file's
units, axes and channel layout. F.json lists the footprints (the ground point under the ankle during
each stance) with the frame of each contact. By default the walk starts from standing and stops
standing (feet side by side, every joint at rest); ``mid-stride`` cuts it out of a steady gait instead.
--max-turn-deg limits the change of foot heading from one footprint to the next (default 40): corners
are rounded for it, and where the path leaves no room (a narrow U-turn, a path that doubles back) the
walk takes turning steps, counted in the summary.

PATH.json may carry a "ground" (``{"mesh": {"vertices", "triangles"}}`` or ``{"height_field": {"origin",
"cell_m", "heights"}}``, docs/walk.md): the footprints are then cast onto it (the segments' rise is not
used) and every swing clears the geometry under it by the margin.
"""

import math
import os
import sys

from .common import CliError, add_clip_options, load_clip


def register(subparsers):
    parser = subparsers.add_parser(
        "walk",
        prog="walktune walk",
        help="walk along a path with per-segment step length/height/rise and write it as BVH",
        description="Plan footsteps along a path (PATH.json), synthesise the walk on a BVH skeleton with "
                    "parameters from the gait library, and write it as BVH.",
    )
    parser.add_argument("--path", required=True, metavar="PATH.json",
                        help="path points and segments, and optionally the ground (a mesh or a height field)")
    parser.add_argument("--skeleton", required=True, metavar="CLIP.bvh", help="BVH file whose skeleton walks")
    parser.add_argument("--library", metavar="LIB.json", help="gait library (default: the shipped one)")
    parser.add_argument("-o", "--output", required=True, metavar="OUT.bvh", help="BVH file to write")
    parser.add_argument("--footsteps-json", metavar="F.json", help="also write the planned footprints")
    parser.add_argument("--fps", type=float, default=30.0, metavar="F", help="frames per second (default 30)")
    parser.add_argument("--step-seconds", type=float, default=0.0, metavar="S",
                        help="duration of every step (default: the cadence model, about 0.55 s)")
    parser.add_argument("--clamp", action="store_true",
                        help="clamp infeasible segments (too long a step, too high a rise) with a warning "
                             "instead of failing")
    add_walk_shape_options(parser)
    parser.add_argument("--preset", default="auto", help="joint-name preset for the role mapping (default: auto)")
    add_clip_options(parser)
    parser.set_defaults(func=run)
    return parser


def add_walk_shape_options(parser):
    """The options that shape a path walk, shared by `walktune walk` and `batch.py bake`: the turn
    limit, how it starts and ends, the standing holds and the smoothing."""
    parser.add_argument("--max-turn-deg", type=float, default=40.0, metavar="D",
                        help="largest change of foot heading from one footprint to the next, degrees "
                             "(10-90, default 40)")
    parser.add_argument("--start", choices=("standing", "mid-stride"), default="standing",
                        help="standing: start with both feet side by side (default); mid-stride: already walking")
    parser.add_argument("--end", choices=("standing", "mid-stride"), default="standing",
                        help="standing: stop with both feet side by side (default); mid-stride: still walking")
    parser.add_argument("--hold-start", type=int, default=0, metavar="N",
                        help="frames of the standing pose before the walk (needs --start standing)")
    parser.add_argument("--hold-end", type=int, default=0, metavar="N",
                        help="frames of the standing pose after the walk (needs --end standing)")
    parser.add_argument("--smoothing", type=float, default=None, metavar="S",
                        help="standard deviation, seconds, of the Gaussian the body and the swings are smoothed "
                             "with over time (0-0.2; default 0.05; 0: the procedure's curves as they are)")


def walk_shape_problem(args):
    """What is wrong with the add_walk_shape_options values of `args`, as "--option: why", or None."""
    from .. import path_walk

    lo, hi = path_walk.MAX_TURN_RANGE_DEG
    if not (math.isfinite(args.max_turn_deg) and lo <= args.max_turn_deg <= hi):
        return "--max-turn-deg: must be a number of degrees in [%g, %g] (got %r)" % (lo, hi, args.max_turn_deg)
    for option, value, end in (("--hold-start", args.hold_start, args.start), ("--hold-end", args.hold_end, args.end)):
        problem = path_walk.hold_problem(value, end, option.replace("hold-", ""))
        if problem:
            return "%s: %s" % (option, problem)
    if args.smoothing is not None:
        problem = path_walk.smoothing_problem(args.smoothing)
        if problem:
            return "--smoothing: %s" % problem
    return None


def _check_output(option, path):
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise CliError("%s: folder %s does not exist" % (option, folder))


def footsteps_document(result):
    """The F.json document of a walk() result."""
    keys = ("foot", "position", "toe_position", "heading_rad", "segment", "contact_frame", "ankle_planted",
            "toe_planted", "ground_z", "turning", "pitch_rad")
    return {
        "format": "walktune.footsteps",
        "version": 1,
        "fps": result["fps"],
        "frame_count": result["frame_count"],
        "ankle_height_m": list(result["ankle_height_m"]),
        "toe_height_m": list(result["toe_height_m"]),
        "start": result["start"],
        "end": result["end"],
        "footsteps": [{k: f[k] for k in keys} for f in result["footsteps"]],
        "segments": result["segments"],
        "warnings": result["warnings"],
        "max_turn_deg": result["max_turn_deg"],
        "turning_steps": result["turning_steps"],
        "sole_m": result["sole_m"],
    }


def turning_line(result):
    """The summary's line on turning: the limit and the turning steps the planner inserted."""
    return ("  turning: at most %g degrees a step, %d turning steps at sharp corners"
            % (result["max_turn_deg"], result["turning_steps"]))


def run(args):
    from .. import path_walk
    from ..io.atomic import write_json_atomic
    from ..io.json_util import read_json
    from ..native import _native

    if not (math.isfinite(args.fps) and 0 < args.fps <= 1000):
        raise CliError("--fps: must be a number in (0, 1000] (got %r)" % args.fps)
    problem = walk_shape_problem(args)
    if problem:
        raise CliError(problem)
    if not (math.isfinite(args.step_seconds) and args.step_seconds >= 0):
        raise CliError("--step-seconds: must be 0 (cadence model) or positive (got %r)" % args.step_seconds)
    _check_output("-o", args.output)
    if args.footsteps_json:
        _check_output("--footsteps-json", args.footsteps_json)
    try:
        doc = read_json(args.path)
        points, segments = path_walk.path_from_json(doc, args.path)
        ground = path_walk.ground_of_path_json(doc, args.path)
        clip = load_clip(args.skeleton, args.unit_scale, args.axis_forward, args.axis_up)
        roles = _native.map_roles(clip.joint_names, clip.parents, args.preset)
        if not roles["complete"]:
            raise CliError("%s: the skeleton's joints do not map to every role the walk needs (preset %s); "
                           "missing: %s" % (args.skeleton, roles["preset"], ", ".join(roles["missing"])))
        result = path_walk.walk(clip, points, segments, library=args.library, fps=args.fps, clamp=args.clamp,
                                preset=args.preset, step_seconds=args.step_seconds, source=args.path,
                                start=args.start, end=args.end, hold_start=args.hold_start,
                                hold_end=args.hold_end, max_turn_deg=args.max_turn_deg, ground=ground,
                                smoothing_s=args.smoothing)
    except path_walk.PathWalkError as exc:
        raise CliError(str(exc)) from None
    walk = result["clip"]
    if walk.raw is None:
        raise CliError("%s: the skeleton has no BVH layout to write the walk in" % args.skeleton)
    _native.write_bvh(walk.raw, args.output)
    if args.footsteps_json:
        write_json_atomic(args.footsteps_json, footsteps_document(result))
    for warning in result["warnings"]:
        print("warning: %s" % warning, file=sys.stderr)
    on_path = len(result["footsteps"]) - 1
    print("wrote %s: %d frames at %g fps (%.2f s), %d footsteps on the path, leg %.3f m"
          % (args.output, result["frame_count"], result["fps"], (result["frame_count"] - 1) / result["fps"],
             on_path, result["leg_length_m"]))
    if "ground_surface" in result:
        print("  ground from %s: %d triangles; footprints cast onto it, swings clear it by %.3f m"
              % (args.path, result["ground_surface"]["triangles"], result["ground_surface"]["clearance_margin_m"]))
    for s in result["segments"]:
        print("  segment %d: %.2f-%.2f m, %d steps of %.3f m (asked %.3f m, stretch %.3f), height %.3f m, rise %.3f m"
              % (s["index"], s["start_m"], s["end_m"], s["step_count"], s["step_length_m"],
                 s["requested_step_length_m"], s["stretch"], s["step_height_m"], s["rise_m"]))
    print(turning_line(result))
    if args.footsteps_json:
        print("wrote %s: %d footprints" % (args.footsteps_json, len(result["footsteps"])))
    return 0
