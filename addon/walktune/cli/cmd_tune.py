"""``walktune tune CLIP.bvh -o OUT.json``: fit the walk procedure's 194 parameters to a MoCap cycle.

The objective is eq. 1 of the paper (the weighted sum over frames and joints of the distance between
the procedure's joints and the clip's, on one gait cycle cut heel strike to heel strike, resampled to
the procedure's frame count and expressed in the walking frame); the optimiser is the native
simulated annealer. The result is a ``walktune.params`` file. With --all-cycles every gait cycle of the
clip is tuned and written to its own file (OUT_cycleK.json).

Same seed and chain count (and no --time-limit) give the same parameters bit for bit, whatever the
thread count; only fit.seconds differs between runs. Ctrl-C stops the annealer, writes the best
parameters found so far and says so (exit code 130).
"""

import math
import os

from .common import CliError, ProgressBar, add_clip_options, load_clip, print_json

# The default evaluation budget: on two cores it tunes a cycle in a few seconds (see bench/bench_tuner.py
# and the per-clip table in the tuner's report), well inside the 10 s target.
DEFAULT_BUDGET = 96000
DEFAULT_FRAMES_PER_CYCLE = 60


def register(subparsers):
    parser = subparsers.add_parser(
        "tune",
        prog="walktune tune",
        help="tune the walk's 194 parameters to a MoCap gait cycle (simulated annealing)",
        description="Tune the procedural walk's parameters to one gait cycle of a BVH clip (or every "
                    "cycle with --all-cycles) and write a walktune.params file.",
    )
    parser.add_argument("clip", metavar="CLIP.bvh", help="BVH clip of a walk")
    parser.add_argument("-o", "--output", required=True, metavar="OUT.json",
                        help="parameter-set file to write (with --all-cycles: OUT_cycleK.json per cycle)")
    parser.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    parser.add_argument("--threads", type=int, default=None,
                        help="threads running the annealing chains (default: min(4, CPU count)); the "
                             "result does not depend on it")
    parser.add_argument("--chains", type=int, default=0,
                        help="independent annealing chains (default 0 = max(threads, 4))")
    parser.add_argument("--budget", type=int, default=DEFAULT_BUDGET, metavar="EVALS",
                        help="objective evaluations per cycle (default %d)" % DEFAULT_BUDGET)
    parser.add_argument("--time-limit", type=float, default=0.0, metavar="SECONDS",
                        help="stop a cycle after this much wall time, keeping the best so far (default: "
                             "none; a run stopped by the clock is not reproducible)")
    which = parser.add_mutually_exclusive_group()
    which.add_argument("--cycle", type=int, default=None, metavar="K",
                       help="gait cycle to tune (0-based; default: the steadiest cycle of the clip, whose last pose repeats its first most closely)")
    which.add_argument("--all-cycles", action="store_true", help="tune every gait cycle, one file each")
    parser.add_argument("--init", default=None, metavar="P.json",
                        help="start from this parameter set instead of the defaults")
    parser.add_argument("--frames-per-cycle", type=int, default=DEFAULT_FRAMES_PER_CYCLE, metavar="K",
                        help="frames the cycle is resampled to (default %d)" % DEFAULT_FRAMES_PER_CYCLE)
    parser.add_argument("--preset", default="auto", help="joint-name preset for the role mapping (default auto)")
    parser.add_argument("--json", action="store_true", help="print a JSON summary on stdout")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    add_clip_options(parser)
    parser.set_defaults(func=run)
    return parser


# ---------------------------------------------------------------------------------------------------
# Shared by tune, eval and plot-fit.

def check_options(args):
    if args.budget is not None and args.budget <= 0:
        raise CliError("--budget: %d must be a positive number of evaluations" % args.budget)
    if args.threads is not None and args.threads < 1:
        raise CliError("--threads: %d must be at least 1" % args.threads)
    if args.chains < 0:
        raise CliError("--chains: %d must be 0 (automatic) or positive" % args.chains)
    if not (math.isfinite(args.time_limit) and args.time_limit >= 0):
        raise CliError("--time-limit: %r must be 0 (none) or a positive number of seconds" % args.time_limit)
    if args.seed < 0:
        raise CliError("--seed: %d must not be negative" % args.seed)
    check_frames_per_cycle(args.frames_per_cycle)


def check_frames_per_cycle(k):
    if k < 8 or k % 2:
        raise CliError("--frames-per-cycle: %d must be even and at least 8" % k)


def prepare_fit(args):
    """Loads the clip and prepares it for fitting (roles, FK, gait analysis)."""
    from ..native import _native

    clip = load_clip(args.clip, args.unit_scale, args.axis_forward, args.axis_up)
    fit = _native.prepare_clip_fit(clip, args.preset)
    return clip, fit


def cycle_indices(fit, cycle, all_cycles, clip_path):
    from ..native import _native

    count = len(fit.cycles)
    if all_cycles:
        return list(range(count))
    if cycle is None:
        return [_native.default_cycle(fit)]
    if not 0 <= cycle < count:
        raise CliError("--cycle: %s has %d gait cycles (0..%d), there is no cycle %d"
                       % (clip_path, count, count - 1, cycle))
    return [cycle]


def read_param_set(path, names, lower, upper):
    """Parameter vector of a walktune.params file, in `names` order; errors name the file and field."""
    import numpy as np

    doc = _params_io_read(path)
    params = doc.get("parameters") if isinstance(doc, dict) else None
    if not isinstance(params, dict):
        raise CliError("%s: field 'parameters' is missing or not an object" % path)
    missing = [n for n in names if n not in params]
    if missing:
        raise CliError("%s: field 'parameters' lacks %d parameter(s), e.g. %s"
                       % (path, len(missing), ", ".join(missing[:3])))
    unknown = sorted(set(params) - set(names))
    if unknown:
        raise CliError("%s: field 'parameters' has unknown parameter(s) %s" % (path, ", ".join(unknown[:3])))
    x = np.empty(len(names))
    for i, name in enumerate(names):
        v = params[name]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise CliError("%s: field 'parameters.%s' must be a finite number (got %r)" % (path, name, v))
        if not lower[i] <= v <= upper[i]:
            raise CliError("%s: field 'parameters.%s' = %r is outside its bounds [%g, %g]"
                           % (path, name, v, lower[i], upper[i]))
        x[i] = float(v)
    return x, doc


def _params_io_read(path):
    from ..io import params_file

    return params_file.read_params(path)


def _params_io_write(path, doc):
    from ..io import params_file

    return params_file.write_params(path, doc)


def param_set_document(objective, x, result, seed, threads, clip_path):
    """The walktune.params document of a tuned (or evaluated) parameter vector."""
    objective(x)
    report = objective.report()
    info = objective.target_info
    from ..io import params_file

    # The coordinates are the cycle's step length and height as the gait analysis measured them (a
    # cycle without a measured step height keeps the tuned one); the tuned values are in the parameters.
    measured = {"step_length_m": float(info["step_length_m"]), "step_height_m": float(info["step_height_m"])}
    if not all(v > 0 for v in measured.values()):
        measured = None
    return params_file.make_params_document(
        x, objective.leg_length_m,
        fit={
            "objective": report["objective"],
            "mpjpe_m": report["mpjpe_m"],
            "max_joint_error_m": report["max_joint_error_m"],
            "evaluations": int(result["evaluations"]),
            "seconds": float(result["seconds"]),
            "seed": int(seed),
            "threads": int(threads),
        },
        provenance={
            "clip": os.path.basename(os.fspath(clip_path)),
            "cycle_start_frame": int(info["start_frame"]),
            "cycle_end_frame": int(info["end_frame"]),
            "leg_length_m": objective.leg_length_m,
        }, coordinates=measured)


def output_path(output, cycle, all_cycles):
    if not all_cycles:
        return output
    root, ext = os.path.splitext(output)
    return "%s_cycle%d%s" % (root, cycle, ext or ".json")


# ---------------------------------------------------------------------------------------------------

def run(args):
    from ..native import _native

    check_options(args)
    threads = args.threads or max(1, min(4, os.cpu_count() or 1))
    clip, fit = prepare_fit(args)
    cycles = cycle_indices(fit, args.cycle, args.all_cycles, args.clip)
    out_dir = os.path.dirname(os.path.abspath(args.output))
    if not os.path.isdir(out_dir):
        raise CliError("-o: folder %s does not exist" % out_dir)

    start = None
    summaries = []
    status = 0
    for cycle in cycles:
        objective = _native.make_cycle_objective(fit, cycle, frames_per_cycle=args.frames_per_cycle)
        if start is None:
            if args.init:
                start, _ = read_param_set(args.init, objective.parameter_names, objective.lower, objective.upper)
            else:
                start = objective.state.copy()
        before = objective(start)
        label = "tune cycle %d" % cycle if len(cycles) > 1 or args.all_cycles else "tune"
        bar = ProgressBar(total=args.budget, label=label) if not args.quiet else None

        def progress(p, bar=bar):
            if bar is not None:
                bar.update(p["evaluations"], "f %.3f  MPJPE %.1f cm  T %.2g"
                           % (p["best_f"], 100 * p["best_mpjpe_m"], p["temperature"]))

        result = _native.anneal(objective, start, seed=args.seed, threads=threads, chains=args.chains,
                                max_evaluations=args.budget, time_limit_seconds=args.time_limit,
                                progress=progress)
        doc = param_set_document(objective, result["best_x"], result, args.seed, threads, args.clip)
        path = output_path(args.output, cycle, args.all_cycles)
        _params_io_write(path, doc)
        if bar is not None:
            bar.close()
        summary = {
            "cycle": cycle,
            "output": path,
            "objective_before": before,
            "objective": doc["fit"]["objective"],
            "mpjpe_m": doc["fit"]["mpjpe_m"],
            "max_joint_error_m": doc["fit"]["max_joint_error_m"],
            "evaluations": doc["fit"]["evaluations"],
            "seconds": doc["fit"]["seconds"],
            "stop": result["stop"],
        }
        summaries.append(summary)
        if not args.json:
            note = {"budget": "", "time_limit": " (stopped by --time-limit)",
                    "cancelled": " (interrupted: best so far)"}[result["stop"]]
            print("cycle %d: f %.3f -> %.3f, MPJPE %.2f cm, worst joint %.2f cm, %d evaluations in %.2f s%s -> %s"
                  % (cycle, before, summary["objective"], 100 * summary["mpjpe_m"],
                     100 * summary["max_joint_error_m"], summary["evaluations"], summary["seconds"], note, path))
        if result["interrupted"]:
            import sys

            print("walktune tune: interrupted; wrote the best parameters found so far to %s" % path,
                  file=sys.stderr)
            status = 130
            break
    if args.json:
        print_json({"clip": args.clip, "seed": args.seed, "threads": threads, "cycles": summaries})
    return status
