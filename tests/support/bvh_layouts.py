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

Only numpy and walktune are needed, so the bpy-free tests and the Blender tests share it.
"""

import math

import numpy as np

from walktune.native import _native
from walktune.rotations import quaternions_to_matrices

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


def _euler_zxy_deg(m):
    """Angles (z, x, y) in degrees with m = Rz(z) Rx(x) Ry(y), BVH 'Zrotation Xrotation Yrotation'."""
    sx = max(-1.0, min(1.0, m[2, 1]))
    x = math.asin(sx)
    if math.cos(x) > 1e-9:
        z = math.atan2(-m[0, 1], m[1, 1])
        y = math.atan2(-m[2, 0], m[2, 2])
    else:  # Gimbal lock: z and y turn about the same axis; put it all in z.
        z = math.atan2(m[1, 0], m[0, 0])
        y = 0.0
    return math.degrees(z), math.degrees(x), math.degrees(y)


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

    rows = []
    for f in range(frames):
        row = [0.0] * 6 if placeholder else []
        for j in range(n):
            p = src.parents[j]
            local = Wf[f, j] if p < 0 else Wf[f, p].T @ Wf[f, j]
            z, x, y = _euler_zxy_deg(local)
            if p < 0:
                position = Pf[f, j]
            elif placeholder:
                position = offsets[j]
            else:
                position = None
            if position is not None:
                row += [position[0], position[1], position[2]]
            row += [z, x, y]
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
