"""Wall time of tuning every gait cycle of the shared clips serially and on a Dask cluster.

    PYTHONPATH=addon /usr/bin/python3 bench/bench_cluster.py [--budget N] [--clips K | --clip NAME ...]
                     [--workers 2 | --scheduler tcp://HOST:8786] [--threads T] [--mocap ../shared/mocap]

Runs `walktune tune CLIPS... -o DIR --all-cycles` twice into fresh folders, once in one process
(--threads T, default 2) and once with --workers N (a local cluster, default 2 workers) or
--scheduler ADDRESS (an existing cluster), each timed from outside (interpreter and cluster start
included). Prints both wall times, the cycles per second, the ratio, and checks that the two runs
wrote the same parameters for every cycle. On one machine the cluster cannot beat the serial run by
much: the tuner already runs its chains on every core, so the workers only share those cores.
"""

import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# The budget `library build-default` tunes each cycle with: short enough for a few minutes' bench.
DEFAULT_BUDGET = 8000


def _tune(clips, out, budget, extra, env):
    argv = [sys.executable, "-m", "walktune", "tune", *clips, "-o", out, "--all-cycles", "--budget", str(budget),
            "--quiet", "--json", *extra]
    started = time.perf_counter()
    proc = subprocess.run(argv, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - started
    if proc.returncode != 0:
        sys.exit("bench_cluster: %s failed (exit %d): %s" % (" ".join(extra) or "serial run", proc.returncode,
                                                             (proc.stderr or proc.stdout).strip()[-500:]))
    return wall, json.loads(proc.stdout)


def _parameters(folder):
    out = {}
    for name in sorted(os.listdir(folder)):
        with open(os.path.join(folder, name)) as f:
            out[name] = json.load(f)["parameters"]
    return out


def main():
    parser = argparse.ArgumentParser(prog="bench_cluster")
    parser.add_argument("--budget", type=int, default=DEFAULT_BUDGET,
                        help="evaluations per cycle (default %d)" % DEFAULT_BUDGET)
    subset = parser.add_mutually_exclusive_group()
    subset.add_argument("--clips", type=int, default=0, metavar="K", help="only the first K clips (sorted)")
    subset.add_argument("--clip", action="append", default=[], metavar="NAME", help="only this clip (repeatable)")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=2, help="local cluster size (default 2)")
    where.add_argument("--scheduler", default=None, metavar="ADDRESS", help="an existing Dask scheduler instead")
    parser.add_argument("--threads", type=int, default=2, help="tuner threads of the serial run (default 2)")
    parser.add_argument("--mocap", default=os.path.join(ROOT, "..", "shared", "mocap"))
    args = parser.parse_args()
    clips = sorted(glob.glob(os.path.join(args.mocap, "*.bvh")))
    if not clips:
        sys.exit("bench_cluster: no .bvh files in %s (the shared CMU clips sit beside the checkout)" % args.mocap)
    if args.clip:
        names = {os.path.basename(p): p for p in clips}
        missing = [n for n in args.clip if n not in names]
        if missing:
            sys.exit("bench_cluster: --clip %s: not in %s" % (", ".join(missing), args.mocap))
        clips = [names[n] for n in args.clip]
    elif args.clips:
        clips = clips[:args.clips]
    cluster = ["--scheduler", args.scheduler] if args.scheduler else ["--workers", str(args.workers)]
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "addon"))
    with tempfile.TemporaryDirectory() as tmp:
        serial_dir, cluster_dir = os.path.join(tmp, "serial"), os.path.join(tmp, "cluster")
        serial_wall, serial = _tune(clips, serial_dir, args.budget, ["--threads", str(args.threads)], env)
        cluster_wall, distributed = _tune(clips, cluster_dir, args.budget, cluster, env)
        same = _parameters(serial_dir) == _parameters(cluster_dir)
    cycles = len(serial["cycles"])
    print("%d clips, %d gait cycles, %d evaluations per cycle" % (len(clips), cycles, args.budget))
    print("%-52s %10s %12s" % ("run", "wall s", "cycles/s"))
    print("%-52s %10.1f %12.2f" % ("serial, %d tuner threads" % args.threads, serial_wall, cycles / serial_wall))
    print("%-52s %10.1f %12.2f" % (distributed["runner"], cluster_wall, len(distributed["cycles"]) / cluster_wall))
    print("ratio serial / cluster wall time: %.2fx" % (serial_wall / cluster_wall))
    print("parameters identical in all %d files: %s" % (cycles, "yes" if same else "NO"))
    return 0 if same and len(distributed["cycles"]) == cycles else 1


if __name__ == "__main__":
    sys.exit(main())
