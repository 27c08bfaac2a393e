"""Leave-one-out of gait libraries built with and without consistent samples (build-default).

Run from the repository root:
    PYTHONPATH=addon /usr/bin/python3 bench/bench_library_loo.py [--budget N] [--seed S] [--threads T]
                                                                [--all] [--modes M ...] [CLIP.bvh ...]

Builds the library of the given clips of ../shared/mocap (default: six plain walks of three subjects;
--all: every clip) with `library build-default`'s code once per mode: none (every cycle tuned from
the procedure's defaults), reference (every cycle warm-started from one tuned reference set at a
lower temperature), and each of them followed by the neighbour pass (every sample re-tuned warm from
the blend of the others at its site). All use the same screening, budget, seed and poor-fit rule.
Each library is then validated leave-one-out (barycentric): each sample interpolated from the others
and measured on its own MoCap cycle. Printed per mode: samples, build time, median own MPJPE, median
LOO MPJPE, their ratio (the acceptance figure, target <= 1.5) and the median parameter error.
"""

import argparse
import os
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "addon"))
MOCAP = os.path.join(ROOT, "..", "shared", "mocap")
# name -> (consistency, neighbour_pass) of build_default.
MODES = {"none": ("none", False), "reference": ("reference", False),
         "reference+neighbours": ("reference", True), "none+neighbours": ("none", True)}
DEFAULT_CLIPS = ["cmu_02_01_walk.bvh", "cmu_05_01_walk.bvh", "cmu_07_01_walk.bvh", "cmu_07_03_walk.bvh",
                 "cmu_07_12_brisk_walk.bvh", "cmu_08_05_walk_stride.bvh"]


def main():
    from walktune.io import library_file as lf
    from walktune.library_build import default_build as db
    from walktune.library_build import leave_one_out as loo

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("clips", nargs="*", help="clip file names in ../shared/mocap")
    parser.add_argument("--all", action="store_true", help="every clip of ../shared/mocap")
    parser.add_argument("--budget", type=int, default=db.DEFAULT_BUDGET)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--threads", type=int, default=max(1, min(2, os.cpu_count() or 1)))
    parser.add_argument("--modes", nargs="+", default=list(MODES), choices=list(MODES),
                        help="builds to compare (default: all)")
    args = parser.parse_args()
    if not os.path.isdir(MOCAP):
        print("bench_library_loo: ../shared/mocap not found beside the checkout; nothing to measure")
        return 0
    names = None if args.all else (args.clips or DEFAULT_CLIPS)
    rows = []
    for mode in args.modes:
        began = time.time()
        consistency, neighbour_pass = MODES[mode]
        outcome = db.build_default(MOCAP, budget=args.budget, seed=args.seed, threads=args.threads,
                                   consistency=consistency, neighbour_pass=neighbour_pass, clip_names=names)
        seconds = time.time() - began
        library = lf.validate_library(outcome["doc"], "<%s>" % mode)
        summary = loo.validate(library, "barycentric", loo.make_clip_cache([MOCAP], None))["summary"]
        rows.append((mode, len(library.samples), seconds, summary))
        print("%-21s built %d samples in %.0f s" % (mode, len(library.samples), seconds), flush=True)
    print()
    print("clips: %s; budget %d, seed %d" % ("all" if names is None else ", ".join(names), args.budget, args.seed))
    print("%-21s %7s %8s %14s %14s %7s %11s %9s" % ("mode", "samples", "build s", "own MPJPE cm", "LOO MPJPE cm",
                                                 "ratio", "param err", "outside"))
    for mode, n, seconds, s in rows:
        print("%-21s %7d %8.0f %14.2f %14.2f %7.3f %11.4f %9d" % (
            mode, n, seconds, 100 * s["median_own_mpjpe_m"], 100 * s["median_loo_mpjpe_m"], s["mpjpe_ratio"],
            s["median_param_error"], s["outside_hull"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
