"""Re-express a BVH clip in another studio's layout, keeping the same world motion (test support).

The clip is read and imported with walktune (its reader, units and axes, forward kinematics); this
module then chooses new joint frames, names, channels, units and axes and writes the BVH text itself.
Every joint's world frame is turned by a rotation R_j of the layout's choosing (W''_j = W_j R_j), so
the zero-rotation pose of the written file is whatever the layout wants (folded, T-pose, A-pose)
while every joint's world position on every frame stays where it was (`max_position_difference`
checks it by FK). Layouts (LAYOUTS):

- ``studio``: a static placeholder root ``joint_Root`` above ``Hips``; every joint 6 channels
  ``Xposition Yposition Zposition Zrotation Xrotation Yrotation`` whose positions restate the
  OFFSET; every bone along its parent's local +X in the zero-rotation pose (folded); centimetres,
  Y up; names ``Hips``, ``Spine``, ``Chest``, ``Neck``, ``Head``, ``UpperLeg_L`` ...
- ``mixamo``: ``mixamorig:`` names, centimetres, Y up, T-pose rest (arms out, legs down, trunk up).
- ``zup``: a game engine's axes, X forward and Z up, metres; rest as in the source.
- ``apose``: centimetres, Y up, arms 45 degrees down at rest.

The same joint-frame turn on a RawClip that keeps the file's own joints, channels and orders
(vectorised, for every shared clip in every unit): ``scaled`` multiplies every length (OFFSETs, end
sites, position channels); ``turned`` turns the whole clip (Y up to Z up: ``Y_UP_TO_Z_UP``);
``folded`` turns each joint's rest frame R_j so that its first bone lies along +X in it, storing the
same world motion as q''_j = R_p^-1 q_j R_j and t''_j = R_p^-1 t_j (end sites R_j^-1 e_j). They
return a RawClip (RawClip.replaced) for walktune's BVH writer. Run as a script, the module writes
such a copy of a file (the fixtures in tests/data/bvh/layouts/ are made so):

    PYTHONPATH=addon /usr/bin/python3 tests/support/bvh_layouts.py SOURCE.bvh OUT.bvh --scale 5.6444 --z-up --fold

Only numpy and walktune are needed, so the bpy-free tests and the Blender tests share it.
"""

import math

import numpy as np

from walktune.native import _native
from walktune.rotations import matrices_to_eulers, quaternions_to_matrices

LAYOUTS = ("studio", "mixamo", "zup", "apose")

# How each layout's file is imported: metres per unit, forward axis, up axis.
IMPORT_OPTIONS = {
    "studio": (0.01, "-Z", "Y"),
    "mixamo": (0.01, "-Z", "Y"),
    "zup": (1.0, "X", "Z"),
    "apose": (0.01, "-Z", "Y"),
}

_STUDIO_NAMES = {"pelvis": "Hips", "head": "Head", "hip": "UpperLeg", "knee": "LowerLeg", "ankle": "Foot",
                 "toe": "Toes", "clavicle": "Shoulder", "shoulder": "UpperArm", "elbow": "LowerArm",
                 "wrist": "Hand"}
_MIXAMO_NAMES = {"pelvis": "Hips", "head": "Head", "hip": "UpLeg", "knee": "Leg", "ankle": "Foot",
                 "toe": "ToeBase", "clavicle": "Shoulder", "shoulder": "Arm", "elbow": "ForeArm",
                 "wrist": "Hand"}
_LIMB_ROLES = ("hip", "knee", "ankle", "toe", "clavicle", "shoulder", "elbow", "wrist")
_STUDIO_CHANNELS = ("Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation")


def axis_conversion(axis_forward, axis_up):
    """Rotation taking file axes to walktune's core axes (forward -> +Y, up -> +Z)."""
    def unit(name):
        v = np.zeros(3)
        v["XYZ".index(name[-1])] = -1.0 if name.startswith("-") else 1.0
        return v
    f, u = unit(axis_forward), unit(axis_up)
    r = np.cross(f, u)
    return np.outer([0, 1, 0], f) + np.outer([0, 0, 1], u) + np.outer([1, 0, 0], r)


def _from_two_vectors(a, b):
    """The minimal rotation matrix taking direction a to direction b."""
    a = a / np.linalg.norm(a)
    b = b / np.linalg.norm(b)
    v = np.cross(a, b)
    c = float(np.dot(a, b))
    if c < -1.0 + 1e-12:  # Opposite: half a turn about any axis normal to a.
        axis = np.cross(a, [1.0, 0.0, 0.0])
        if np.linalg.norm(axis) < 1e-6:
            axis = np.cross(a, [0.0, 1.0, 0.0])
        axis /= np.linalg.norm(axis)
        return 2.0 * np.outer(axis, axis) - np.eye(3)
    vx = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + vx + vx @ vx / (1.0 + c)


def _axis_rotations(axis, radians):
    """(F, 3, 3) rotations by `radians` (F,) about the axis named 'X', 'Y' or 'Z'."""
    i = "XYZ".index(axis)
    j, k = (i + 1) % 3, (i + 2) % 3
    c, s = np.cos(radians), np.sin(radians)
    out = np.zeros(radians.shape + (3, 3))
    out[..., i, i] = 1.0
    out[..., j, j] = c
    out[..., k, k] = c
    out[..., k, j] = s
    out[..., j, k] = -s
    return out


def _eulers_to_matrices(degrees, order):
    """(F, 3) BVH angles in channel order `order` (e.g. 'ZYX') -> (F, 3, 3): R = R_1 R_2 R_3."""
    radians = np.radians(np.asarray(degrees, dtype=float))
    out = _axis_rotations(order[0], radians[:, 0])
    for k in (1, 2):
        out = out @ _axis_rotations(order[k], radians[:, k])
    return out


def _matrices_to_eulers(m, order):
    """(F, ..., 3, 3) -> (F, ..., 3) BVH angles in degrees in channel order `order`, continuous over
    frames. Blender names the same composition by the axis applied first, so its mode is reversed."""
    xyz = matrices_to_eulers(m, order[::-1])
    return np.degrees(np.stack([xyz[..., "XYZ".index(a)] for a in order], axis=-1))


def _role_names(roles, names, table, spine_names, prefix):
    """New joint names: roles get the layout's names, other joints keep theirs (with the prefix)."""
    out = [prefix + n for n in names]

    def put(joint, name):
        if joint is not None and joint >= 0:
            out[joint] = prefix + name
    put(roles["pelvis"], table["pelvis"])
    put(roles["head"], table["head"])
    for k, joint in enumerate(roles["spine"]):
        put(joint, spine_names(k, len(roles["spine"])))
    for k, joint in enumerate(roles["neck"]):
        put(joint, "Neck" if k == 0 else "Neck%d" % k)
    return out


def _studio_names(roles, names):
    def spine(k, n):
        return "Spine" if k == 0 else "Chest" if k == n - 1 else "Spine%d" % k
    out = _role_names(roles, names, _STUDIO_NAMES, spine, "")
    for side, suffix in (("left", "_L"), ("right", "_R")):
        for role in _LIMB_ROLES:
            j = roles[side][role]
            if j >= 0:
                out[j] = _STUDIO_NAMES[role] + suffix
    return out


def _mixamo_names(roles, names):
    def spine(k, n):
        return "Spine" if k == 0 else "Spine%d" % k
    out = _role_names(roles, names, _MIXAMO_NAMES, spine, "mixamorig:")
    for side, word in (("left", "Left"), ("right", "Right")):
        for role in _LIMB_ROLES:
            j = roles[side][role]
            if j >= 0:
                out[j] = "mixamorig:" + word + _MIXAMO_NAMES[role]
    return out


class _Source:
    """The source clip in core space: rest offsets, world positions and rotations per frame."""

    def __init__(self, path, unit_scale, axis_forward, axis_up):
        raw = _native.read_bvh(path)
        self.raw = raw
        self.clip = _native.import_clip(raw, unit_scale, axis_forward, axis_up)
        self.names = list(self.clip.joint_names)
        self.parents = list(self.clip.parents)
        self.roles = _native.map_roles(self.names, self.parents)
        if not self.roles["complete"]:
            raise ValueError("%s: roles are incomplete (%s)" % (path, ", ".join(self.roles["missing"])))
        positions, rotations = self.clip.model_transforms()
        self.P = positions                                            # (F, J, 3) metres
        self.W = quaternions_to_matrices(rotations)                   # (F, J, 3, 3)
        self.offsets = np.array(self.clip.rest_translations)          # Core rest offsets (identity rests).
        self.end_sites = np.array(self.clip.end_sites)
        self.has_end = list(self.clip.has_end_site)
        self.fps = self.clip.fps

    def first_child_vector(self, j):
        """Core rest vector from j to its first child clear of it (else its end site), or None."""
        for c in range(j + 1, len(self.parents)):
            if self.parents[c] == j and np.linalg.norm(self.offsets[c]) > 1e-6:
                return self.offsets[c]
        if self.has_end[j] and np.linalg.norm(self.end_sites[j]) > 1e-6:
            return self.end_sites[j]
        return None

    def rest_left(self):
        """The character's left in the rest pose (right hip to left hip, horizontal), core axes."""
        pos = np.zeros((len(self.parents), 3))
        for j, p in enumerate(self.parents):
            pos[j] = self.offsets[j] + (pos[p] if p >= 0 else 0.0)
        left = pos[self.roles["left"]["hip"]] - pos[self.roles["right"]["hip"]]
        left[2] = 0.0
        if np.linalg.norm(left) < 1e-6:
            # A folded or lying rest: the layouts that point limbs sideways have no side to point to.
            raise ValueError("%s: the hips are not side by side in the rest pose; re-express this file "
                             "in the studio or zup layout" % self.clip.source)
        return left / np.linalg.norm(left)


def _rest_directions(source, layout, to_file):
    """Per joint, the file-axes direction its first bone takes in the layout's zero pose (or None)."""
    n = len(source.parents)
    roles = source.roles
    if layout == "studio":
        return [np.array([1.0, 0.0, 0.0])] * n
    if layout == "zup":
        return [None] * n
    up = to_file @ np.array([0.0, 0.0, 1.0])
    out = [None] * n
    for j in roles["spine"] + roles["neck"] + [roles["pelvis"]]:
        out[j] = up
    for side, sign in (("left", 1.0), ("right", -1.0)):
        limb = roles[side]
        for role in ("hip", "knee"):
            out[limb[role]] = -up
        lateral = to_file @ (sign * source.rest_left())
        arm = lateral if layout == "mixamo" else (lateral - up) / math.sqrt(2.0)
        for role in ("shoulder", "elbow", "wrist"):
            out[limb[role]] = arm
    return out


def reexpress(path, layout, out_path, unit_scale=0.0, axis_forward="-Z", axis_up="Y"):
    """Writes `path`'s motion to `out_path` in `layout` (one of LAYOUTS). Returns the new joint names in
    the order of the source's joints (the studio layout's placeholder root comes first in the file)."""
    if layout not in LAYOUTS:
        raise ValueError("unknown layout %r; expected one of %s" % (layout, ", ".join(LAYOUTS)))
    src = _Source(path, unit_scale, axis_forward, axis_up)
    metres, file_forward, file_up = IMPORT_OPTIONS[layout]
    to_file = axis_conversion(file_forward, file_up).T   # Core -> target file axes (a rotation).
    n = len(src.parents)
    directions = _rest_directions(src, layout, to_file)

    # R_j (in target file axes): takes the layout's rest direction onto the joint's own first bone.
    R = np.repeat(np.eye(3)[None], n, axis=0)
    for j in range(n):
        bone = src.first_child_vector(j)
        if directions[j] is not None and bone is not None:
            R[j] = _from_two_vectors(directions[j], to_file @ bone)

    names = {"studio": _studio_names, "mixamo": _mixamo_names}.get(
        layout, lambda roles, names: list(names))(src.roles, src.names)
    placeholder = layout == "studio"
    frames = src.P.shape[0]
    scale = 1.0 / metres

    # World frames in target file axes: W''_j = C^T W_j C R_j, positions C^T P / metres.
    Wf = np.einsum("ab,fjbc,cd,jde->fjae", to_file, src.W, to_file.T, R)
    Pf = np.einsum("ab,fjb->fja", to_file, src.P) * scale
    offsets = np.array([R[src.parents[j]].T @ (to_file @ src.offsets[j]) * scale if src.parents[j] >= 0
                        else to_file @ src.offsets[j] * scale for j in range(n)])
    end_sites = np.array([R[j].T @ (to_file @ src.end_sites[j]) * scale for j in range(n)])

    parent_frames = np.stack([Wf[:, p] if p >= 0 else np.repeat(np.eye(3)[None], frames, axis=0)
                              for p in src.parents], axis=1)
    local = np.einsum("fjba,fjbc->fjac", parent_frames, Wf)        # W''_p^T W''_j
    angles = _matrices_to_eulers(local, "ZXY")                     # (F, J, 3): z, x, y
    rows = []
    for f in range(frames):
        row = [0.0] * 6 if placeholder else []
        for j in range(n):
            if src.parents[j] < 0:
                row += list(Pf[f, j])
            elif placeholder:
                row += list(offsets[j])
            row += list(angles[f, j])
        rows.append(row)

    lines = ["HIERARCHY"]

    def channels_of(j):
        if placeholder or src.parents[j] < 0:
            return _STUDIO_CHANNELS
        return _STUDIO_CHANNELS[3:]

    def emit(j, depth):
        pad = "\t" * depth
        kind = "ROOT" if depth == 0 else "JOINT"
        lines.append("%s%s %s" % (pad, kind, names[j]))
        lines.append(pad + "{")
        o = offsets[j]
        lines.append("%s\tOFFSET %.9f %.9f %.9f" % (pad, o[0], o[1], o[2]))
        ch = channels_of(j)
        lines.append("%s\tCHANNELS %d %s" % (pad, len(ch), " ".join(ch)))
        children = [c for c in range(j + 1, n) if src.parents[c] == j]
        for c in children:
            emit(c, depth + 1)
        if src.has_end[j]:
            e = end_sites[j]
            lines.extend(["%s\tEnd Site" % pad, pad + "\t{", "%s\t\tOFFSET %.9f %.9f %.9f" % (pad, e[0], e[1], e[2]),
                          pad + "\t}"])
        lines.append(pad + "}")

    if placeholder:
        lines += ["ROOT joint_Root", "{", "\tOFFSET 0.000000 0.000000 0.000000",
                  "\tCHANNELS 6 " + " ".join(_STUDIO_CHANNELS)]
    for root in [j for j in range(n) if src.parents[j] < 0]:
        if placeholder:
            _emit_shifted(emit, root, lines)
        else:
            emit(root, 0)
    if placeholder:
        lines.append("}")
    lines.append("MOTION")
    lines.append("Frames: %d" % frames)
    lines.append("Frame Time: %.9f" % (1.0 / src.fps))
    for row in rows:
        lines.append(" ".join("%.9f" % v for v in row))
    with open(out_path, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    return names


def _emit_shifted(emit, root, lines):
    # The source root becomes a JOINT one level below the placeholder.
    start = len(lines)
    emit(root, 0)
    for k in range(start, len(lines)):
        lines[k] = "\t" + lines[k]
    lines[start] = lines[start].replace("ROOT ", "JOINT ", 1)


def import_options(layout):
    """(unit_scale, axis_forward, axis_up) to import a file of `layout` with."""
    return IMPORT_OPTIONS[layout]


def max_position_difference(original_path, original_options, layout_path, layout):
    """Largest distance (metres) between the world positions of the same joints on every frame of two
    files: the original (imported with `original_options`) and its re-expression in `layout`."""
    a = _native.import_clip(_native.read_bvh(original_path), *original_options)
    b = _native.import_clip(_native.read_bvh(layout_path), *IMPORT_OPTIONS[layout])
    pa, pb = a.model_positions(), b.model_positions()
    shift = pb.shape[1] - pa.shape[1]
    return float(np.max(np.linalg.norm(pa - pb[:, shift:], axis=2)))


# RawClip transforms: the file's own joints, channels and channel orders, other lengths and frames.

_POSITION_AXIS = {"Xposition": 0, "Yposition": 1, "Zposition": 2}

# Turns a Y-up file into a Z-up one (a quarter turn about X): its -Z forward becomes +Y.
Y_UP_TO_Z_UP = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


def _columns(raw, j):
    """(position columns by axis, rotation columns, rotation channel order such as 'ZYX') of joint j."""
    first = raw.first_channels[j]
    position = {}
    rotation, order = [], ""
    for k, name in enumerate(raw.channels[j]):
        if name in _POSITION_AXIS:
            position[_POSITION_AXIS[name]] = first + k
        else:
            rotation.append(first + k)
            order += name[0]
    return position, rotation, order


def scaled(raw, factor):
    """Every length (OFFSETs, end sites, position channels) multiplied by `factor`."""
    values = np.array(raw.values, dtype=float)
    for j in range(raw.joint_count):
        for column in _columns(raw, j)[0].values():
            values[:, column] *= factor
    return raw.replaced(offsets=np.asarray(raw.offsets) * factor, end_sites=np.asarray(raw.end_sites) * factor,
                        values=values)


def turned(raw, rotation):
    """The whole clip turned by the 3x3 `rotation` C (e.g. Y_UP_TO_Z_UP): every offset, end site and
    position by it, every local rotation conjugated by it (q' = C q C^-1)."""
    c = np.asarray(rotation, dtype=float)
    values = np.array(raw.values, dtype=float)
    for j in range(raw.joint_count):
        position, rotation_columns, order = _columns(raw, j)
        if len(position) == 3:
            cols = [position[a] for a in range(3)]
            values[:, cols] = values[:, cols] @ c.T
        if len(rotation_columns) == 3:
            q = _eulers_to_matrices(values[:, rotation_columns], order)
            values[:, rotation_columns] = _matrices_to_eulers(c @ q @ c.T, order)
    return raw.replaced(offsets=np.asarray(raw.offsets, dtype=float) @ c.T,
                        end_sites=np.asarray(raw.end_sites, dtype=float) @ c.T, values=values)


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
            rest.append(np.eye(3))
            continue
        rest.append(_from_two_vectors(np.array([1.0, 0.0, 0.0]), bone))
    values = np.array(raw.values, dtype=float)
    new_offsets = offsets.copy()
    new_ends = ends.copy()
    for j in range(count):
        parent_rest = rest[parents[j]] if parents[j] >= 0 else np.eye(3)
        new_offsets[j] = parent_rest.T @ offsets[j]
        new_ends[j] = rest[j].T @ ends[j]
        position, rotation, order = _columns(raw, j)
        if len(position) == 3:
            cols = [position[a] for a in range(3)]
            values[:, cols] = values[:, cols] @ parent_rest
        if len(rotation) == 3:
            q = _eulers_to_matrices(values[:, rotation], order)
            values[:, rotation] = _matrices_to_eulers(parent_rest.T @ q @ rest[j], order)
        elif rotation:
            raise ValueError("joint %s has %d rotation channels; folding needs 3" % (raw.joint_names[j], len(rotation)))
    return raw.replaced(offsets=new_offsets, end_sites=new_ends, values=values)


def main(argv=None):
    """Writes a scaled, turned or folded copy of a BVH file (the fixtures are made with this)."""
    import argparse

    parser = argparse.ArgumentParser(description="Write a BVH file's motion scaled, turned to Z up or with "
                                                 "its rest pose folded, in the file's own joints and channels.")
    parser.add_argument("source")
    parser.add_argument("output")
    parser.add_argument("--scale", type=float, default=1.0, help="multiply every length by this")
    parser.add_argument("--z-up", action="store_true", help="turn the clip from Y up to Z up")
    parser.add_argument("--fold", action="store_true", help="fold the rest pose (bones along +X)")
    parser.add_argument("--every", type=int, default=1, help="keep every n-th frame")
    parser.add_argument("--frames", type=int, default=0, help="keep at most this many frames (0: all)")
    parser.add_argument("--decimals", type=int, default=-1, help="round the motion values (-1: exact)")
    args = parser.parse_args(argv)

    raw = _native.read_bvh(args.source)
    raw = scaled(raw, args.scale)
    if args.z_up:
        raw = turned(raw, Y_UP_TO_Z_UP)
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
