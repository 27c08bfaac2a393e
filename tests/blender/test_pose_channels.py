"""The numpy rotation and pose math against mathutils and Blender's bone formula."""

import numpy as np
import pytest
from mathutils import Euler, Quaternion

from pose_reference import basis_channels, forward_kinematics
from walktune import rotations


def _random_rotations(count, seed=3):
    rng = np.random.default_rng(seed)
    q = rng.normal(size=(count, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def test_quaternion_matrix_round_trip_matches_mathutils():
    q = _random_rotations(50)
    m = rotations.quaternions_to_matrices(q)
    for qi, mi in zip(q, m):
        np.testing.assert_allclose(mi, np.array(Quaternion(qi).to_matrix()), atol=1e-6)
    back = rotations.matrices_to_quaternions(m)
    np.testing.assert_allclose(np.abs(np.einsum("ik,ik->i", back, q)), 1.0, atol=1e-12)


@pytest.mark.parametrize("mode", rotations.EULER_MODES)
def test_euler_angles_rebuild_the_matrix_in_blender_convention(mode):
    m = rotations.quaternions_to_matrices(_random_rotations(200))
    angles = rotations.matrices_to_eulers(m[:, None], mode)[:, 0]
    for a, mi in zip(angles, m):
        np.testing.assert_allclose(np.array(Euler(a, mode).to_matrix()), mi, atol=1e-5)


def test_euler_tracks_are_unwrapped():
    yaw = np.linspace(0.0, 6 * np.pi, 100)
    m = np.array([np.array(Euler((0.0, 0.0, a), 'XYZ').to_matrix()) for a in yaw])
    angles = rotations.matrices_to_eulers(m, 'XYZ')
    np.testing.assert_allclose(angles[:, 2], yaw, atol=1e-5)


def test_continuous_quaternions_stay_in_one_hemisphere():
    q = _random_rotations(100)
    q[1::2] *= -1.0
    c = rotations.continuous_quaternions(q[:, None])[:, 0]
    assert np.all(np.abs(np.abs(np.einsum("ik,ik->i", c, q)) - 1.0) < 1e-12)
    # Consecutive random rotations still jump, but never by the sign alone.
    flipped = np.einsum("ik,ik->i", c[1:], c[:-1]) < 0
    assert not flipped.any()


@pytest.mark.parametrize("with_rest_rotations", [False, True])
def test_basis_reproduces_the_world_pose_through_blenders_bone_formula(with_rest_rotations):
    rng = np.random.default_rng(7)
    parents = [-1, 0, 1, 1, 3]
    joints, frames = len(parents), 5
    rest_t = rng.normal(size=(joints, 3))
    rest_q = _random_rotations(joints, seed=11) if with_rest_rotations else np.tile([1.0, 0, 0, 0], (joints, 1))
    pose_q = _random_rotations(frames * joints, seed=12).reshape(frames, joints, 4)
    translations = np.repeat(rest_t[None], frames, axis=0)
    moving = [0, 3]  # Joints with position channels.
    translations[:, moving] += rng.normal(size=(frames, len(moving), 3))
    local_q = rotations.quaternion_multiply(rest_q[None], pose_q)
    world_pos, world_rot = forward_kinematics(parents, translations, local_q)
    rest_heads, rest_rot = rotations.rest_world(parents, rest_t, rest_q)
    bone = rotations.quaternions_to_matrices(_random_rotations(joints, seed=13))  # Any bone rolls.

    locations, basis_q = basis_channels(parents, translations, pose_q, rest_t, rest_rot, bone, moving)
    basis_rot = rotations.quaternions_to_matrices(basis_q)

    def rest4(j):
        m = np.eye(4)
        m[:3, :3], m[:3, 3] = bone[j], rest_heads[j]
        return m

    for f in range(frames):
        pose = {}
        for j, p in enumerate(parents):
            basis = np.eye(4)
            basis[:3, :3] = basis_rot[f, j]
            if j in moving:
                basis[:3, 3] = locations[f, moving.index(j)]
            parent_part = pose[p] @ np.linalg.inv(rest4(p)) if p >= 0 else np.eye(4)
            pose[j] = parent_part @ rest4(j) @ basis
            np.testing.assert_allclose(pose[j][:3, 3], world_pos[f, j], atol=1e-9)
            expected = world_rot[f, j] @ rest_rot[j].T @ bone[j]
            np.testing.assert_allclose(pose[j][:3, :3], expected, atol=1e-9)
