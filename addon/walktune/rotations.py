"""Rotation and rest-pose FK math of the Python side, vectorised with numpy (no bpy, no core).

Quaternions are (..., 4) arrays w, x, y, z; matrices (..., 3, 3) act on column vectors. The core does
the per-frame work (FK, bone bases); this module holds what the Python side still computes itself:
conversions between quaternions, matrices, Euler angles and axis-angle for the keys Blender stores,
and the forward kinematics of a rest pose.
"""

import numpy as np

# Blender's Euler modes name the axes in the order they are applied: 'XYZ' is R = Rz * Ry * Rx.
EULER_MODES = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")


def quaternions_to_matrices(q):
    """(..., 4) unit quaternions w, x, y, z -> (..., 3, 3) rotation matrices."""
    q = np.asarray(q, dtype=np.float64)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    out = np.empty(q.shape[:-1] + (3, 3))
    out[..., 0, 0] = 1.0 - 2.0 * (y * y + z * z)
    out[..., 0, 1] = 2.0 * (x * y - w * z)
    out[..., 0, 2] = 2.0 * (x * z + w * y)
    out[..., 1, 0] = 2.0 * (x * y + w * z)
    out[..., 1, 1] = 1.0 - 2.0 * (x * x + z * z)
    out[..., 1, 2] = 2.0 * (y * z - w * x)
    out[..., 2, 0] = 2.0 * (x * z - w * y)
    out[..., 2, 1] = 2.0 * (y * z + w * x)
    out[..., 2, 2] = 1.0 - 2.0 * (x * x + y * y)
    return out


def matrices_to_quaternions(m):
    """(..., 3, 3) rotation matrices -> (..., 4) unit quaternions w, x, y, z (Shepperd's method).

    Each matrix picks the numerically best of the four formulas (largest diagonal term), so no
    branch loses precision near 180 degree rotations.
    """
    m = np.asarray(m, dtype=np.float64)
    flat = m.reshape(-1, 3, 3)
    n = flat.shape[0]
    q = np.empty((n, 4))
    m00, m11, m22 = flat[:, 0, 0], flat[:, 1, 1], flat[:, 2, 2]
    trace = m00 + m11 + m22
    choice = np.argmax(np.stack([trace, m00, m11, m22], axis=1), axis=1)

    sel = choice == 0
    if sel.any():
        f = flat[sel]
        s = 2.0 * np.sqrt(np.maximum(1.0 + trace[sel], 0.0))
        q[sel] = np.stack([0.25 * s, (f[:, 2, 1] - f[:, 1, 2]) / s, (f[:, 0, 2] - f[:, 2, 0]) / s,
                           (f[:, 1, 0] - f[:, 0, 1]) / s], axis=1)
    sel = choice == 1
    if sel.any():
        f = flat[sel]
        s = 2.0 * np.sqrt(np.maximum(1.0 + m00[sel] - m11[sel] - m22[sel], 0.0))
        q[sel] = np.stack([(f[:, 2, 1] - f[:, 1, 2]) / s, 0.25 * s, (f[:, 0, 1] + f[:, 1, 0]) / s,
                           (f[:, 0, 2] + f[:, 2, 0]) / s], axis=1)
    sel = choice == 2
    if sel.any():
        f = flat[sel]
        s = 2.0 * np.sqrt(np.maximum(1.0 + m11[sel] - m00[sel] - m22[sel], 0.0))
        q[sel] = np.stack([(f[:, 0, 2] - f[:, 2, 0]) / s, (f[:, 0, 1] + f[:, 1, 0]) / s, 0.25 * s,
                           (f[:, 1, 2] + f[:, 2, 1]) / s], axis=1)
    sel = choice == 3
    if sel.any():
        f = flat[sel]
        s = 2.0 * np.sqrt(np.maximum(1.0 + m22[sel] - m00[sel] - m11[sel], 0.0))
        q[sel] = np.stack([(f[:, 1, 0] - f[:, 0, 1]) / s, (f[:, 0, 2] + f[:, 2, 0]) / s,
                           (f[:, 1, 2] + f[:, 2, 1]) / s, 0.25 * s], axis=1)
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return q.reshape(m.shape[:-2] + (4,))


def continuous_quaternions(q):
    """Flips signs along axis 0 (frames) so consecutive quaternions lie in the same hemisphere.

    q and -q are the same rotation, but linear F-curve interpolation between them passes through
    zero; a running product of the sign changes makes the whole track continuous without a loop.
    """
    q = np.array(q, dtype=np.float64, copy=True)
    if q.shape[0] < 2:
        return q
    dots = np.einsum("f...k,f...k->f...", q[1:], q[:-1])
    flips = np.where(dots < 0.0, -1.0, 1.0)
    signs = np.concatenate([np.ones((1,) + flips.shape[1:]), np.cumprod(flips, axis=0)], axis=0)
    return q * signs[..., None]


def _euler_axes(mode):
    if mode not in EULER_MODES:
        raise ValueError("unknown Euler rotation mode %r (expected one of %s)" % (mode, ", ".join(EULER_MODES)))
    i, j, k = ("XYZ".index(c) for c in mode)
    # Even permutations of (0, 1, 2) keep the cyclic sign pattern; odd ones flip it.
    e = 1.0 if (i, j, k) in ((0, 1, 2), (1, 2, 0), (2, 0, 1)) else -1.0
    return i, j, k, e


def _eulers_from_elements(element, mode):
    """Euler angles from a function element(r, c) giving matrix entries (..., ) arrays."""
    i, j, k, e = _euler_axes(mode)
    m_ii, m_ji = element(i, i), element(j, i)
    cos_b = np.hypot(m_ii, m_ji)
    b = np.arctan2(-e * element(k, i), cos_b)
    a = np.arctan2(e * element(k, j), element(k, k))
    c = np.arctan2(e * m_ji, m_ii)
    # At gimbal lock the first and last axes coincide; put the whole turn on the first one.
    locked = cos_b < 1e-9
    if np.any(locked):
        a = np.where(locked, np.arctan2(-e * element(j, k), element(j, j)), a)
        c = np.where(locked, 0.0, c)
    out = np.empty(m_ii.shape + (3,))
    out[..., i] = a
    out[..., j] = b
    out[..., k] = c
    return _unwrap_frames(out)


def _unwrap_frames(angles):
    # np.unwrap, specialised: remove whole turns from each frame-to-frame step, and only for the
    # tracks that have such a jump at all (most do not).
    if angles.shape[0] < 2:
        return angles
    flat = angles.reshape(angles.shape[0], -1)
    steps = np.diff(flat, axis=0)
    tracks = np.flatnonzero((np.abs(steps) > np.pi).any(axis=0))
    if tracks.size:
        turns = np.round(steps[:, tracks] * (1.0 / (2.0 * np.pi)))
        flat[1:, tracks] -= (2.0 * np.pi) * np.cumsum(turns, axis=0)
    return angles


def matrices_to_eulers(m, mode):
    """(F, ..., 3, 3) rotation matrices -> (F, ..., 3) Euler angles (radians, stored x, y, z).

    `mode` is a Blender Euler mode ('XYZ' means X applied first: R = Rz * Ry * Rx). Tracks are
    unwrapped along axis 0 so that keys do not jump by 360 degrees between frames.
    """
    m = np.asarray(m, dtype=np.float64)
    return _eulers_from_elements(lambda r, c: m[..., r, c], mode)


def rest_world(parents, rest_translations, rest_rotations):
    """World rest heads (J, 3) and rest rotations (J, 3, 3) from local rest data (parents first)."""
    parents = list(parents)
    local_r = quaternions_to_matrices(rest_rotations)
    local_t = np.asarray(rest_translations, dtype=np.float64)
    heads = np.empty_like(local_t)
    rots = np.empty_like(local_r)
    for jnt, par in enumerate(parents):
        if par < 0:
            heads[jnt] = local_t[jnt]
            rots[jnt] = local_r[jnt]
        else:
            heads[jnt] = heads[par] + rots[par] @ local_t[jnt]
            rots[jnt] = rots[par] @ local_r[jnt]
    return heads, rots


def quaternion_rotate(q, v):
    """(..., 3) vectors v rotated by (..., 4) unit quaternions q (broadcasting)."""
    # v + 2 w (u x v) + 2 u x (u x v), u the vector part.
    q = np.asarray(q, dtype=np.float64)
    u = q[..., 1:]
    t = 2.0 * np.cross(u, v)
    return v + q[..., :1] * t + np.cross(u, t)


def quaternion_multiply(a, b):
    """Hamilton product a * b of (..., 4) quaternions w, x, y, z (broadcasting)."""
    aw, ax, ay, az = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    bw, bx, by, bz = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return np.stack([aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw], axis=-1)


def axis_angles(q):
    """(F, 4) continuous unit quaternions -> (F, 4) axis-angle (angle, x, y, z) as Blender stores it,
    continuous where q is."""
    q = np.asarray(q, dtype=np.float64)
    w = np.clip(q[:, 0], -1.0, 1.0)
    v = q[:, 1:]
    norm = np.linalg.norm(v, axis=1)
    angle = 2.0 * np.arctan2(norm, w)
    axis = np.zeros_like(v)
    axis[:, 1] = 1.0   # Blender's own axis for a zero rotation (0, 0, 1, 0).
    moving = norm > 1e-12
    axis[moving] = v[moving] / norm[moving, None]
    return np.concatenate([angle[:, None], axis], axis=1)
