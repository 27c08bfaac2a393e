"""Random blocky terrain walked from the ground at 240 fps: the largest velocity jump of any leg joint.

    PYTHONPATH=addon /usr/bin/python3 bench/walk_random_terrain.py [--terrains 20] [--first-seed 0]

Each terrain is a 1.2 m wide run of boxes along the path from y = 1.5 m: each one 25-90 cm deep and
3-18 cm higher or lower than the one before (or level), up to 60 cm high, stepping back down to the
floor at the end. Its segments come from the ground as the panel's Segments from Ground fills them, and
each of the three fixture skeletons walks it at 240 fps, where a velocity jump is a kink in the motion
rather than a foot's landing. Printed per terrain and skeleton: the largest jump of a hip, knee, ankle
or toe and when; then per skeleton the worst walk and how many walks jump by more than 0.5 m/s, the
sample scenes' target. A terrain the planner refuses for a skeleton (a step higher or deeper than
its legs can take) is counted as refused, with the planner's reason. Bpy-free; needs no shared data.
"""

import argparse
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "addon"))
sys.path.insert(0, os.path.join(ROOT, "tests", "python"))

SKELETONS = ("cmu_like.bvh", "mixamo_like.bvh", "rigify_metarig.bvh")


def terrain_rows(seed):
    """(height, depth) of each box, from the seed."""
    rng = np.random.default_rng(seed)
    rows, y, h = [], 1.5, 0.0
    while y < 7.0:
        h = float(np.clip(h + rng.choice([-1, 0, 1]) * rng.uniform(0.03, 0.18), 0.0, 0.6))
        depth = float(rng.uniform(0.25, 0.9))
        rows.append((h, depth))
        y += depth
    while h > 0.0:
        h = float(max(0.0, h - rng.uniform(0.03, 0.18)))
        rows.append((h, float(rng.uniform(0.25, 0.9))))
    return rows


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--terrains", type=int, default=20)
    ap.add_argument("--first-seed", type=int, default=0)
    args = ap.parse_args(argv[1:])
    if args.terrains < 1:
        ap.error("--terrains: at least 1")
    if args.first_seed < 0:
        ap.error("--first-seed: must not be negative")
    from walktune.native import _native as native
    from test_path_walk_ground import _largest_leg_jump, _walk_from_the_ground, boxes, treads

    worst = {sk: (0.0, None) for sk in SKELETONS}
    over = {sk: 0 for sk in SKELETONS}
    refused = {sk: 0 for sk in SKELETONS}
    for seed in range(args.first_seed, args.first_seed + args.terrains):
        rows = terrain_rows(seed)
        run, end = treads(1.5, rows)
        ground = boxes(((-1.5, -1.5, -0.2), (1.5, end + 3.0, 0.0)), *[b for b in run if b[1][2] > 0.0])
        line = []
        for sk in SKELETONS:
            try:
                clip, _, result = _walk_from_the_ground(native, sk, ground, [[0.0, 0.0, 0.0], [0.0, end + 1.0, 0.0]])
            except Exception as error:  # The planner's refusal names what it cannot walk.
                refused[sk] += 1
                line.append("%s refused (%s)" % (sk, str(error).split(";")[0]))
                continue
            jump, frame = _largest_leg_jump(native, clip, result, 240.0)
            line.append("%s %.2f m/s at %.2f s" % (sk, jump, frame / 240.0))
            over[sk] += jump > 0.5
            if jump > worst[sk][0]:
                worst[sk] = (jump, seed)
        print("terrain %d: %s" % (seed, "; ".join(line)), flush=True)
    for sk in SKELETONS:
        print("%-20s worst %.2f m/s (terrain %s); over 0.5 m/s on %d of %d walks; %d refused"
              % (sk, worst[sk][0], worst[sk][1], over[sk], args.terrains - refused[sk], refused[sk]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
