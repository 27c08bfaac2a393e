"""Build settings of the gait library compared by leaving whole clips or subjects out.

Run from the repository root:
    PYTHONPATH=addon /usr/bin/python3 bench/bench_library_loo.py [--by clip|subject] [--score-subjects S,S]
                       [--budget N] [--seed S] [--threads T] [--modes M ...] [--mocap DIR] [CLIP.bvh ...]

For each mode (build-default settings: none = every cycle tuned from the procedure's defaults;
reference = every cycle warm-started from one tuned reference set; each optionally followed by the
neighbour pass) the library of the given clips of the MoCap folder (default: every clip) is built, and
then validated as `library validate --by clip|subject` does: each fold's library rebuilt from scratch
without the left-out clip (subject), each left-out cycle answered at its measured site and scored
against its own tuned set. --score-subjects restricts the scored cycles to some subjects: settings are
chosen on one split of the subjects and the reported figure (`library validate --score-subjects`) uses
the other (docs/library.md, "Choosing the build settings"). One cache of tuned cycles serves every
mode and fold. Printed per mode: samples, time, median own MPJPE, median MPJPE and median ratio for
the library, its mean set and its nearest sample.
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


def main():
    from walktune.io import library_file as lf
    from walktune.library_build import default_build as db
    from walktune.library_build import leave_one_out as loo

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("clips", nargs="*", help="clip file names in the MoCap folder (default: all)")
    parser.add_argument("--mocap", default=MOCAP)
    parser.add_argument("--by", choices=loo.FOLD_MODES, default="subject")
    parser.add_argument("--score-subjects", default=None, metavar="S,S")
    parser.add_argument("--budget", type=int, default=db.DEFAULT_BUDGET)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--threads", type=int, default=max(1, min(2, os.cpu_count() or 1)))
    parser.add_argument("--modes", nargs="+", default=["none", "reference"], choices=list(MODES),
                        help="builds to compare (default: none reference)")
    args = parser.parse_args()
    if not os.path.isdir(args.mocap):
        print("bench_library_loo: %s not found; nothing to measure" % args.mocap)
        return 2
    score = [s.strip() for s in args.score_subjects.split(",")] if args.score_subjects else None
    tuner = db.Tuner()
    rows = []
    for mode in args.modes:
        began = time.time()
        consistency, neighbour_pass = MODES[mode]
        outcome = db.build_default(args.mocap, budget=args.budget, seed=args.seed, threads=args.threads,
                                   consistency=consistency, neighbour_pass=neighbour_pass,
                                   clip_names=args.clips or None, tuner=tuner)
        library = lf.validate_library(outcome["doc"], "<%s>" % mode)
        settings = {"budget": args.budget, "seed": args.seed, "consistency": consistency,
                    "neighbour_pass": neighbour_pass, "max_cycles_per_clip": db.DEFAULT_MAX_CYCLES_PER_CLIP,
                    "max_mpjpe_m": db.DEFAULT_MAX_MPJPE_M}
        report = loo.validate_folds(library, args.mocap, by=args.by, threads=args.threads, score=score,
                                    tuner=tuner, settings=settings,
                                    say=lambda text, mode=mode: print("%s: %s" % (mode, text), flush=True))
        rows.append((mode, len(library.samples), time.time() - began, report["summary"]))
    print()
    print("clips: %s; budget %d, seed %d; leave one %s out; scored subjects: %s"
          % (", ".join(args.clips) if args.clips else "all", args.budget, args.seed, args.by,
             ", ".join(score) if score else "all"))
    print("%-21s %7s %7s %7s %9s | %8s %8s %8s | %7s %7s %7s" % (
        "mode", "samples", "time s", "cycles", "own cm", "lib cm", "mean cm", "near cm", "lib", "mean", "near"))
    for mode, n, seconds, s in rows:
        print("%-21s %7d %7.0f %7d %9.2f | %8.2f %8.2f %8.2f | %7.2f %7.2f %7.2f" % (
            mode, n, seconds, s["cycles"], 100 * s["median_own_mpjpe_m"], 100 * s["median_library_mpjpe_m"],
            100 * s["median_mean_mpjpe_m"], 100 * s["median_nearest_mpjpe_m"], s["median_library_ratio"],
            s["median_mean_ratio"], s["median_nearest_ratio"]))
    print("(MPJPE medians over the scored left-out cycles; ratios: median over those cycles of the set's MPJPE "
          "over the cycle's own set's)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
