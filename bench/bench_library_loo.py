"""Build settings of the gait library compared by leaving whole clips or subjects out.

Run from the repository root:
    PYTHONPATH=addon /usr/bin/python3 bench/bench_library_loo.py [--by clip|subject] [--score-subjects S,S]
                       [--budget N] [--seed S] [--threads T] [--modes M ...] [--warm W ...] [--held H ...]
                       [--one-at-a-time] [--mocap DIR] [CLIP.bvh ...]

The candidates are every combination of
- a mode (--modes; none = every cycle tuned from the procedure's defaults; reference = every cycle
  warm-started from one tuned reference set; each optionally followed by the neighbour pass),
- warm-start options (--warm; "shipped" = default_build.WARM_OPTIONS, or NAME=VALUE,... of the
  annealer's options, e.g. initial_acceptance=0.3,initial_step=0.1; they act on the warm starts from
  the reference and on the neighbour pass, not on a cycle tuned from the defaults),
- held parameters (--held; "shipped" = default_build.HELD_PARAMETERS, "none" = every parameter tuned,
  or NAME,NAME held at their table defaults).
The defaults of --warm and --held are "shipped", so --modes alone compares modes as before. With
--one-at-a-time the candidates are the first value of each list together, then each other value of
one list with the first values of the others (a setting changed one at a time from the first
candidate), instead of every combination.

For each candidate the library of the given clips of the MoCap folder (default: every clip) is built,
and then validated as `library validate --by clip|subject` does: each fold's library rebuilt from
scratch without the left-out clip (subject), each left-out cycle answered at its measured site and
scored against its own tuned set. --score-subjects restricts the scored cycles to some subjects:
settings are chosen on one split of the subjects and the reported figure (`library validate
--score-subjects`) uses the other (docs/library.md, "Choosing the build settings"). One cache of tuned
cycles serves every candidate and fold. Printed per candidate: samples, time, median own MPJPE, median
MPJPE and median ratio for the library, its mean set and its nearest sample; then each candidate's
library MPJPE against the first candidate's, cycle by cycle on the cycles both scored (the choice is
made on the library's absolute error).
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


SHIPPED = "shipped"


def parse_warm(spec):
    """A --warm value: "shipped" or NAME=VALUE,...; (label, options) or ValueError naming the value."""
    from walktune.library_build import default_build as db

    if spec == SHIPPED:
        return SHIPPED, dict(db.WARM_OPTIONS)
    options = {}
    for item in spec.split(","):
        name, sep, value = item.partition("=")
        name, value = name.strip(), value.strip()
        if not sep or not name or not value:
            raise ValueError("--warm %s: expected %s or NAME=VALUE[,NAME=VALUE...], found %r" % (spec, SHIPPED, item))
        try:
            # The annealer reads some options as integers (e.g. stall_evaluations).
            options[name] = int(value) if value.lstrip("+-").isdigit() else float(value)
        except ValueError:
            raise ValueError("--warm %s: %s: expected a number, found %r" % (spec, name, value)) from None
    return ",".join("%s=%g" % kv for kv in sorted(options.items())), options


def parse_held(spec):
    """A --held value: "shipped", "none" or NAME,NAME; (label, names) or ValueError naming the value."""
    from walktune.library_build import default_build as db

    if spec == SHIPPED:
        return SHIPPED, tuple(db.HELD_PARAMETERS)
    names = () if spec == "none" else tuple(n.strip() for n in spec.split(","))
    if any(not n for n in names):
        raise ValueError("--held %s: expected %s, none or NAME[,NAME...]" % (spec, SHIPPED))
    try:
        db.held_values(names)
    except ValueError as exc:
        raise ValueError("--held %s: %s" % (spec, exc)) from None
    return ("none" if not names else ",".join(names)), names


def check_warm_options(mocap, clip, warms):
    """Each --warm set given to a one-evaluation anneal of the clip's steadiest cycle, so that the
    annealer, which owns the options' names and ranges, refuses a bad one before the builds start."""
    from walktune.cli.common import load_clip
    from walktune.native import _native

    fit = _native.prepare_clip_fit(load_clip(os.path.join(mocap, clip)))
    objective = _native.make_cycle_objective(fit, _native.default_cycle(fit))
    start = objective.state.copy()
    for label, options in warms:
        try:
            _native.anneal(objective, start, max_evaluations=1, options=options)
        except (ValueError, RuntimeError) as exc:
            raise ValueError("--warm %s: %s" % (label, exc)) from None


def candidates(modes, warms, helds, one_at_a_time):
    """(mode, warm, held) triples: every combination, or the firsts and each other value alone."""
    if not one_at_a_time:
        return [(m, w, h) for m in modes for w in warms for h in helds]
    out = [(modes[0], warms[0], helds[0])]
    out += [(m, warms[0], helds[0]) for m in modes[1:]]
    out += [(modes[0], w, helds[0]) for w in warms[1:]]
    out += [(modes[0], warms[0], h) for h in helds[1:]]
    return out


def candidate_name(mode, warm_label, held_label):
    name = mode
    if warm_label != SHIPPED:
        name += " warm " + warm_label
    if held_label != SHIPPED:
        name += " held " + held_label
    return name


def paired(rows):
    """Each candidate's library MPJPE against the first's on the cycles both scored: (name, common
    cycles, cycles where it is lower, median difference m)."""
    import statistics

    def by_cycle(report):
        return {(c["clip"], tuple(c["cycle"])): c["library_mpjpe_m"] for c in report["cycles"]}

    first = by_cycle(rows[0][3])
    out = []
    for name, _, _, report in rows[1:]:
        mine = by_cycle(report)
        common = sorted(set(first) & set(mine))
        differences = [mine[k] - first[k] for k in common]
        out.append((name, len(common), sum(d < 0 for d in differences),
                    statistics.median(differences) if differences else float("nan")))
    return out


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
    parser.add_argument("--warm", nargs="+", default=[SHIPPED], metavar="W",
                        help="warm-start options to compare: %s (WARM_OPTIONS) or NAME=VALUE,... (default: %s)"
                        % (SHIPPED, SHIPPED))
    parser.add_argument("--held", nargs="+", default=[SHIPPED], metavar="H",
                        help="held parameters to compare: %s (HELD_PARAMETERS), none, or NAME,NAME (default: %s)"
                        % (SHIPPED, SHIPPED))
    parser.add_argument("--one-at-a-time", action="store_true",
                        help="the first value of each list, then each other value changed alone (default: every "
                        "combination)")
    args = parser.parse_args()
    if not os.path.isdir(args.mocap):
        print("bench_library_loo: %s not found; nothing to measure" % args.mocap)
        return 2
    try:
        warms = [parse_warm(w) for w in args.warm]
        helds = [parse_held(h) for h in args.held]
        paths = db.select_clips(args.mocap, args.clips or None)
        check_warm_options(args.mocap, os.path.basename(paths[0]), warms)
    except ValueError as exc:
        print("bench_library_loo: %s" % exc, file=sys.stderr)
        return 2
    score = [s.strip() for s in args.score_subjects.split(",")] if args.score_subjects else None
    tuner = db.Tuner()
    rows = []
    for mode, (warm_label, warm_options), (held_label, held) in candidates(args.modes, warms, helds,
                                                                          args.one_at_a_time):
        name = candidate_name(mode, warm_label, held_label)
        began = time.time()
        consistency, neighbour_pass = MODES[mode]
        outcome = db.build_default(args.mocap, budget=args.budget, seed=args.seed, threads=args.threads,
                                   consistency=consistency, neighbour_pass=neighbour_pass,
                                   warm_options=warm_options, held_parameters=held,
                                   clip_names=args.clips or None, tuner=tuner)
        library = lf.validate_library(outcome["doc"], "<%s>" % name)
        settings = {"budget": args.budget, "seed": args.seed, "consistency": consistency,
                    "neighbour_pass": neighbour_pass, "warm_options": warm_options,
                    "held_parameters": held, "max_cycles_per_clip": db.DEFAULT_MAX_CYCLES_PER_CLIP,
                    "max_mpjpe_m": db.DEFAULT_MAX_MPJPE_M}
        report = loo.validate_folds(library, args.mocap, by=args.by, threads=args.threads, score=score,
                                    tuner=tuner, settings=settings,
                                    say=lambda text, name=name: print("%s: %s" % (name, text), flush=True))
        rows.append((name, len(library.samples), time.time() - began, report))
    width = max([9] + [len(r[0]) for r in rows])
    print()
    print("clips: %s; budget %d, seed %d; leave one %s out; scored subjects: %s; shipped warm options %s, "
          "held %s"
          % (", ".join(args.clips) if args.clips else "all", args.budget, args.seed, args.by,
             ", ".join(score) if score else "all", parse_warm(SHIPPED)[1], ", ".join(db.HELD_PARAMETERS) or "none"))
    print("%-*s %7s %7s %7s %9s | %8s %8s %8s | %7s %7s %7s" % (
        width, "candidate", "samples", "time s", "cycles", "own cm", "lib cm", "mean cm", "near cm", "lib", "mean",
        "near"))
    for name, n, seconds, report in rows:
        s = report["summary"]
        print("%-*s %7d %7.0f %7d %9.2f | %8.2f %8.2f %8.2f | %7.2f %7.2f %7.2f" % (
            width, name, n, seconds, s["cycles"], 100 * s["median_own_mpjpe_m"],
            100 * s["median_library_mpjpe_m"], 100 * s["median_mean_mpjpe_m"], 100 * s["median_nearest_mpjpe_m"],
            s["median_library_ratio"], s["median_mean_ratio"], s["median_nearest_ratio"]))
    print("(MPJPE medians over the scored left-out cycles; ratios: median over those cycles of the set's MPJPE "
          "over the cycle's own set's)")
    if len(rows) > 1:
        print()
        print("library MPJPE against %s, cycle by cycle:" % rows[0][0])
        for name, common, lower, median in paired(rows):
            print("  %-*s lower on %d of %d cycles, median difference %+.2f cm" % (
                width, name, lower, common, 100 * median))
    return 0


if __name__ == "__main__":
    sys.exit(main())
