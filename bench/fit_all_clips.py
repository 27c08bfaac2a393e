"""Tunes the default (steadiest) gait cycle of every shared clip with the CLI's default settings and prints the fit.

    PYTHONPATH=addon /usr/bin/python3 bench/fit_all_clips.py [--threads 2] [--budget N] [--mocap ../shared/mocap]

One `walktune tune` process per clip (default budget and seed, 2 threads), timed from outside (wall
time a user waits, interpreter start included); MPJPE and worst-joint error come from the written
parameter-set file. Prints a row per clip, then the median and worst MPJPE and the slowest clip.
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


def main():
    parser = argparse.ArgumentParser(prog="fit_all_clips")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--budget", type=int, default=0, help="evaluations per clip (default: the CLI's)")
    parser.add_argument("--mocap", default=os.path.join(ROOT, "..", "shared", "mocap"))
    args = parser.parse_args()
    clips = sorted(glob.glob(os.path.join(args.mocap, "*.bvh")))
    if not clips:
        sys.exit("fit_all_clips: no .bvh files in %s" % args.mocap)
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "addon"))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for clip in clips:
            out = os.path.join(tmp, os.path.basename(clip) + ".json")
            started = time.perf_counter()
            proc = subprocess.run([sys.executable, "-m", "walktune", "tune", clip, "-o", out,
                                   "--threads", str(args.threads)]
                                  + (["--budget", str(args.budget)] if args.budget else []), env=env, capture_output=True, text=True)
            wall = time.perf_counter() - started
            if proc.returncode != 0:
                print("%-40s failed (exit %d): %s" % (os.path.basename(clip), proc.returncode, (proc.stderr + proc.stdout).strip()[-300:]))
                continue
            with open(out) as handle:
                doc = json.load(handle)
            fit = doc["fit"]
            rows.append((os.path.basename(clip), fit["mpjpe_m"] * 100, fit["max_joint_error_m"] * 100,
                         fit["seconds"], wall))
    print("%-40s %10s %12s %10s %10s" % ("clip", "MPJPE cm", "worst cm", "tune s", "wall s"))
    for name, mpjpe, worst, seconds, wall in rows:
        print("%-40s %10.2f %12.2f %10.2f %10.2f" % (name, mpjpe, worst, seconds, wall))
    mpjpes = [r[1] for r in rows]
    print("median MPJPE %.2f cm over %d clips (target <= 3 cm); worst %.2f cm (%s)"
          % (statistics.median(mpjpes), len(rows), max(mpjpes), max(rows, key=lambda r: r[1])[0]))
    slowest = max(rows, key=lambda r: r[4])
    print("slowest clip %.2f s wall (%s; target <= 10 s)" % (slowest[4], slowest[0]))


if __name__ == "__main__":
    main()
