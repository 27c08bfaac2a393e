"""Throwaway BVH reader and forward kinematics for inspecting clips while labelling gait events.

It is independent of the C++ core on purpose: the labels in tests/data/gait/ must come from looking at
the data, not from the analysis they test. Positions are in the core's convention (metres, Z up,
BVH forward -Z mapped to +Y, as Blender's BVH importer does), so plots read like the core's numbers.

Usage (plain Python, no Blender):
    /usr/bin/python3 tools/gait_label/bvh_positions.py ../shared/mocap/cmu_07_01_walk.bvh
"""

import math
import sys

import numpy as np

CMU_UNIT_METRES = 0.056444


def _rot(axis, deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    if axis == "X":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "Y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def read_bvh(path):
    """Returns (names, parents, offsets, end_sites, channels, fps, values) in file units."""
    with open(path, encoding="ascii", errors="strict") as f:
        tokens_by_line = [line.split() for line in f]
    names, parents, offsets, end_sites, channels = [], [], [], [], []
    stack, i, in_end = [], 0, False
    while True:
        t = tokens_by_line[i]
        i += 1
        if not t:
            continue
        if t[0] in ("ROOT", "JOINT"):
            names.append(t[1])
            parents.append(stack[-1] if stack else -1)
            offsets.append(None)
            end_sites.append(None)
            channels.append([])
        elif t[0] == "End":
            in_end = True
        elif t[0] == "{":
            if not in_end:
                stack.append(len(names) - 1)
        elif t[0] == "}":
            if in_end:
                in_end = False
            else:
                stack.pop()
        elif t[0] == "OFFSET":
            v = np.array([float(x) for x in t[1:4]])
            if in_end:
                end_sites[-1] = v
            else:
                offsets[-1] = v
        elif t[0] == "CHANNELS":
            channels[-1] = t[2:]
        elif t[0] == "MOTION":
            break
    frames = int(tokens_by_line[i][1])
    frame_time = float(tokens_by_line[i + 1][2])
    rows = [list(map(float, t)) for t in tokens_by_line[i + 2:i + 2 + frames] if t]
    return names, parents, offsets, end_sites, channels, 1.0 / frame_time, np.array(rows)


def model_positions(path, scale=CMU_UNIT_METRES):
    """World positions [frame, joint, xyz] (core axes) plus the toe end-site track and the rest pose."""
    names, parents, offsets, end_sites, channels, fps, values = read_bvh(path)
    n = len(names)
    # File (x, y, z) with Y up, forward -Z  ->  core (x, -z, y): forward +Y, up +Z.
    conv = np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]], dtype=float)
    frames = values.shape[0]
    pos = np.zeros((frames, n, 3))
    ends = np.full((frames, n, 3), np.nan)
    world_r = np.zeros((n, 3, 3))
    for f in range(frames):
        col = 0
        for j in range(n):
            off = offsets[j].copy()
            r = np.eye(3)
            for ch in channels[j]:
                v = values[f, col]
                col += 1
                if ch.endswith("position"):
                    off["XYZ".index(ch[0])] = v
                else:
                    r = r @ _rot(ch[0], v)
            if parents[j] < 0:
                world_r[j] = r
                p = off
            else:
                world_r[j] = world_r[parents[j]] @ r
                p = pos[f, parents[j]] + world_r[parents[j]] @ off
            pos[f, j] = p
            if end_sites[j] is not None:
                ends[f, j] = p + world_r[j] @ end_sites[j]
    pos = pos @ conv.T * scale
    ends = ends @ conv.T * scale
    return names, parents, fps, pos, ends


def main():
    names, parents, fps, pos, ends = model_positions(sys.argv[1])
    la, lt = names.index("LeftFoot"), names.index("LeftToeBase")
    print(f"{len(names)} joints, {pos.shape[0]} frames at {fps:.1f} fps")
    for f in range(0, pos.shape[0], max(1, pos.shape[0] // 10)):
        print(f, "ankle", np.round(pos[f, la], 3), "toe", np.round(pos[f, lt], 3),
              "toe tip", np.round(ends[f, lt], 3))


if __name__ == "__main__":
    main()

