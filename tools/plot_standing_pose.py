"""Draws a BVH file's zero-rotation (rest) pose beside the standing pose walktune computes for it.

    PYTHONPATH=addon /usr/bin/python3 tools/plot_standing_pose.py CLIP.bvh -o docs/standing_pose.png \
        [--unit-scale S] [--axis-forward AXIS] [--axis-up AXIS]

The standing pose is the clip's standing skeleton (`_native.standing_positions`; docs/foundation.md,
"The standing pose"): what the walk procedure, the objective and the gait analysis see, whatever rest
the file stores.
"""

import argparse
import sys

import numpy as np


def rest_positions(parents, offsets):
    pos = np.zeros((len(parents), 3))
    for j, p in enumerate(parents):
        pos[j] = offsets[j] + (pos[p] if p >= 0 else 0.0)
    return pos


def main(argv=None):
    from walktune.cli.common import parse_unit_scale
    from walktune.native import _native

    parser = argparse.ArgumentParser(prog="plot_standing_pose")
    parser.add_argument("clip")
    parser.add_argument("-o", "--output", required=True)
    parser.add_argument("--unit-scale", default="0")
    parser.add_argument("--axis-forward", default="-Z")
    parser.add_argument("--axis-up", default="Y")
    args = parser.parse_args(argv)
    clip = _native.import_clip(_native.read_bvh(args.clip), parse_unit_scale(args.unit_scale),
                               args.axis_forward, args.axis_up)
    parents = list(clip.parents)
    offsets = np.array(clip.rest_translations)
    rest = rest_positions(parents, offsets)
    standing = _native.standing_positions(clip)[0]

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(8, 4.5))
    for k, (title, pos) in enumerate((("rest pose as stored", rest), ("standing pose computed", standing))):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        pos = pos - pos[0]
        for j, p in enumerate(parents):
            if p >= 0:
                ax.plot(*zip(pos[p], pos[j]), color="k", lw=1.5)
        ax.scatter(pos[:, 0], pos[:, 1], pos[:, 2], s=6, color="tab:red")
        span = max(np.ptp(pos, axis=0).max(), 1e-3) / 2
        centre = (pos.max(axis=0) + pos.min(axis=0)) / 2
        for axis, c in zip("xyz", centre):
            getattr(ax, "set_%slim" % axis)(c - span, c + span)
        ax.view_init(elev=10, azim=-60)
        ax.set_title(title)
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_zticks([])
    fig.tight_layout()
    fig.savefig(args.output, dpi=100)
    print("wrote %s" % args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
