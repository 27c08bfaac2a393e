"""``walktune tune CLIP.bvh -o OUT.json``: fit the walk procedure's 194 parameters to a MoCap cycle.

The objective is eq. 1 of the paper (the weighted sum over frames and joints of the distance between
the procedure's joints and the clip's, on one gait cycle cut heel strike to heel strike, resampled to
the procedure's frame count and expressed in the walking frame); the optimiser is the native
simulated annealer. The result is a ``walktune.params`` file. With --all-cycles every gait cycle of the
clip is tuned and written to its own file (OUT_cycleK.json).

Many clips (files or folders of BVH files) tune into an output folder instead: ``tune CLIPS_OR_DIRS...
-o OUTDIR [--all-cycles]`` writes OUTDIR/<clip>_cycleK.json per cycle, and a re-run keeps the files a
previous run finished (cluster/tune_plan.py says when a file counts as finished).

--workers N runs one task per cycle on a local Dask cluster of N processes, --scheduler ADDRESS on an
existing Dask cluster (cluster/runner.py); results are those of the serial run, written here, on the
client, one atomic file per cycle as it arrives.

Same seed and chain count (and no --time-limit) give the same parameters bit for bit, whatever the
thread count or worker; only fit.seconds and fit.threads differ between runs. Ctrl-C stops the
annealer: with -o OUT.json it writes the best parameters found so far and says so; into a folder it
keeps the cycles that finished and writes nothing for the interrupted ones, so a re-run tunes just
those (exit code 130 either way).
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
                    "cycle with --all-cycles) and write a walktune.params file; or tune many clips into an "
                    "output folder, resumably, in this process or on a Dask cluster (--workers, --scheduler).",
    )
    parser.add_argument("clips", nargs="+", metavar="CLIP.bvh|DIR",
                        help="BVH clip of a walk; several clips or folders of them tune into an output folder")
    parser.add_argument("-o", "--output", required=True, metavar="OUT.json|OUTDIR",
                        help="parameter-set file to write (with --all-cycles: OUT_cycleK.json per cycle); a "
                             "name not ending in .json is a folder receiving CLIP_cycleK.json per cycle, "
                             "keeping those a previous run finished")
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
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help="run one task per cycle on the Dask cluster of this scheduler (e.g. tcp://HOST:8786)")
    where.add_argument("--workers", type=int, default=None, metavar="N",
                       help="run one task per cycle on a local Dask cluster of N worker processes")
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

def _is_folder_output(output):
    return not output.lower().endswith(".json")


def _prepare_output(args):
    """The output folder (created when its parent exists) or the output file's folder, checked."""
    if _is_folder_output(args.output):
        folder = os.path.abspath(args.output)
        if os.path.exists(folder) and not os.path.isdir(folder):
            raise CliError("-o %s: not a folder (a parameter-set file name ends in .json)" % args.output)
        if not os.path.isdir(os.path.dirname(folder)):
            raise CliError("-o %s: folder %s does not exist" % (args.output, os.path.dirname(folder)))
        os.makedirs(folder, exist_ok=True)
        return folder
    if len(args.clips) != 1 or os.path.isdir(args.clips[0]):
        raise CliError("-o %s: one parameter-set file holds one clip's tune; with several clips or a folder "
                       "give an output folder (a name not ending in .json)" % args.output)
    out_dir = os.path.dirname(os.path.abspath(args.output))
    if not os.path.isdir(out_dir):
        raise CliError("-o: folder %s does not exist" % out_dir)
    return None


def _default_threads(args):
    """Tuner threads per cycle: --threads; on a local cluster the cores shared by its workers; on a
    remote one each worker's own choice (None); serially min(4, CPUs)."""
    from ..cluster.cycle_task import worker_threads

    if args.threads:
        return args.threads
    if args.workers:
        return max(1, worker_threads() // args.workers)
    if args.scheduler:
        return None
    return max(1, min(4, os.cpu_count() or 1))


def _plan(args, folder, threads):
    """The jobs to run and the cycles a previous run finished (folder output only)."""
    from ..cluster.cycle_task import ClipText, make_task, prepared_fit
    from ..cluster.runner import Job
    from ..cluster.tune_plan import check_existing, find_clips, output_name

    clip_options = {"unit_scale": args.unit_scale, "axis_forward": args.axis_forward, "axis_up": args.axis_up}
    # The chain count is fixed here, as a serial run would choose it, so that no worker's thread count
    # changes the result.
    chains = args.chains or max(4, args.threads or max(1, min(4, os.cpu_count() or 1)))
    paths = find_clips(args.clips) if folder else [args.clips[0]]
    start = None
    jobs, kept = [], []
    for path in paths:
        if os.path.isdir(path):
            raise IsADirectoryError(21, "Is a directory (expected a BVH file)", path)
        clip = ClipText.from_file(path)
        fit = prepared_fit(clip, clip_options, args.preset)
        for cycle in cycle_indices(fit, args.cycle, args.all_cycles, path):
            if start is None and args.init:
                from ..native import _native

                objective = _native.make_cycle_objective(fit, cycle, frames_per_cycle=args.frames_per_cycle)
                start, _ = read_param_set(args.init, objective.parameter_names, objective.lower, objective.upper)
            task = make_task(cycle, args.seed, chains, args.budget, args.frames_per_cycle, clip_options,
                             args.preset, threads, start=start, time_limit_seconds=args.time_limit)
            frames = fit.cycles[cycle]
            if folder:
                out = os.path.join(folder, output_name(clip.name, cycle))
                done, why = check_existing(out, clip.name, int(frames["start_frame"]), int(frames["end_frame"]),
                                           args.seed, None if args.time_limit else args.budget)
                if done:
                    kept.append({"clip": path, "cycle": cycle, "output": out})
                    continue
            else:
                out = output_path(args.output, cycle, args.all_cycles)
                why = ""
            label = "%s cycle %d" % (clip.name, cycle) if folder else "cycle %d" % cycle
            jobs.append(Job(clip, task, label, {"clip": path, "cycle": cycle, "output": out, "redo": why}))
    return jobs, kept


def run(args):
    import sys
    import time

    from ..cluster.runner import check_runner_options, open_runner

    check_options(args)
    check_runner_options(args.scheduler, args.workers)
    folder = _prepare_output(args)
    threads = _default_threads(args)
    jobs, kept = _plan(args, folder, threads)
    for k in kept:
        if not args.json:
            print("%s cycle %d: kept %s (finished by an earlier run)" % (os.path.basename(k["clip"]), k["cycle"],
                                                                         k["output"]))
    summaries = []
    state = {"bar": None, "interrupted": []}
    # One cycle run here keeps its per-evaluation bar; otherwise the bar counts finished cycles.
    per_evaluation = args.scheduler is None and args.workers is None and len(jobs) == 1 and folder is None
    began = time.monotonic()

    def on_progress(job, p):
        bar = state["bar"]
        if bar is None:
            return
        text = "f %.3f  MPJPE %.1f cm  T %.2g" % (p["best_f"], 100 * p["best_mpjpe_m"], p["temperature"])
        if per_evaluation:
            bar.update(p["evaluations"], text)
        else:
            bar.update(len(summaries), "%s: %d/%d evaluations, %s" % (job.label, p["evaluations"], p["budget"], text))

    def on_result(job, result):
        info = job.extra
        doc = result["doc"]
        interrupted = result["interrupted"]
        if interrupted and folder is not None:
            state["interrupted"].append(job)
            return  # Not finished: a re-run tunes it again, so nothing is written for it.
        _params_io_write(info["output"], doc)
        summary = {
            "clip": info["clip"],
            "cycle": info["cycle"],
            "output": info["output"],
            "objective_before": result["objective_before"],
            "objective": doc["fit"]["objective"],
            "mpjpe_m": doc["fit"]["mpjpe_m"],
            "max_joint_error_m": doc["fit"]["max_joint_error_m"],
            "evaluations": doc["fit"]["evaluations"],
            "seconds": doc["fit"]["seconds"],
            "stop": result["stop"],
        }
        summaries.append(summary)
        if state["bar"] is not None and not per_evaluation:
            state["bar"].update(len(summaries), "%s done" % job.label)
        if not args.json:
            note = {"budget": "", "time_limit": " (stopped by --time-limit)",
                    "cancelled": " (interrupted: best so far)"}[result["stop"]]
            redo = " (redone: %s)" % info["redo"] if info["redo"] else ""
            print("%s: f %.3f -> %.3f, MPJPE %.2f cm, worst joint %.2f cm, %d evaluations in %.2f s%s -> %s%s"
                  % (job.label, summary["objective_before"], summary["objective"], 100 * summary["mpjpe_m"],
                     100 * summary["max_joint_error_m"], summary["evaluations"], summary["seconds"], note,
                     info["output"], redo), flush=True)
        if interrupted:
            print("walktune tune: interrupted; wrote the best parameters found so far to %s" % info["output"],
                  file=sys.stderr)
            state["interrupted"].append(job)

    interrupted = False
    with open_runner(args.scheduler, args.workers) as runner:
        if jobs and not args.quiet:
            if per_evaluation:
                label = "tune cycle %d" % jobs[0].extra["cycle"] if args.all_cycles else "tune"
                state["bar"] = ProgressBar(total=args.budget, label=label)
            else:
                state["bar"] = ProgressBar(total=len(jobs), label="tune: cycles")
        try:
            interrupted = runner.run(jobs, on_result, on_progress)
        finally:
            if state["bar"] is not None:
                state["bar"].close()
    if interrupted and folder is not None:
        print("walktune tune: interrupted; %d of %d cycles finished and written, %d left: run the command "
              "again to tune them" % (len(summaries), len(jobs), len(jobs) - len(summaries)), file=sys.stderr)
    if args.json:
        out = {"seed": args.seed, "threads": threads, "cycles": summaries,
               "runner": runner.description, "interrupted": interrupted}
        if folder is None:
            out["clip"] = args.clips[0]
        else:
            out["clips"] = args.clips
            out["output_dir"] = folder
            out["kept"] = kept
        print_json(out)
    elif folder is not None:
        print("tuned %d cycle(s), kept %d finished before, in %.1f s on %s -> %s"
              % (len(summaries), len(kept), time.monotonic() - began, runner.description, folder))
    return 130 if interrupted else 0
