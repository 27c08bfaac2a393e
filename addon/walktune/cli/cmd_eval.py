"""``walktune eval P.json CLIP.bvh``: how well a parameter set fits a clip's gait cycle.

Reports eq. 1's objective, the MPJPE (mean per-joint position error) and the worst joint, for the
parameter set and for the default parameters, on the cycle the set was tuned on when the file's
provenance names this clip (same file name and cycle frames), else on --cycle or the steadiest cycle.
"""

import os

from .common import CliError, add_clip_options, format_table, print_json
from .cmd_tune import DEFAULT_FRAMES_PER_CYCLE, check_frames_per_cycle, cycle_indices, prepare_fit, read_param_set


def register(subparsers):
    parser = subparsers.add_parser(
        "eval",
        prog="walktune eval",
        help="measure how well a parameter set fits a clip (objective, MPJPE, worst joint)",
        description="Evaluate a walktune.params file against a gait cycle of a BVH clip.",
    )
    parser.add_argument("params", metavar="P.json", help="parameter-set file (walktune.params)")
    parser.add_argument("clip", metavar="CLIP.bvh", help="BVH clip")
    parser.add_argument("--cycle", type=int, default=None, metavar="K",
                        help="gait cycle to compare with (default: the file's own cycle when it comes from "
                             "this clip, else the steadiest cycle)")
    parser.add_argument("--frames-per-cycle", type=int, default=DEFAULT_FRAMES_PER_CYCLE, metavar="K",
                        help="frames the cycle is resampled to (default %d)" % DEFAULT_FRAMES_PER_CYCLE)
    parser.add_argument("--preset", default="auto", help="joint-name preset for the role mapping (default auto)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    add_clip_options(parser)
    parser.set_defaults(func=run)
    return parser


def provenance_cycle(doc, fit, clip_path):
    """Index of the cycle the parameter file was tuned on, when it comes from this clip; else None."""
    prov = doc.get("provenance") if isinstance(doc, dict) else None
    if not isinstance(prov, dict) or prov.get("clip") != os.path.basename(os.fspath(clip_path)):
        return None
    for i, c in enumerate(fit.cycles):
        if c["start_frame"] == prov.get("cycle_start_frame") and c["end_frame"] == prov.get("cycle_end_frame"):
            return i
    return None


def evaluate(args):
    """Objective and fit of the file's parameters and of the defaults; returns a JSON-able dict."""
    from ..native import _native

    check_frames_per_cycle(args.frames_per_cycle)
    if not os.path.exists(args.params):
        raise FileNotFoundError(2, "No such file or directory", args.params)
    _, fit = prepare_fit(args)
    probe = _native.make_cycle_objective(fit, _native.default_cycle(fit), frames_per_cycle=args.frames_per_cycle)
    x, doc = read_param_set(args.params, probe.parameter_names, probe.lower, probe.upper)
    cycle = args.cycle
    if cycle is None:
        cycle = provenance_cycle(doc, fit, args.clip)
    cycle = cycle_indices(fit, cycle, False, args.clip)[0]
    objective = _native.make_cycle_objective(fit, cycle, frames_per_cycle=args.frames_per_cycle)
    defaults = objective.state.copy()
    objective(defaults)
    before = objective.report()
    objective(x)
    after = objective.report()
    return {
        "params": args.params,
        "clip": args.clip,
        "cycle": objective.target_info,
        "fit": after,
        "defaults": {k: before[k] for k in ("objective", "mpjpe_m", "max_joint_error_m", "worst_joint", "peak_error_m")},
    }, objective, x, defaults


def run(args):
    out, _, _, _ = evaluate(args)
    if args.json:
        print_json(out)
        return 0
    info = out["cycle"]
    print("%s on %s, cycle %d (%s foot, frames %d..%d, resampled to %d frames)"
          % (args.params, args.clip, info["cycle"], info["foot"], info["start_frame"], info["end_frame"],
             info["frames_per_cycle"]))
    rows = []
    for label, r in (("parameters", out["fit"]), ("defaults", out["defaults"])):
        rows.append([label, r["objective"], 100 * r["mpjpe_m"], r["worst_joint"], 100 * r["max_joint_error_m"],
                     100 * r["peak_error_m"]])
    print(format_table(["set", "objective", "MPJPE cm", "worst joint", "its error cm", "peak cm"], rows))
    return 0
