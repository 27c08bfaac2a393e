"""Plots ankle and toe heights and the ankle's horizontal speed of both feet, to label heel strikes.

A heel strike shows as the frame where the ankle, coming down from the swing, stops falling and its
horizontal speed collapses. The plots have a fine frame grid so that frames can be read off them.

Usage (plain Python, no Blender):
    /usr/bin/python3 tools/gait_label/plot_feet.py ../shared/mocap/cmu_07_01_walk.bvh OUT_PREFIX \
        [first last] [frames_per_png]
Writes OUT_PREFIX_<first>.png per window of frames.
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from bvh_positions import model_positions  # noqa: E402


def main():
    path, prefix = sys.argv[1], sys.argv[2]
    names, _, fps, pos, ends = model_positions(path)
    first = int(sys.argv[3]) if len(sys.argv) > 3 else 0
    last = int(sys.argv[4]) if len(sys.argv) > 4 else pos.shape[0] - 1
    window = int(sys.argv[5]) if len(sys.argv) > 5 else 400
    feet = {"L": ("LeftFoot", "LeftToeBase"), "R": ("RightFoot", "RightToeBase")}
    colours = {"L": "tab:blue", "R": "tab:red"}
    for start in range(first, last + 1, window):
        stop = min(last, start + window)
        frames = np.arange(start, stop + 1)
        fig, (ax_h, ax_v) = plt.subplots(2, 1, figsize=(22, 9), sharex=True)
        for side, (ankle, toe) in feet.items():
            a, t = names.index(ankle), names.index(toe)
            az = pos[frames, a, 2]
            tz = ends[frames, t, 2]
            vel = np.gradient(pos[:, a, :2], axis=0) * fps
            speed = np.linalg.norm(vel, axis=1)[frames]
            ax_h.plot(frames, az, color=colours[side], label=f"{side} ankle z")
            ax_h.plot(frames, tz, color=colours[side], ls="--", label=f"{side} toe tip z")
            ax_v.plot(frames, speed, color=colours[side], label=f"{side} ankle horiz speed")
        ax_h.set_ylabel("m")
        ax_v.set_ylabel("m/s")
        ax_v.set_ylim(0, 2.0)
        for ax in (ax_h, ax_v):
            ax.set_xticks(np.arange(start - start % 5, stop + 1, 5), minor=True)
            ax.set_xticks(np.arange(start - start % 50, stop + 1, 50))
            ax.grid(which="minor", alpha=0.25)
            ax.grid(which="major", alpha=0.7)
            ax.legend(loc="upper right")
        ax_h.set_title(f"{path.split('/')[-1]} frames {start}-{stop} ({fps:.0f} fps)")
        fig.tight_layout()
        fig.savefig(f"{prefix}_{start}.png", dpi=70)
        plt.close(fig)


if __name__ == "__main__":
    main()
