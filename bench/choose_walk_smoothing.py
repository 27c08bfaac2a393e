"""Chooses the path walk's default smoothing (walktune.path_walk.walk(smoothing_s=...)) on walks that the
reported figures do not use.

    PYTHONPATH=addon /usr/bin/python3 bench/choose_walk_smoothing.py [--mocap ../shared/mocap]
                                                                     [--values 0,0.02,...]

The choice split: the fixture skeleton tests/data/bvh/skeletons/mixamo_like.bvh (the sample scenes walk
cmu_like.bvh, the Rigify metarig and a Rigify-generated rig) on nine paths of their own (straight at three
step lengths, an S-bend, a 120-degree corner, a change of step length halfway, a turn back 0.8 m across,
a path that doubles back, three 15 cm steps up: every kind of turn the path walk makes and a climb),
both ends standing, at 30 fps. For each smoothing value it prints, over those walks, the worst peak-acceleration ratio against
MoCap at the same speed and the largest velocity jump (walktune.walk_checks.measure_smoothness, as the
scenes' figures are measured), and how much the smoothing moves the walk: the largest distance of any
joint from where the unsmoothed walk puts it, and how far the walk at 60 fps is from the walk at 30 fps
at the same times. The choice is the smallest value whose worst ratio is at most CHOICE_RATIO, a margin
under the 1.5 target, so that the scenes, which the choice never sees, have room, and whose 30 and 60
fps walks are within CHOICE_RATE_M (the smoothing is meant not to depend on the frame rate). Needs ../shared/mocap/ (the MoCap reference).
"""

import argparse
import math
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "addon"))

SKELETON = os.path.join(ROOT, "tests", "data", "bvh", "skeletons", "mixamo_like.bvh")
CHOICE_RATIO = 1.3
# How far the walk at 60 fps may be from the walk at 30 fps at the same times (metres): the smoothing is
# meant not to depend on the frame rate, and the parts of it done on the frame grid (the reach limit's,
# the swing floors' lift) do at small values, where the grid is coarse against the kernel.
CHOICE_RATE_M = 0.003
VALUES = (0.0, 0.02, 0.025, 0.03, 0.035, 0.04, 0.05, 0.06)


def _segment(start, length, height):
    return {"start_m": start, "step_length_m": length, "step_height_m": height, "rise_m": 0.0}


def choice_walks():
    """(name, points, segments) of the choice split."""
    bend = [(0.8 * math.sin(a), 1.0 * a, 0.0) for a in np.linspace(0.0, 2 * math.pi, 25)]
    # Out 2.5 m, round a turn 0.8 m across, back 2.5 m beside the way out.
    turn_back = ([(0.0, 0.0, 0.0)] + [(-0.4 + 0.4 * math.cos(a), 2.5 + 0.4 * math.sin(a), 0.0)
                                      for a in np.linspace(0.0, math.pi, 11)] + [(-0.8, 0.0, 0.0)])
    corner = [(0.0, 0.0, 0.0), (0.0, 2.5, 0.0),
              (2.5 * math.sin(math.radians(120)), 2.5 + 2.5 * math.cos(math.radians(120)), 0.0)]
    return [("straight 0.55", [(0, 0, 0), (0, 5, 0)], [_segment(0.0, 0.55, 0.09)]),
            ("straight 0.66", [(0, 0, 0), (0, 6, 0)], [_segment(0.0, 0.66, 0.11)]),
            ("straight 0.78", [(0, 0, 0), (0, 7, 0)], [_segment(0.0, 0.78, 0.14)]),
            ("S-bend", bend, [_segment(0.0, 0.6, 0.1)]),
            ("120-degree corner", corner, [_segment(0.0, 0.62, 0.1)]),
            ("step change", [(0, 0, 0), (0, 7, 0)], [_segment(0.0, 0.58, 0.1), _segment(3.5, 0.74, 0.13)]),
            ("turn back", turn_back, [_segment(0.0, 0.6, 0.1)]),
            ("turn on the spot", [(0, 0, 0), (0, 2.5, 0), (0, 0.5, 0)], [_segment(0.0, 0.6, 0.1)]),
            ("three steps up", [(0, 0, 0), (0, 5.2, 0)],
             [_segment(0.0, 0.6, 0.1)] + [dict(_segment(2.0 + 0.4 * k, 0.4, 0.1), rise_m=0.15 * (k + 1))
                                          for k in range(3)] + [dict(_segment(3.2, 0.6, 0.1), rise_m=0.45)])]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--mocap", default=os.path.join(ROOT, "..", "shared", "mocap"))
    parser.add_argument("--values", default=",".join("%g" % v for v in VALUES),
                        help="smoothing values to try, seconds, comma-separated")
    args = parser.parse_args(argv)
    try:
        values = [float(v) for v in args.values.split(",")]
    except ValueError:
        parser.error("--values: expected numbers separated by commas, got %r" % args.values)
    if not os.path.isdir(args.mocap):
        print("choose_walk_smoothing: no MoCap folder at %s (the reference the ratios need)" % args.mocap,
              file=sys.stderr)
        return 2

    from walktune import path_walk, walk_checks
    from walktune.native import _native

    for v in values:
        problem = path_walk.smoothing_problem(v)
        if problem:
            parser.error("--values: %g %s" % (v, problem))
    reference = walk_checks.mocap_reference(args.mocap, 30.0)
    clip = _native.import_clip(_native.read_bvh(SKELETON))
    roles = _native.map_roles(list(clip.joint_names), list(clip.parents))
    walks = choice_walks()
    unsmoothed = {name: path_walk.walk(clip, np.array(points, float), segments, smoothing_s=0.0)["clip"]
                  .model_positions() for name, points, segments in walks}
    print("choice split: %s on %d walks (%s)" % (os.path.basename(SKELETON), len(walks),
                                                 ", ".join(name for name, _, _ in walks)))
    print("%10s  %12s  %-28s  %10s  %12s  %14s" % ("smoothing", "worst ratio", "(walk, role)", "worst jump",
                                                   "largest move", "30 vs 60 fps"))
    chosen = None
    for value in values:
        worst, jump, moved, rate = (0.0, "", ""), 0.0, 0.0, 0.0
        for name, points, segments in walks:
            result = path_walk.walk(clip, np.array(points, float), segments, smoothing_s=value)
            positions = result["clip"].model_positions()
            fast = path_walk.walk(clip, np.array(points, float), segments, smoothing_s=value, fps=60.0)
            fast = fast["clip"].model_positions()
            n = min(len(positions), (len(fast) + 1) // 2)
            rate = max(rate, float(np.linalg.norm(positions[:n] - fast[:2 * n:2], axis=2).max()))
            metrics = walk_checks.measure_smoothness(positions, 30.0, roles, result, reference=reference)
            ratio = metrics["worst_ratio"]
            if ratio["value"] > worst[0]:
                worst = (ratio["value"], name, ratio["role"])
            jump = max(jump, metrics["largest_velocity_jump"]["value"])
            moved = max(moved, float(np.linalg.norm(positions - unsmoothed[name], axis=2).max()))
        print("%9gs  %12.2f  %-28s  %8.2f m/s  %10.1f mm  %11.1f mm" % (
            value, worst[0], "(%s, %s)" % worst[1:], jump, 1000 * moved, 1000 * rate), flush=True)
        if chosen is None and worst[0] <= CHOICE_RATIO and rate <= CHOICE_RATE_M:
            chosen = value
    if chosen is None:
        print("choice: none of the values keeps the worst ratio at or under %g and 30 vs 60 fps within %g mm"
              % (CHOICE_RATIO, 1000 * CHOICE_RATE_M))
    else:
        print("choice: %g s, the smallest value with the worst ratio at or under %g and 30 vs 60 fps within "
              "%g mm (the default is %g s)" % (chosen, CHOICE_RATIO, 1000 * CHOICE_RATE_M,
                                              _native.DEFAULT_SMOOTHING_S))
    return 0


if __name__ == "__main__":
    sys.exit(main())
