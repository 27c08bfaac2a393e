"""Tunes the gait cycles of every shared clip with the CLI's default settings and prints the fit: the
steadiest cycle of each clip (what `walktune tune` tunes by default) and every cycle of every clip.

    PYTHONPATH=addon /usr/bin/python3 bench/fit_all_clips.py [--cycles all|steadiest] [--threads 2]
                                                            [--budget N] [--seeds 1 [2 ...]]
                                                            [--mocap ../shared/mocap] [CLIP.bvh ...]

One `walktune tune` process per clip (default budget, seed 1 unless --seeds says, 2 threads); MPJPE and
worst-joint error come from the written parameter-set files.

--cycles all (default): `tune --all-cycles`, every gait cycle of the clip tuned from the defaults with
the same seed and budget. The steadiest cycle's row is that cycle's result, which is the plain `tune`'s
(same start, seed and budget: the same parameters). Prints a row per clip (steadiest cycle, then the
clip's cycles: count, median, worst), then the median and worst MPJPE over the steadiest cycles and the
median and 90th percentile over every cycle of every clip.

--cycles steadiest: the plain `tune` of each clip, timed from outside (wall time a user waits,
interpreter start included); prints a row per clip, the median and worst MPJPE and the slowest clip.

--seeds with more than one seed (steadiest cycles only): each clip tuned once per seed, its MPJPE per
seed in mm and their spread, and how many clips move by more than 0.1 mm from the first seed's result.
A change of arithmetic sends the annealer down another path as another seed does, so this spread is
what such a change's MPJPE differences are to be read against.
"""

import argparse
import glob
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def percentile(values, q):
    """The q-th percentile (0..100) with linear interpolation between order statistics."""
    v = sorted(values)
    pos = (len(v) - 1) * q / 100.0
    lo = int(pos)
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (pos - lo)


def _tune(clip, out, args, env, all_cycles, seed=None):
    seed = args.seeds[0] if seed is None else seed
    command = [sys.executable, "-m", "walktune", "tune", clip, "-o", out, "--threads", str(args.threads), "--quiet",
               "--seed", str(seed)]
    command += ["--budget", str(args.budget)] if args.budget else []
    command += ["--all-cycles", "--json"] if all_cycles else []
    started = time.perf_counter()
    proc = subprocess.run(command, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - started
    if proc.returncode != 0:
        print("%-40s failed (exit %d): %s" % (os.path.basename(clip), proc.returncode,
                                            (proc.stderr + proc.stdout).strip()[-300:]), flush=True)
        return None, wall
    return proc.stdout, wall


def _steadiest_cycle(clip):
    from walktune.cli.common import load_clip
    from walktune.native import _native

    return _native.default_cycle(_native.prepare_clip_fit(load_clip(clip)))


def run_steadiest(clips, args, env, tmp):
    rows = []
    for clip in clips:
        out = os.path.join(tmp, os.path.basename(clip) + ".json")
        stdout, wall = _tune(clip, out, args, env, False)
        if stdout is None:
            continue
        with open(out) as handle:
            fit = json.load(handle)["fit"]
        rows.append((os.path.basename(clip), fit["mpjpe_m"] * 100, fit["max_joint_error_m"] * 100,
                     fit["seconds"], wall))
    print("%-40s %10s %12s %10s %10s" % ("clip", "MPJPE cm", "worst cm", "tune s", "wall s"))
    for name, mpjpe, worst, seconds, wall in rows:
        print("%-40s %10.2f %12.2f %10.2f %10.2f" % (name, mpjpe, worst, seconds, wall))
    mpjpes = [r[1] for r in rows]
    print("steadiest cycles: median MPJPE %.2f cm over %d clips (target <= 3 cm); worst %.2f cm (%s)"
          % (statistics.median(mpjpes), len(rows), max(mpjpes), max(rows, key=lambda r: r[1])[0]))
    slowest = max(rows, key=lambda r: r[4])
    print("slowest clip %.2f s wall (%s; target <= 10 s)" % (slowest[4], slowest[0]))


def run_seeds(clips, args, env, tmp):
    rows = []
    for clip in clips:
        mpjpes = []
        for seed in args.seeds:
            out = os.path.join(tmp, "%s.seed%d.json" % (os.path.basename(clip), seed))
            stdout, _ = _tune(clip, out, args, env, False, seed)
            if stdout is None:
                break
            with open(out) as handle:
                mpjpes.append(json.load(handle)["fit"]["mpjpe_m"] * 1000)
        if len(mpjpes) != len(args.seeds):
            continue
        rows.append((os.path.basename(clip), mpjpes))
        print("%-40s %s   spread %.3f mm" % (rows[-1][0], " ".join("%9.3f" % m for m in mpjpes),
                                             max(mpjpes) - min(mpjpes)), flush=True)
    if not rows:
        return
    spreads = [max(m) - min(m) for _, m in rows]
    moved = [max(abs(v - m[0]) for v in m[1:]) for _, m in rows]
    print("MPJPE in mm per seed (%s); spread over the seeds: median %.3f mm, largest %.3f mm (%s)"
          % (" ".join(str(s) for s in args.seeds), statistics.median(spreads), max(spreads),
             rows[spreads.index(max(spreads))][0]))
    print("clips whose MPJPE moves by more than 0.1 mm from seed %d's with another seed: %d of %d"
          % (args.seeds[0], sum(d > 0.1 for d in moved), len(rows)))


def run_all(clips, args, env, tmp):
    rows, every = [], []
    for clip in clips:
        out = os.path.join(tmp, os.path.basename(clip) + ".json")
        stdout, wall = _tune(clip, out, args, env, True)
        if stdout is None:
            continue
        cycles = json.loads(stdout)["cycles"]
        steadiest = _steadiest_cycle(clip)
        own = next(c for c in cycles if c["cycle"] == steadiest)
        with open(own["output"]) as handle:
            fit = json.load(handle)["fit"]
        mpjpes = [100 * c["mpjpe_m"] for c in cycles]
        every.extend((os.path.basename(clip), c["cycle"], 100 * c["mpjpe_m"]) for c in cycles)
        rows.append((os.path.basename(clip), steadiest, fit["mpjpe_m"] * 100, fit["max_joint_error_m"] * 100,
                     fit["seconds"], len(cycles), statistics.median(mpjpes), max(mpjpes), wall))
        print("%-40s %d cycles tuned in %.1f s: steadiest (cycle %d) %.2f cm, cycles %s cm"
              % (os.path.basename(clip), len(cycles), wall, steadiest, fit["mpjpe_m"] * 100,
                 " ".join("%.2f" % m for m in mpjpes)), flush=True)
    print()
    print("%-40s %6s %10s %10s %8s | %7s %11s %10s" % ("clip", "cycle", "MPJPE cm", "worst cm", "tune s",
                                                       "cycles", "median cm", "worst cm"))
    for name, cycle, mpjpe, worst, seconds, count, median, top, _ in rows:
        print("%-40s %6d %10.2f %10.2f %8.2f | %7d %11.2f %10.2f" % (name, cycle, mpjpe, worst, seconds, count,
                                                                   median, top))
    steady = [r[2] for r in rows]
    print("steadiest cycles: median MPJPE %.2f cm over %d clips (target <= 3 cm); worst %.2f cm (%s)"
          % (statistics.median(steady), len(rows), max(steady), max(rows, key=lambda r: r[2])[0]))
    values = [e[2] for e in every]
    worst = max(every, key=lambda e: e[2])
    print("every cycle: median MPJPE %.2f cm, 90th percentile %.2f cm over %d cycles of %d clips; worst %.2f cm "
          "(%s cycle %d); %d cycles above 8 cm"
          % (statistics.median(values), percentile(values, 90), len(values), len(rows), worst[2], worst[0],
             worst[1], sum(v > 8.0 for v in values)))


def main():
    parser = argparse.ArgumentParser(prog="fit_all_clips")
    parser.add_argument("clips", nargs="*", metavar="CLIP.bvh", help="clips to tune (default: every .bvh of --mocap)")
    parser.add_argument("--cycles", choices=("all", "steadiest"), default="all",
                        help="all: every cycle of each clip, and the steadiest among them (default); "
                             "steadiest: only the cycle `tune` picks, timed from outside")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--budget", type=int, default=0, help="evaluations per cycle (default: the CLI's)")
    parser.add_argument("--seeds", type=int, nargs="+", default=[1], metavar="SEED",
                        help="random seeds of the tune (default 1); more than one: every clip tuned once per seed "
                             "and the MPJPE's spread over them (steadiest cycles only)")
    parser.add_argument("--mocap", default=os.path.join(ROOT, "..", "shared", "mocap"))
    args = parser.parse_args()
    if any(seed < 0 for seed in args.seeds):
        parser.error("--seeds: a seed must not be negative")
    if len(set(args.seeds)) != len(args.seeds):
        parser.error("--seeds: each seed once")
    if len(args.seeds) > 1 and args.cycles != "steadiest":
        parser.error("--seeds: more than one seed needs --cycles steadiest")
    clips = args.clips or sorted(glob.glob(os.path.join(args.mocap, "*.bvh")))
    if not clips:
        sys.exit("fit_all_clips: no .bvh files in %s" % args.mocap)
    missing = [c for c in clips if not os.path.isfile(c)]
    if missing:
        sys.exit("fit_all_clips: not found: %s" % ", ".join(missing))
    sys.path.insert(0, os.path.join(ROOT, "addon"))
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "addon"))
    with tempfile.TemporaryDirectory() as tmp:
        if len(args.seeds) > 1:
            run_seeds(clips, args, env, tmp)
        else:
            (run_all if args.cycles == "all" else run_steadiest)(clips, args, env, tmp)


if __name__ == "__main__":
    main()
