"""The native bone-basis job against the numpy reference in tests/pose_reference.py."""

import numpy as np
import pytest

from walktune.native import _native
from walktune.pose_channels import bone_frames
from walktune.rotations import (continuous_quaternions, matrices_to_eulers, quaternion_multiply,
                                quaternions_to_matrices)

from pose_reference import basis_channels


def _random_rotations(rng, shape):
    q = rng.normal(size=shape + (4,))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


@pytest.mark.parametrize("mode", ["QUATERNION", "XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"])
def test_native_basis_matches_numpy_reference(mode):
    rng = np.random.default_rng(7)
    frames, joints = 50, 5
    # Smoothly varying poses (random walk) so that unwrapping and hemisphere flips both matter.
    steps = _random_rotations(rng, (frames, joints)) * 0.05
    steps[..., 0] = 1.0
    steps /= np.linalg.norm(steps, axis=-1, keepdims=True)
    rotations = np.empty_like(steps)
    rotations[0] = _random_rotations(rng, (joints,))
    for f in range(1, frames):
        rotations[f] = quaternion_multiply(rotations[f - 1], steps[f])
    rotations[1::7] *= -1.0  # Same rotations, other sign: the keys must still be continuous.
    bone_rest = quaternions_to_matrices(_random_rotations(rng, (joints,)))
    rest_world = quaternions_to_matrices(_random_rotations(rng, (joints,)))
    to_bone = bone_frames(bone_rest, rest_world)

    native = _native.bone_basis(rotations, to_bone, [mode] * joints)
    assert native.shape == (frames, joints, 4) and native.dtype == np.float32

    _, basis_q = basis_channels([-1] * joints, np.zeros((frames, joints, 3)), rotations,
                                np.zeros((joints, 3)), rest_world, bone_rest, [])
    if mode == "QUATERNION":
        expected = continuous_quaternions(basis_q)
        np.testing.assert_allclose(native, expected, atol=2e-6)
    else:
        expected = matrices_to_eulers(quaternions_to_matrices(basis_q), mode)
        np.testing.assert_allclose(native[..., :3], expected, atol=2e-5)
        assert np.all(native[..., 3] == 0.0)


def test_bad_arguments_raise_the_native_error():
    with pytest.raises(_native.Error, match="rotation mode"):
        _native.bone_basis(np.array([[[1.0, 0, 0, 0]]]), np.eye(3)[None], ["XYZW"])
    with pytest.raises(_native.Error, match="one rotation mode per joint"):
        _native.bone_basis(np.array([[[1.0, 0, 0, 0]]]), np.eye(3)[None], [])
    with pytest.raises(_native.Error, match="to_bone"):
        _native.bone_basis(np.array([[[1.0, 0, 0, 0]]]), np.eye(3), ["XYZ"])
