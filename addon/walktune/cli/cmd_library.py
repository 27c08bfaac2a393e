"""``walktune library build|query|plot``: the gait library from tuned parameter sets.

    walktune library build P.json ... | DIR -o LIB.json [--merge-distance D]
    walktune library query LIB.json --step-length L --step-height H [--leg-length M | --relative]
                           [--method barycentric|natural] [--json] [-o P.json]
    walktune library plot LIB.json -o tri.png [--title T] [--leg-length M]

Lengths on the command line are metres; the library works in leg lengths, so a query is divided by
--leg-length (default: the median leg length of the library's samples) unless --relative says the
values are leg lengths already.
"""

import math
import os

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
    print("query: step length %.4g m, step height %.4g m (leg length %.4g m: %.4g, %.4g leg lengths), %s"
          % (metres[0], metres[1], leg, rel[0], rel[1], args.method))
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
    fig, ax = plt.subplots(figsize=(7.0, 5.0), dpi=150)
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
    ax.legend(fontsize=6, loc="center left", bbox_to_anchor=(1.2, 0.5), frameon=False,
              ncol=1 if len(clips) <= 16 else 2)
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
