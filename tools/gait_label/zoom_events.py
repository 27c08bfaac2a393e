"""Zoomed plots around candidate heel strikes, one panel per event, to settle a label to the frame.

Each panel shows, for one foot, the heights of the ankle, the toe joint and the toe tip above the
lowest height they reach in the panel, and the ankle's horizontal and vertical speed. The label
rule used for tests/data/gait/: heel strike is the first frame at which the foot has arrived on its
stance surface, i.e. its forward travel has stopped (horizontal speed at the end of its steep fall)
AND its lowest point (heel or toe, whichever lands first) has come down to within about 1 cm of the
level it keeps during the stance. On flat ground both happen in the same frame; when stepping down
onto a lower block the foot often stops above the block and is lowered onto it afterwards.

Usage (plain Python, no Blender):
    /usr/bin/python3 tools/gait_label/zoom_events.py CLIP.bvh OUT.png L:313 R:384 ...
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from bvh_positions import model_positions  # noqa: E402

HALF = 25


def main():
    path, out = sys.argv[1], sys.argv[2]
    events = [(e.split(":")[0], int(e.split(":")[1])) for e in sys.argv[3:]]
    names, _, fps, pos, ends = model_positions(path)
    cols = 3
    rows = (len(events) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(7 * cols, 4 * rows), squeeze=False)
    for ax, (side, frame) in zip(axes.flat, events):
        prefix = "Left" if side == "L" else "Right"
        a, t = names.index(prefix + "Foot"), names.index(prefix + "ToeBase")
        lo, hi = max(1, frame - HALF), min(pos.shape[0] - 1, frame + HALF)
        f = np.arange(lo, hi + 1)
        vel = np.gradient(pos[:, a, :], axis=0) * fps
        hs = np.linalg.norm(vel[f, :2], axis=1)
        vs = np.abs(vel[f, 2])
        tracks = {"ankle": pos[f, a, 2], "toe joint": pos[f, t, 2], "toe tip": ends[f, t, 2]}
        for label, z in tracks.items():
            ax.plot(f, 100 * (z - z.min()), label=f"{label} z - min (cm)")
        ax2 = ax.twinx()
        ax2.plot(f, hs, "k-", lw=1, label="ankle horiz speed (m/s)")
        ax2.plot(f, vs, "k:", lw=1, label="ankle |vert speed| (m/s)")
        ax2.set_ylim(0, 1.5)
        ax.set_ylim(0, 12)
        ax.axvline(frame, color="gray", ls="--")
        ax.set_xticks(np.arange(lo - lo % 5, hi + 1, 5))
        ax.set_xticks(np.arange(lo, hi + 1, 1), minor=True)
        ax.grid(which="minor", alpha=0.2)
        ax.grid(which="major", alpha=0.6)
        ax.set_title(f"{side} around {frame}")
        if ax is axes.flat[0]:
            ax.legend(loc="upper left", fontsize=7)
            ax2.legend(loc="upper right", fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=60)


if __name__ == "__main__":
    main()
