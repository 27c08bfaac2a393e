"""Pose-bone basis locations for every frame of a clip, and the per-joint frames the bases need.

This module needs numpy only (no bpy), so its math is testable outside Blender; the rotations of the
bases come from the core (BoneBasisJob), the locations from here. Blender stores a pose
bone's animation relative to the bone's rest matrix: its armature-space pose matrix is

    P_j = P_parent * Rest_parent^-1 * Rest_j * Basis_j,

so for the joint's world rotation G_j (and G_rest_j at rest), bone rest orientation B_j and
D = G * G_rest^T the basis rotation is  B_j^T * D_parent^T * D_j * B_j , the conjugation Blender's
bundled BVH importer does per key. With the core's local transforms (T(t) * R(rest * pose)) the
parent terms cancel: D_parent^T * D_j = G_rest_j * pose_j * G_rest_j^T, so the basis needs only the
local pose and per-joint constants, no forward kinematics, and is done for all frames at once.
"""

import numpy as np


def bone_frames(bone_rest, rest_world_rotations):
    """M_j = B_j^T * G_rest_j (J, 3, 3): conjugating a local pose rotation by it gives the basis."""
    bone_rest = np.asarray(bone_rest, dtype=np.float64)
    return np.ascontiguousarray(np.swapaxes(bone_rest, -1, -2) @ np.asarray(rest_world_rotations, dtype=np.float64))


def basis_locations(parents, translations, rest_translations, rest_world_rotations, bone_rest, location_joints):
    """Basis locations (F, L, 3) of the L joints in `location_joints`:
    L_basis = B_j^T * G_rest_parent * (translation_j - rest_translation_j)."""
    parents = np.asarray(parents, dtype=np.int64)
    bone_rest = np.asarray(bone_rest, dtype=np.float64)
    rest_world_rotations = np.asarray(rest_world_rotations, dtype=np.float64)
    location_joints = [int(j) for j in location_joints]
    locations = np.zeros((np.shape(translations)[0], len(location_joints), 3))
    for column, jnt in enumerate(location_joints):
        par = parents[jnt]
        parent_rest = rest_world_rotations[par] if par >= 0 else np.eye(3)
        to_local = bone_rest[jnt].T @ parent_rest
        offset = np.asarray(translations[:, jnt], dtype=np.float64) - np.asarray(rest_translations[jnt])
        locations[:, column] = offset @ to_local.T
    return locations
