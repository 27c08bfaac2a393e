"""``walktune library build|build-default|query|validate|plot``: the gait library.

    walktune library build P.json ... | DIR -o LIB.json [--merge-distance D]
    walktune library build-default --mocap DIR -o LIB.json [--budget N] [--seed S] [--threads T]
                           [--scheduler ADDRESS | --workers N]
                           [--max-cycles-per-clip K] [--max-mpjpe M] [--consistency reference|none] [--[no-]neighbour-pass]
                           [--log LOG.txt]
    walktune library validate LIB.json --mocap DIR [--by clip|subject] [--budget N] [--threads T]
                           [--score-subjects S,S] [--method barycentric|natural] [--json] [--quiet]
    walktune library validate LIB.json --by sample [--mocap DIR ...] [--no-motion] [--json]
    walktune library query LIB.json --step-length L --step-height H [--leg-length M | --relative]
                           [--method barycentric|natural] [--json] [-o P.json]
    walktune library plot LIB.json -o tri.png [--title T] [--leg-length M]

Lengths on the command line are metres; the library works in leg lengths, so a query is divided by
--leg-length (default: the median leg length of the library's samples) unless --relative says the
values are leg lengths already.
"""

import argparse
import math
import os
import sys

from .common import CliError, format_table, print_json

METHODS = ("barycentric", "natural")


def register(subparsers):
    parser = subparsers.add_parser(
        "library",
        prog="walktune library",
        help="build, query and plot a gait library of tuned samples",
        description="Build a gait library from tuned parameter sets, interpolate a parameter set for a "
                    "step length and height (Delaunay triangulation, CGAL), or plot the triangulation.",
    )
    sub = parser.add_subparsers(dest="library_command", metavar="ACTION")
    sub.required = True

    build = sub.add_parser("build", prog="walktune library build",
                           help="make a library file from parameter-set files or folders of them")
    build.add_argument("inputs", nargs="+", metavar="P.json|DIR",
                       help="walktune.params files, or folders whose walktune.params files are all used")
    build.add_argument("-o", "--output", required=True, metavar="LIB.json", help="library file to write")
    build.add_argument("--merge-distance", type=float, default=None, metavar="D",
                       help="merge samples closer than D normalised units (standard deviations of the "
                            "sites per axis; default 0.001)")
    build.add_argument("--json", action="store_true", help="print the summary as JSON")
    build.set_defaults(func=run_build)

    from ..library_build import default_build as db

    default = sub.add_parser("build-default", prog="walktune library build-default",
                             help="tune every usable gait cycle of a MoCap folder and build the library")
    default.add_argument("--mocap", required=True, metavar="DIR", help="folder of BVH walks")
    default.add_argument("-o", "--output", required=True, metavar="LIB.json", help="library file to write")
    default.add_argument("--budget", type=int, default=None, metavar="EVALS",
                         help="objective evaluations per cycle (default %d; the reference cycle gets %d times it)"
                              % (db.DEFAULT_BUDGET, db.REFERENCE_BUDGET_FACTOR))
    default.add_argument("--seed", type=int, default=1, help="random seed of every cycle (default 1)")
    default.add_argument("--threads", type=int, default=None, help="annealing threads (default: min(2, CPUs))")
    default.add_argument("--max-cycles-per-clip", type=int, default=None, metavar="K",
                         help="tune at most K usable cycles per clip, evenly spread over the take (default %d)"
                              % db.DEFAULT_MAX_CYCLES_PER_CLIP)
    default.add_argument("--max-mpjpe", type=float, default=None, metavar="M",
                         help="drop a tuned cycle whose MPJPE is above M metres (default %g)" % db.DEFAULT_MAX_MPJPE_M)
    default.add_argument("--consistency", choices=db.CONSISTENCY_MODES, default=db.DEFAULT_CONSISTENCY,
                         help="reference: warm-start every cycle from a shared tuned reference set; none: tune "
                              "each cycle from the defaults (default %s)" % db.DEFAULT_CONSISTENCY)
    default.add_argument("--neighbour-pass", action=argparse.BooleanOptionalAction,
                         default=db.DEFAULT_NEIGHBOUR_PASS,
                         help="then re-tune every sample warm from the blend of the other samples at its site "
                              "(default %s)" % ("on" if db.DEFAULT_NEIGHBOUR_PASS else "off"))
    where = default.add_mutually_exclusive_group()
    where.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help="tune on the Dask cluster of this scheduler, one task per cycle (e.g. tcp://HOST:8786)")
    where.add_argument("--workers", type=int, default=None, metavar="N",
                       help="tune on a local Dask cluster of N worker processes, one task per cycle")
    default.add_argument("--log", default=None, metavar="LOG.txt",
                         help="build log to write (default: beside -o, OUTPUT.log.txt)")
    default.add_argument("--compact", action="store_true", help="write the library without indentation")
    default.add_argument("--quiet", action="store_true", help="no line per tuned cycle")
    default.set_defaults(func=run_build_default)

    validate = sub.add_parser("validate", prog="walktune library validate",
                              help="leave whole clips or subjects out, rebuild, and score the left-out cycles",
                              description="--by clip / --by subject: for each clip (each CMU subject), rebuild "
                                          "the library of the other clips from scratch with the library's "
                                          "build-default settings, answer each left-out cycle at its measured "
                                          "step length and height, and compare the MPJPE on that cycle with the "
                                          "cycle's own tuned set, the fold library's mean set and its nearest "
                                          "sample. --by sample: each sample interpolated from the other samples "
                                          "of the library as it is (siblings of its take stay in: optimistic).")
    validate.add_argument("library", metavar="LIB.json")
    validate.add_argument("--by", choices=("clip", "subject", "sample"), default="clip",
                          help="what one fold leaves out (default clip; subject: every clip of one CMU "
                               "subject, from the file name cmu_SUBJECT_TAKE_...bvh)")
    validate.add_argument("--mocap", action="append", default=[], metavar="DIR",
                          help="the folder of BVH walks the library was built from (--by clip/subject: one, "
                               "required); --by sample: folders to find the samples' clips in by file name "
                               "(repeatable; clips are first looked up as given and beside the library file)")
    validate.add_argument("--budget", type=int, default=None, metavar="EVALS",
                          help="--by clip/subject: evaluations per cycle of every rebuild (default: the "
                               "library's own, from its samples)")
    validate.add_argument("--threads", type=int, default=None, help="annealing threads (default: min(2, CPUs))")
    validate.add_argument("--max-cycles-per-clip", type=int, default=None, metavar="K",
                          help="--by clip/subject: the build's per-clip cap (default %d, build-default's)"
                               % db.DEFAULT_MAX_CYCLES_PER_CLIP)
    validate.add_argument("--max-mpjpe", type=float, default=None, metavar="M",
                          help="--by clip/subject: the build's poor-fit limit, metres (default %g)"
                               % db.DEFAULT_MAX_MPJPE_M)
    validate.add_argument("--score-subjects", default=None, metavar="S,S",
                          help="--by clip/subject: score only the left-out cycles of these subjects (e.g. "
                               "02,05,07), so build settings can be chosen on the others")
    validate.add_argument("--quiet", action="store_true", help="--by clip/subject: no progress line per fold")
    validate.add_argument("--method", choices=METHODS, default="barycentric",
                          help="interpolation of the held-out sample (default barycentric)")
    validate.add_argument("--frames-per-cycle", type=int, default=60, metavar="K",
                          help="frames the MoCap cycle is resampled to for the MPJPE (default 60, the tuner's)")
    validate.add_argument("--no-motion", action="store_true", help="parameter errors only (no clips)")
    validate.add_argument("--json", action="store_true", help="print one JSON object")
    validate.set_defaults(func=run_validate)

    query = sub.add_parser("query", prog="walktune library query",
                           help="interpolate a parameter set at a step length and height")
    query.add_argument("library", metavar="LIB.json")
    query.add_argument("--step-length", type=float, required=True, metavar="L",
                       help="step length, metres (leg lengths with --relative)")
    query.add_argument("--step-height", type=float, required=True, metavar="H",
                       help="step height (swing-foot clearance), metres (leg lengths with --relative)")
    scale = query.add_mutually_exclusive_group()
    scale.add_argument("--leg-length", type=float, default=None, metavar="M",
                       help="leg length of the character, metres (default: median of the library's samples)")
    scale.add_argument("--relative", action="store_true",
                       help="--step-length and --step-height are in leg lengths")
    query.add_argument("--method", choices=METHODS, default="barycentric",
                       help="barycentric over the Delaunay triangle (the paper's, default) or natural "
                            "neighbour (Sibson)")
    query.add_argument("--json", action="store_true", help="print one JSON object")
    query.add_argument("-o", "--output", metavar="P.json", help="write the interpolated walktune.params file")
    query.set_defaults(func=run_query)

    plot = sub.add_parser("plot", prog="walktune library plot",
                          help="draw the triangulation with the samples coloured by clip")
    plot.add_argument("library", metavar="LIB.json")
    plot.add_argument("-o", "--output", required=True, metavar="tri.png", help="image to write (png, pdf, svg)")
    plot.add_argument("--title", default=None, help="figure title (default: names the library)")
    plot.add_argument("--leg-length", type=float, default=None, metavar="M",
                      help="leg length that turns leg lengths into metres (default: median of the samples)")
    plot.set_defaults(func=run_plot)
    return parser


def _library_file():
    from ..io import library_file

    return library_file


def _check_output_folder(path, option="-o"):
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise CliError("%s %s: folder %s does not exist" % (option, path, folder))


def _positive(value, option):
    if value is None:
        return None
    if not (math.isfinite(value) and value > 0.0):
        raise CliError("%s: %r must be a positive number" % (option, value))
    return value


def run_build(args):
    lf = _library_file()
    _check_output_folder(args.output)
    merge = lf.DEFAULT_MERGE_DISTANCE if args.merge_distance is None else args.merge_distance
    if not (math.isfinite(merge) and merge >= 0.0):
        raise CliError("--merge-distance: %r must be a number >= 0" % merge)
    files = lf.find_params_files(args.inputs)
    samples = []
    for i, path in enumerate(files):
        samples.append(lf.sample_from_params(lf.load_params(path), i, params_file=path))
    doc = lf.build_library(samples, merge_distance=merge, sources=files)
    lf.save_library(args.output, doc)
    library = lf.GaitLibrary(doc, args.output)
    index = library.index
    clips = sorted({s["provenance"]["clip"] for s in samples})
    summary = {
        "output": args.output,
        "samples": len(samples),
        "sites": int(index.site_count),
        "clips": clips,
        "shape": index.shape,
        "triangles": int(len(index.triangles())),
        "hull_sites": [int(index.site_ids[i]) for i in index.hull()],
        "normalization": doc["normalization"],
        "merges": doc["merges"],
    }
    if args.json:
        print_json(summary)
        return 0
    print("wrote %s: %d samples from %d clip(s), %d sites, %s, %d triangles"
          % (args.output, len(samples), len(clips), index.site_count, index.shape, summary["triangles"]))
    norm = doc["normalization"]
    print("normalisation (leg lengths): step length (x - %.4g) / %.4g, step height (y - %.4g) / %.4g"
          % (norm["center"][0], norm["scale"][0], norm["center"][1], norm["scale"][1]))
    for m in doc["merges"]:
        print("merged near-duplicate samples %s into site %d (spread %.2g normalised units)"
              % (", ".join(str(i) for i in m["merged_ids"]), m["kept_id"], m["spread"]))
    return 0


def run_build_default(args):
    from ..library_build import default_build as db

    budget = db.DEFAULT_BUDGET if args.budget is None else args.budget
    if budget <= 0:
        raise CliError("--budget: %d must be a positive number of evaluations" % budget)
    if args.seed < 0:
        raise CliError("--seed: %d must not be negative" % args.seed)
    from ..cluster.cycle_task import worker_threads
    from ..cluster.runner import check_runner_options, open_runner

    check_runner_options(args.scheduler, args.workers)
    if args.threads is not None:
        threads = args.threads
    elif args.workers:
        threads = max(1, worker_threads() // args.workers)  # The local workers share these cores.
    elif args.scheduler:
        threads = None  # Each remote worker uses its own cores.
    else:
        threads = max(1, min(2, os.cpu_count() or 1))
    if threads is not None and threads < 1:
        raise CliError("--threads: %d must be at least 1" % threads)
    cap = db.DEFAULT_MAX_CYCLES_PER_CLIP if args.max_cycles_per_clip is None else args.max_cycles_per_clip
    if cap < 1:
        raise CliError("--max-cycles-per-clip: %d must be at least 1" % cap)
    max_mpjpe = _positive(db.DEFAULT_MAX_MPJPE_M if args.max_mpjpe is None else args.max_mpjpe, "--max-mpjpe")
    _check_output_folder(args.output)
    log_path = args.log or os.path.splitext(args.output)[0] + ".log.txt"
    _check_output_folder(log_path, "--log")
    if not os.path.isdir(args.mocap):
        raise CliError("--mocap %s: not a folder" % args.mocap)
    try:
        with open_runner(args.scheduler, args.workers) as runner:
            outcome = db.build_default(args.mocap, budget=budget, seed=args.seed, threads=threads,
                                       consistency=args.consistency, max_cycles_per_clip=cap, max_mpjpe_m=max_mpjpe,
                                       neighbour_pass=args.neighbour_pass, runner=runner,
                                       say=None if args.quiet else lambda text: print(text, flush=True))
    except ValueError as exc:
        raise CliError(str(exc))
    lf = _library_file()
    from ..io.atomic import write_text_atomic

    lf.save_library(args.output, outcome["doc"], indent=None if args.compact else 2)
    command = "walktune library build-default --mocap %s -o %s --budget %d --seed %d --consistency %s%s " \
              "--max-cycles-per-clip %d --max-mpjpe %g" % (args.mocap, os.path.basename(args.output), budget,
                                                           args.seed, args.consistency,
                                                           " --neighbour-pass" if args.neighbour_pass else "",
                                                           cap, max_mpjpe)
    write_text_atomic(log_path, db.format_log(outcome, command))
    library = lf.load_library(args.output)
    s = outcome["stats"]
    print("wrote %s: %d samples from %d clip(s), %s; %d cycles: %d screened out, %d over the per-clip cap, "
          "%d tuned, %d poor fits; %.0f s" % (args.output, len(library.samples),
                                               len({x["provenance"]["clip"] for x in library.samples}),
                                               library.index.shape, s["cycles"], s["screened_out"], s["capped"],
                                               s["tuned"], s["poor_fit"], s["seconds"]))
    print("wrote %s" % log_path)
    return 0


def run_validate(args):
    lf = _library_file()
    from ..library_build import leave_one_out

    library = lf.load_library(args.library)
    for d in args.mocap:
        if not os.path.isdir(d):
            raise CliError("--mocap %s: not a folder" % d)
    if args.by != "sample":
        return _run_validate_folds(args, library)
    for option in ("budget", "threads", "score_subjects", "max_cycles_per_clip", "max_mpjpe"):
        if getattr(args, option) is not None:
            raise CliError("--%s: only with --by clip or --by subject" % option.replace("_", "-"))
    clips = None
    if not args.no_motion:
        clips = leave_one_out.make_clip_cache(args.mocap, os.path.dirname(os.path.abspath(args.library)),
                                              args.frames_per_cycle)
    report = leave_one_out.validate(library, args.method, clips)
    report["library"] = args.library
    if args.json:
        print_json(report)
        return 0
    summary = report["summary"]
    rows = []
    for r in report["samples"]:
        if "skipped" in r:
            rows.append([r["id"], r["clip"], "%d-%d" % tuple(r["cycle"]), "-", "-", "-", "-", "-", r["skipped"]])
            continue
        blend = " ".join("%d:%.2f" % (i, w) for i, w in zip(r["blend"]["sample_ids"], r["blend"]["weights"]))
        note = "outside hull (%.3f)" % r["blend"]["hull_distance_rel"] if r["outside_hull"] else ""
        if "motion" in r:
            note = (note + "; " if note else "") + "no motion error: " + r["motion"]
        rows.append([r["id"], r["clip"], "%d-%d" % tuple(r["cycle"]), blend,
                     "%.4f" % r["param_error_mean"], "%.3f %s" % (r["param_error_max"], r["param_error_worst"]),
                     "%.2f" % (100 * r["own_mpjpe_m"]) if "own_mpjpe_m" in r else "-",
                     "%.2f" % (100 * r["loo_mpjpe_m"]) if "loo_mpjpe_m" in r else "-", note])
    print("leave-one-out on %s (%s): each sample interpolated from the other %d"
          % (args.library, args.method, max(0, len(library.samples) - 1)))
    print(format_table(["sample", "clip", "frames", "blend (id:weight)", "param err", "worst param",
                        "own MPJPE cm", "LOO MPJPE cm", "note"], rows,
                       align=[">", "<", ">", "<", ">", "<", ">", ">", "<"]))

    def cm(v):
        return "-" if v is None else "%.2f cm" % (100 * v)

    print("median parameter error (mean over dependent parameters, fraction of range): %s"
          % ("-" if summary["median_param_error"] is None else "%.4f" % summary["median_param_error"]))
    print("samples outside the others' hull: %d of %d" % (summary["outside_hull"], summary["held_out"]))
    if clips is not None:
        print("motion error on %d of %d samples: median LOO MPJPE %s, median own MPJPE %s, ratio %s"
              % (summary["with_motion"], summary["held_out"], cm(summary["median_loo_mpjpe_m"]),
                 cm(summary["median_own_mpjpe_m"]),
                 "-" if summary["mpjpe_ratio"] is None else "%.3f" % summary["mpjpe_ratio"]))
        print("inside the hull only: median LOO MPJPE %s, median own MPJPE %s"
              % (cm(summary["inside_hull_median_loo_mpjpe_m"]), cm(summary["inside_hull_median_own_mpjpe_m"])))
        if summary["missing_clips"]:
            print("clips not found (pass --mocap DIR): %s" % ", ".join(summary["missing_clips"]))
    return 0


def _clamp_to_bounds(rel, leg):
    """The query site (leg lengths) inside the bounds of the step_length and step_height parameters,
    and a sentence per axis that had to move: a parameter file outside them is one eval refuses."""
    from ..io.params_file import parameter_table

    rows = {row["name"]: row for row in parameter_table()}
    out = list(rel)
    said = []
    for i, (name, option) in enumerate((("step_length", "--step-length"), ("step_height", "--step-height"))):
        row = rows[name]
        value = min(max(rel[i], row["lower"]), row["upper"])
        if value != rel[i]:
            said.append("%s %.4g m (%.4g leg lengths) is outside the %s parameter's bounds [%.4g, %.4g] leg "
                        "lengths; queried at %.4g leg lengths (%.4g m)"
                        % (option, rel[i] * leg, rel[i], name, row["lower"], row["upper"], value, value * leg))
            out[i] = value
    return tuple(out), said


def _run_validate_folds(args, library):
    from ..library_build import leave_one_out

    if len(args.mocap) != 1:
        raise CliError("--by %s: give the MoCap folder the library was built from, once (--mocap DIR)" % args.by)
    if args.no_motion:
        raise CliError("--no-motion: only with --by sample (a fold is scored by its motion)")
    if args.budget is not None and args.budget <= 0:
        raise CliError("--budget: %d must be a positive number of evaluations" % args.budget)
    threads = args.threads if args.threads is not None else max(1, min(2, os.cpu_count() or 1))
    if threads < 1:
        raise CliError("--threads: %d must be at least 1" % threads)
    if args.max_cycles_per_clip is not None and args.max_cycles_per_clip < 1:
        raise CliError("--max-cycles-per-clip: %d must be at least 1" % args.max_cycles_per_clip)
    _positive(args.max_mpjpe, "--max-mpjpe")
    score = None
    if args.score_subjects is not None:
        score = [s.strip() for s in args.score_subjects.split(",") if s.strip()]
        if not score or not all(s.isdigit() for s in score):
            raise CliError("--score-subjects %s: expected CMU subject numbers separated by commas (e.g. 02,05)"
                           % args.score_subjects)
    say = None if (args.quiet or args.json) else (lambda text: print(text, flush=True))
    try:
        report = leave_one_out.validate_folds(library, args.mocap[0], by=args.by, method=args.method,
                                              budget=args.budget, threads=threads,
                                              max_cycles_per_clip=args.max_cycles_per_clip, max_mpjpe_m=args.max_mpjpe,
                                              frames_per_cycle=args.frames_per_cycle, score=score, say=say)
    except ValueError as exc:
        raise CliError(str(exc))
    report["library"] = args.library
    if args.json:
        print_json(report)
        return 0
    print_fold_report(report)
    return 0


def print_fold_report(report):
    """The text of `library validate --by clip|subject`: per fold, per cycle, then the medians."""
    st = report["settings"]
    s = report["summary"]
    full = report["full"]
    rep = full["reproduces_library"]
    print()
    print("leave-one-%s-out on %s (%s): %d folds, each rebuilt from scratch (budget %d, seed %d, consistency %s)"
          % (report["by"], report["library"], report["method"], s["folds"], st["budget"], st["seed"],
             st["consistency"]))
    print("full rebuild: %d samples, reference %s; %s the library's cycles, largest parameter difference %.3g"
          % (full["samples"], full["reference"], "same as" if rep["same_cycles"] else
             "NOT the same as (%d only in the library, %d only in the rebuild)" % (rep["library_only"],
                                                                                   rep["rebuild_only"]),
             rep["max_parameter_difference"]))
    if report["score_subjects"]:
        print("scored: the left-out cycles of subjects %s only" % ", ".join(report["score_subjects"]))

    def r2(v):
        return "-" if v is None else "%.2f" % v

    rows = []
    for f in report["folds"]:
        if "skipped" in f:
            rows.append([f["fold"], f["left_out"], "-", "-", "-", "-", "-", "-", "skipped: " + f["skipped"]])
            continue
        rows.append([f["fold"], f["left_out"], f["samples"], f["reference"], f["cycles"],
                     r2(f["median_library_ratio"]), r2(f["median_mean_ratio"]), r2(f["median_nearest_ratio"]),
                     "%d tuned, %d cached, %.0f s" % (f["tuned"], f["reused"], f["seconds"])])
    print(format_table(["fold", "left out", "samples", "reference", "cycles", "library", "mean set", "nearest",
                        "work"], rows, align=[">", "<", ">", "<", ">", ">", ">", ">", "<"]))
    print()
    rows = []
    for c in report["cycles"]:
        rows.append([c["clip"], "%d-%d" % tuple(c["cycle"]), "%.3f %.3f" % tuple(c["measured_site_m"]),
                     "%.3f %.3f" % tuple(c["tuned_site_m"]), "%.2f" % (100 * c["own_mpjpe_m"]),
                     "%.2f" % (100 * c["library_mpjpe_m"]), "%.2f" % (100 * c["mean_mpjpe_m"]),
                     "%.2f" % (100 * c["nearest_mpjpe_m"]),
                     ", ".join(c["flags"]) if c["flags"] else ""])
    print(format_table(["clip", "frames", "measured L H m", "tuned L H m", "own cm", "library cm", "mean set cm",
                        "nearest cm", "flags"], rows,
                       align=["<", ">", ">", ">", ">", ">", ">", ">", "<"]))
    print()

    def cm(v):
        return "-" if v is None else "%.2f cm" % (100 * v)

    print("%d left-out cycles (%d outside their fold's hull); queried at the measured site (median |measured - "
          "tuned| step length %s)" % (s["cycles"], s["outside_hull"], cm(s["median_abs_site_difference_m"])))
    print("median MPJPE: own sets %s, library %s, mean set %s, nearest sample %s"
          % (cm(s["median_own_mpjpe_m"]), cm(s["median_library_mpjpe_m"]), cm(s["median_mean_mpjpe_m"]),
             cm(s["median_nearest_mpjpe_m"])))
    print("median ratio to the own set's MPJPE: library %s, mean set %s, nearest sample %s"
          % (r2(s["median_library_ratio"]), r2(s["median_mean_ratio"]), r2(s["median_nearest_ratio"])))
    print("anneals run %d, reused from the cache %d; %.0f s" % (s["tuned"], s["reused"], s["seconds"]))


def run_query(args):
    lf = _library_file()
    library = lf.load_library(args.library)
    for option, value in (("--step-length", args.step_length), ("--step-height", args.step_height)):
        if not (math.isfinite(value) and value >= 0.0):
            raise CliError("%s: %r must be a number >= 0" % (option, value))
    leg = _positive(args.leg_length, "--leg-length") or library.median_leg_length_m()
    if args.relative:
        rel = (args.step_length, args.step_height)
        metres = (args.step_length * leg, args.step_height * leg)
    else:
        rel = (args.step_length / leg, args.step_height / leg)
        metres = (args.step_length, args.step_height)
    if args.output:
        _check_output_folder(args.output)
    requested = {"step_length_m": metres[0], "step_height_m": metres[1]}
    rel, clamped = _clamp_to_bounds(rel, leg)
    if clamped:
        metres = (rel[0] * leg, rel[1] * leg)
        for text in clamped:
            print("walktune library: warning: %s" % text, file=sys.stderr)
    answer = library.query(rel[0], rel[1], args.method)
    blend = [{"sample_id": int(i), "weight": float(w),
              "clip": library.sample_by_id(int(i))["provenance"]["clip"],
              "cycle": [library.sample_by_id(int(i))["provenance"]["cycle_start_frame"],
                        library.sample_by_id(int(i))["provenance"]["cycle_end_frame"]]}
             for i, w in zip(answer["sample_ids"], answer["weights"])]
    report = {
        "library": args.library,
        "method": args.method,
        "query": {"step_length_m": metres[0], "step_height_m": metres[1], "leg_length_m": leg,
                  "step_length_rel": rel[0], "step_height_rel": rel[1]},
        "requested": requested,
        "clamped": clamped,
        "samples": blend,
        "outside_hull": bool(answer["outside_hull"]),
        "hull_distance_rel": float(answer["hull_distance"]),
        "hull_distance_m": float(answer["hull_distance"]) * leg,
        "answered_at_rel": [float(c) for c in answer["answered_at"]],
        "flags": list(answer["flags"]),
        "parameters": answer["parameters"],
    }
    if args.output:
        lf.write_interpolated_params(args.output, lf.interpolated_params(library, answer, metres[0], metres[1]))
        report["output"] = args.output
    if args.json:
        print_json(report)
        return 0
    print("query: step length %.4g m, step height %.4g m (leg length %.4g m: %.4g, %.4g leg lengths), %s%s"
          % (metres[0], metres[1], leg, rel[0], rel[1], args.method,
             " (clamped to the parameters' bounds)" if clamped else ""))
    print(format_table(["sample", "weight", "clip", "cycle frames"],
                       [[b["sample_id"], "%.6f" % b["weight"], b["clip"], "%d-%d" % tuple(b["cycle"])]
                        for b in blend]))
    if answer["outside_hull"]:
        print("outside the convex hull: answered at the nearest hull point (%.4g, %.4g leg lengths), "
              "%.4g m (%.4g leg lengths) away" % (answer["answered_at"][0], answer["answered_at"][1],
                                                  report["hull_distance_m"], report["hull_distance_rel"]))
    else:
        print("inside the convex hull")
    other = [f for f in answer["flags"] if f != "outside_hull"]
    if other:
        print("flags: " + ", ".join(other))
    print(format_table(["parameter", "value"], [[n, "%.6g" % v] for n, v in answer["parameters"].items()]))
    if args.output:
        print("wrote %s" % args.output)
    return 0


def triangulation_figure(library, leg_length_m, title):
    """The figure of `library plot`: triangulation edges, samples by clip, hull; returns the figure."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    index = library.index
    sites = np.asarray(index.sites) * leg_length_m
    fig, ax = plt.subplots(figsize=(8.0, 5.5), dpi=150)
    edges = np.asarray(index.edges())
    if len(edges):
        segs = sites[edges]  # (E, 2, 2)
        xs = np.column_stack([segs[:, 0, 0], segs[:, 1, 0], np.full(len(segs), np.nan)]).ravel()
        ys = np.column_stack([segs[:, 0, 1], segs[:, 1, 1], np.full(len(segs), np.nan)]).ravel()
        ax.plot(xs, ys, color="0.6", linewidth=0.7, zorder=1, label="Delaunay edges")
    hull = list(index.hull())
    if len(hull) > 2:
        h = sites[hull + hull[:1]]
        ax.plot(h[:, 0], h[:, 1], color="0.25", linewidth=1.2, zorder=2, label="convex hull")
    clips = sorted({s["provenance"]["clip"] for s in library.samples})
    cmap = plt.get_cmap("tab20" if len(clips) > 10 else "tab10")
    markers = "osD^v<>ph*"
    for k, clip in enumerate(clips):
        pts = np.array([[s["coordinates"]["step_length_rel"], s["coordinates"]["step_height_rel"]]
                        for s in library.samples if s["provenance"]["clip"] == clip]) * leg_length_m
        ax.scatter(pts[:, 0], pts[:, 1], s=26, color=cmap(k % cmap.N), marker=markers[k % len(markers)],
                   edgecolors="black", linewidths=0.4, zorder=3, label=clip)
    ax.set_xlabel("step length (m, leg length %.3f m)" % leg_length_m)
    ax.set_ylabel("step height (m)")
    ax.set_title(title)
    ax.grid(True, linewidth=0.3, alpha=0.5)
    # Leg-length axes on top and right: the units the library interpolates in.
    top = ax.secondary_xaxis("top", functions=(lambda x: x / leg_length_m, lambda r: r * leg_length_m))
    top.set_xlabel("step length (leg lengths)")
    right = ax.secondary_yaxis("right", functions=(lambda y: y / leg_length_m, lambda r: r * leg_length_m))
    right.set_ylabel("step height (leg lengths)")
    # Right of the secondary axis and its label, so neither covers the other.
    ax.legend(fontsize=6, loc="center left", bbox_to_anchor=(1.3, 0.5), frameon=False,
              ncol=1 if len(clips) <= 24 else 2)
    fig.tight_layout()
    return fig


def run_plot(args):
    lf = _library_file()
    library = lf.load_library(args.library)
    _check_output_folder(args.output)
    ext = os.path.splitext(args.output)[1].lower()
    if ext not in (".png", ".pdf", ".svg"):
        raise CliError("-o %s: the image must end in .png, .pdf or .svg" % args.output)
    leg = _positive(args.leg_length, "--leg-length") or library.median_leg_length_m()
    index = library.index
    title = args.title or "Gait library %s: %d samples, %d triangles" % (
        os.path.basename(args.library), len(library.samples), len(index.triangles()))
    fig = triangulation_figure(library, leg, title)
    import io

    from ..io.atomic import write_bytes_atomic

    buffer = io.BytesIO()
    fig.savefig(buffer, format=ext[1:], bbox_inches="tight")
    write_bytes_atomic(args.output, buffer.getvalue())
    print("wrote %s (%d samples, %d edges, %s)" % (args.output, len(library.samples), len(index.edges()),
                                                    index.shape))
    return 0
