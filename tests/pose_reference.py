"""Reference math the tests compare the add-on and the core with (not used by the add-on).

- ``forward_kinematics``: world positions and rotations of every frame from local T(t) * R(q), joint
  by joint, the plain loop the core's vectorised FK must agree with.
- ``basis_channels``: the numpy form of Blender's pose-bone basis for every frame (derivation in
  walktune/pose_channels.py); the native BoneBasisJob and the bake must agree with it.

Both the bpy-free tests and the tests inside Blender put tests/ on sys.path to import it.
"""

import numpy as np

from walktune.pose_channels import basis_locations
from walktune.rotations import quaternions_to_matrices


def forward_kinematics(parents, translations, rotations):
    """World positions (F, J, 3) and rotation matrices (F, J, 3, 3) from local translations (F, J, 3)
    and local rotations (F, J, 4), parents first."""
    frames, joints = np.shape(translations)[:2]
    local = quaternions_to_matrices(rotations)
    pos = np.empty((frames, joints, 3))
    rot = np.empty((frames, joints, 3, 3))
    for j, p in enumerate(parents):
        if p < 0:
            pos[:, j], rot[:, j] = translations[:, j], local[:, j]
        else:
            pos[:, j] = pos[:, p] + np.einsum("fab,fb->fa", rot[:, p], translations[:, j])
            rot[:, j] = rot[:, p] @ local[:, j]
    return pos, rot


def basis_channels(parents, translations, rotations, rest_translations, rest_world_rotations, bone_rest,
                   location_joints):
    """Basis rotations (F, J, 4 quaternions) of every bone and basis locations of some joints.

    translations (F, J, 3) and rotations (F, J, 4) are the joints' local pose (the core's Motion:
    local transform = T(translation) * R(rest_rotation * rotation)); rest_translations (J, 3) the
    local rest offsets, rest_world_rotations (J, 3, 3) the joints' world rest rotations, bone_rest
    (J, 3, 3) each bone's rest orientation (Bone.matrix_local). Returns (locations (F, L, 3) for the
    L joints in `location_joints`, rotations (F, J, 4)).

    With M_j = B_j^T * G_rest_j the world terms cancel (see the module docstring):
        R_basis = M_j * rotation_j * M_j^T,
        L_basis = B_j^T * G_rest_parent * (translation_j - rest_translation_j),
    so no forward kinematics is needed and every product is one per joint, not per frame.
    """
    parents = np.asarray(parents, dtype=np.int64)
    bone_rest = np.asarray(bone_rest, dtype=np.float64)
    rest_world_rotations = np.asarray(rest_world_rotations, dtype=np.float64)
    to_bone = np.swapaxes(bone_rest, -1, -2) @ rest_world_rotations             # M_j, (J, 3, 3)
    # Conjugating a quaternion by a rotation M keeps w and rotates the vector part by M, so
    # M * q * M^-1 is one 3x3 product per key instead of two quaternion products.
    rotations = np.asarray(rotations, dtype=np.float64)
    basis_q = np.empty_like(rotations)
    basis_q[..., 0] = rotations[..., 0]
    basis_q[..., 1:] = (rotations[..., None, 1:] @ np.swapaxes(to_bone, -1, -2)[None])[..., 0, :]

    locations = basis_locations(parents, translations, rest_translations, rest_world_rotations, bone_rest,
                                location_joints)
    return locations, basis_q
