"""Stick-figure filmstrip of one gait cycle per clip, read from armatures imported into Blender.

Run inside Blender so the figures show what the add-on's importer puts in a scene (evaluated bone
positions), not what the core computed on its own:

    blender -b --factory-startup --python tools/filmstrip.py -- -o docs/walk_filmstrip.png \
        --clip "MoCap (CMU 07_01)=../shared/mocap/cmu_07_01_walk.bvh" \
        --clip "walktune defaults=out/synth_default.bvh"

Each row is one clip: `--frames` poses evenly spaced over its first full gait cycle (heel strike to
heel strike of the same foot, from the stored gait analysis), drawn side-on in the walking direction.
"""

import argparse
import json
import os
import sys

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "addon"))

import walktune  # noqa: E402

LEFT_COLOUR = "#c0392b"
RIGHT_COLOUR = "#2471a3"
CENTRE_COLOUR = "#333333"


def parse_args(argv):
    parser = argparse.ArgumentParser(prog="filmstrip.py")
    parser.add_argument("--clip", action="append", required=True, metavar="LABEL=PATH",
                        help="a row: label and BVH file (repeatable)")
    parser.add_argument("--frames", type=int, default=8, help="poses per cycle (default 8)")
    parser.add_argument("-o", "--output", required=True, help="PNG to write")
    return parser.parse_args(argv)


def bone_side(name):
    lower = name.lower()
    if lower.startswith(("left", "l_")) or name.startswith("L") and name[1:2].isupper() \
            or lower.endswith((".l", "_l")) or ":left" in lower:
        return "L"
    if lower.startswith(("right", "r_")) or name.startswith("R") and name[1:2].isupper() \
            or lower.endswith((".r", "_r")) or ":right" in lower:
        return "R"
    return "C"


def sample_clip(label, path, count):
    bpy.ops.object.select_all(action="DESELECT")
    result = bpy.ops.walktune.import_bvh(filepath=os.path.abspath(path))
    if "FINISHED" not in result:
        raise SystemExit("filmstrip: could not import %s" % path)
    obj = bpy.context.view_layer.objects.active
    info = json.loads(obj["walktune_clip"])
    gait = info["gait"]
    if not gait["cycles"]:
        raise SystemExit("filmstrip: no full gait cycle found in %s" % path)
    # Rows start on the same foot so that they can be compared column by column.
    left = [c for c in gait["cycles"] if c["foot"] == "L"]
    cycle = (left or gait["cycles"])[0]
    direction = gait["direction"]
    start, end = cycle["start_frame"], cycle["end_frame"]
    poses = []
    scene = bpy.context.scene
    for k in range(count):
        clip_frame = start + (end - start) * k / count
        scene.frame_set(int(round(info.get("frame_start", 1) + clip_frame * info.get("time_scale", 1.0))))
        segments = []
        for pbone in obj.pose.bones:
            head = obj.matrix_world @ pbone.head
            tail = obj.matrix_world @ pbone.tail
            if pbone.parent is None:
                continue  # The root bone points nowhere meaningful in BVH armatures.
            segments.append((bone_side(pbone.name), head, tail))
        poses.append(segments)
    obj.hide_set(True)
    return label, direction, poses


def draw(rows, output):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    count = len(rows[0][2])
    fig, axes = plt.subplots(len(rows), count, figsize=(1.6 * count, 2.6 * len(rows)), squeeze=False)
    for r, (label, direction, poses) in enumerate(rows):
        dx, dy = direction[0], direction[1]
        norm = (dx * dx + dy * dy) ** 0.5 or 1.0
        dx, dy = dx / norm, dy / norm
        for c, segments in enumerate(poses):
            ax = axes[r][c]
            along = [(h.x * dx + h.y * dy) for _, h, _ in segments]
            centre = sum(along) / len(along)
            ground = min(min(h.z, t.z) for _, h, t in segments)
            order = sorted(segments, key=lambda s: {"R": 0, "C": 1, "L": 2}[s[0]])
            for side, head, tail in order:
                colour = {"L": LEFT_COLOUR, "R": RIGHT_COLOUR, "C": CENTRE_COLOUR}[side]
                ax.plot([head.x * dx + head.y * dy - centre, tail.x * dx + tail.y * dy - centre],
                        [head.z - ground, tail.z - ground], color=colour, lw=1.6, solid_capstyle="round")
            ax.axhline(0.0, color="#999999", lw=0.8)
            ax.set_xlim(-0.75, 0.75)
            ax.set_ylim(-0.05, 1.6)
            ax.set_aspect("equal")
            ax.set_xticks([])
            ax.set_yticks([])
            for spine in ax.spines.values():
                spine.set_visible(False)
            if c == 0:
                ax.set_ylabel(label, fontsize=10)
            if r == 0:
                ax.set_title("%d/%d cycle" % (c, count) if c else "left heel strike", fontsize=8)
    fig.suptitle("One gait cycle, side view (left limbs red, right blue)", fontsize=11)
    fig.tight_layout()
    tmp = output + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, output)


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    args = parse_args(argv)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    walktune.register()
    rows = []
    for spec in args.clip:
        if "=" not in spec:
            raise SystemExit("filmstrip: --clip needs LABEL=PATH, got %r" % spec)
        label, path = spec.split("=", 1)
        rows.append(sample_clip(label, path, args.frames))
    draw(rows, args.output)
    print("filmstrip: wrote %s" % args.output)


main()
