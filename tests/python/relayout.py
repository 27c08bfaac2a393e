"""Test support: the same BVH motion stored in another unit or with a folded rest pose.

``scaled`` multiplies every length (OFFSETs, end sites, position channels) by a factor; ``turned``
turns the whole clip (Y up to Z up); ``folded``
turns each joint's rest frame R_j so that its first bone lies along +X in it, storing the
same world motion as q''_j = R_p^-1 q_j R_j and t''_j = R_p^-1 t_j (end sites R_j^-1 e_j). Both
return a RawClip (RawClip.replaced), which walktune's BVH writer writes.
"""

import numpy as np
from scipy.spatial.transform import Rotation

_AXIS = {"Xposition": 0, "Yposition": 1, "Zposition": 2}


def _columns(raw, j):
    """(position columns by axis, rotation columns, intrinsic axis sequence) of joint j."""
    first = raw.first_channels[j]
    position = {}
    rotation, seq = [], ""
    for k, name in enumerate(raw.channels[j]):
        if name in _AXIS:
            position[_AXIS[name]] = first + k
        else:
            rotation.append(first + k)
            seq += name[0]
    return position, rotation, seq


def scaled(raw, factor):
    values = np.array(raw.values, dtype=float)
    for j in range(raw.joint_count):
        for column in _columns(raw, j)[0].values():
            values[:, column] *= factor
    return raw.replaced(offsets=np.asarray(raw.offsets) * factor, end_sites=np.asarray(raw.end_sites) * factor,
                        values=values)


def _taking_x_to(direction):
    """The smallest rotation taking +X to ``direction``."""
    d = np.asarray(direction, dtype=float) / np.linalg.norm(direction)
    axis = np.cross([1.0, 0.0, 0.0], d)
    if np.linalg.norm(axis) < 1e-12:
        return Rotation.identity() if d[0] > 0 else Rotation.from_euler("z", 180, degrees=True)
    return Rotation.from_rotvec(axis / np.linalg.norm(axis) * np.arctan2(np.linalg.norm(axis), d[0]))


def turned(raw, rotation):
    """The whole clip turned by ``rotation`` (a scipy Rotation), e.g. from Y up to Z up: every offset,
    end site and position by it, every local rotation conjugated by it (q' = C q C^-1)."""
    values = np.array(raw.values, dtype=float)
    for j in range(raw.joint_count):
        position, rotation_columns, seq = _columns(raw, j)
        if len(position) == 3:
            cols = [position[a] for a in range(3)]
            values[:, cols] = rotation.apply(values[:, cols])
        if len(rotation_columns) == 3:
            q = Rotation.from_euler(seq, values[:, rotation_columns], degrees=True)
            values[:, rotation_columns] = (rotation * q * rotation.inv()).as_euler(seq, degrees=True)
    return raw.replaced(offsets=rotation.apply(np.asarray(raw.offsets, dtype=float)),
                        end_sites=rotation.apply(np.asarray(raw.end_sites, dtype=float)), values=values)


def folded(raw):
    """Every joint's rest frame turned so that its first non-zero bone (or end site) lies along +X."""
    offsets = np.asarray(raw.offsets, dtype=float)
    ends = np.asarray(raw.end_sites, dtype=float)
    parents = raw.parents
    count = raw.joint_count
    rest = []
    for j in range(count):
        bone = next((offsets[c] for c in range(j + 1, count) if parents[c] == j and np.linalg.norm(offsets[c]) > 0),
                    None)
        if bone is None and raw.has_end_site[j] and np.linalg.norm(ends[j]) > 0:
            bone = ends[j]
        if bone is None or len(_columns(raw, j)[1]) != 3:
            rest.append(Rotation.identity())
            continue
        rest.append(_taking_x_to(bone))
    values = np.array(raw.values, dtype=float)
    new_offsets = offsets.copy()
    new_ends = ends.copy()
    for j in range(count):
        parent_rest = rest[parents[j]] if parents[j] >= 0 else Rotation.identity()
        new_offsets[j] = parent_rest.inv().apply(offsets[j])
        new_ends[j] = rest[j].inv().apply(ends[j])
        position, rotation, seq = _columns(raw, j)
        if len(position) == 3:
            cols = [position[a] for a in range(3)]
            values[:, cols] = parent_rest.inv().apply(values[:, cols])
        if len(rotation) == 3:
            q = Rotation.from_euler(seq, values[:, rotation], degrees=True)
            values[:, rotation] = (parent_rest.inv() * q * rest[j]).as_euler(seq, degrees=True)
        elif rotation:
            raise ValueError("joint %s has %d rotation channels; folding needs 3" % (raw.joint_names[j], len(rotation)))
    return raw.replaced(offsets=new_offsets, end_sites=new_ends, values=values)


def main(argv=None):
    """Writes a re-expressed copy of a BVH file: the example and fixture files are made with this."""
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("source")
    parser.add_argument("output")
    parser.add_argument("--scale", type=float, default=1.0, help="multiply every length by this")
    parser.add_argument("--z-up", action="store_true", help="turn the clip from Y up to Z up")
    parser.add_argument("--fold", action="store_true", help="fold the rest pose (bones along +X)")
    parser.add_argument("--every", type=int, default=1, help="keep every n-th frame")
    parser.add_argument("--frames", type=int, default=0, help="keep at most this many frames (0: all)")
    parser.add_argument("--decimals", type=int, default=-1, help="round the motion values (-1: exact)")
    args = parser.parse_args(argv)

    from walktune.native import _native

    raw = _native.read_bvh(args.source)
    raw = scaled(raw, args.scale)
    if args.z_up:
        raw = turned(raw, Rotation.from_euler("x", 90, degrees=True))
    if args.fold:
        raw = folded(raw)
    values = np.array(raw.values)[::args.every]
    if args.frames:
        values = values[:args.frames]
    if args.decimals >= 0:
        values = np.round(values, args.decimals)
    offsets, ends = np.asarray(raw.offsets), np.asarray(raw.end_sites)
    if args.decimals >= 0:
        offsets, ends = np.round(offsets, args.decimals), np.round(ends, args.decimals)
    raw = raw.replaced(offsets=offsets, end_sites=ends, values=values, frame_time=raw.frame_time * args.every)
    _native.write_bvh(raw, args.output)


if __name__ == "__main__":
    main()
