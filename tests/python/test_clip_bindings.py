"""Clip bindings: import (units, axes), arrays and forward kinematics, checked by hand on a fixture."""

import math

import numpy as np
import pytest

from conftest import fixture_path

SCALE = 0.001


def _rotation(q):
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def _rot_z(deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _rot_x(deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


@pytest.fixture
def raw(native):
    return native.read_bvh(fixture_path("two_joints.bvh"))


@pytest.fixture
def clip(native, raw):
    return native.import_clip(raw, unit_scale=SCALE)


def test_axis_conversion_takes_y_up_minus_z_forward_to_z_up_y_forward(clip):
    m = clip.axis_conversion
    assert m.shape == (3, 3)
    np.testing.assert_allclose(m @ m.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(m) == pytest.approx(1.0)
    np.testing.assert_allclose(m @ [0, 1, 0], [0, 0, 1], atol=1e-12)   # File up -> Z.
    np.testing.assert_allclose(m @ [0, 0, -1], [0, 1, 0], atol=1e-12)  # File forward -> Y.


def test_fields(clip, raw):
    assert clip.source.endswith("two_joints.bvh")
    assert clip.joint_names == ["Hips", "Chest"] and clip.joint_count == 2
    assert clip.parents == [-1, 0]
    assert clip.frame_count == 3 and clip.fps == pytest.approx(25.0)
    assert clip.unit_scale == SCALE and clip.unit_detected is False
    assert clip.has_end_site == [False, True]
    assert clip.raw is raw
    m = clip.axis_conversion
    np.testing.assert_allclose(clip.rest_translations, raw.offsets @ m.T * SCALE, atol=1e-12)
    np.testing.assert_allclose(clip.end_sites, raw.end_sites @ m.T * SCALE, atol=1e-12)
    np.testing.assert_allclose(clip.rest_rotations, [[1, 0, 0, 0]] * 2, atol=1e-12)


def test_motion_arrays(clip, raw):
    m = clip.axis_conversion
    t = clip.translations
    r = clip.rotations
    assert t.shape == (3, 2, 3) and r.shape == (3, 2, 4)
    # The root's position channels replace its offset; the child keeps its rest offset.
    np.testing.assert_allclose(t[:, 0], raw.values[:, :3] @ m.T * SCALE, atol=1e-12)
    np.testing.assert_allclose(t[:, 1], np.tile(clip.rest_translations[1], (3, 1)), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(r, axis=2), 1.0, atol=1e-12)
    for array in (t, r):
        with pytest.raises(ValueError):
            array[0, 0, 0] = 1.0
    assert clip.rotations is r  # Converted once, then cached.


def test_forward_kinematics_by_hand(clip):
    m = clip.axis_conversion
    expected_file = np.array([
        [[100, 200, 300], [100, 4200, 300]],
        [[400, 500, 600], (np.array([400, 500, 600]) + _rot_z(90) @ [0, 4000, 0])],
        [[0, 0, 0], [0, 4000, 0]],
    ], dtype=float)
    expected = expected_file @ m.T * SCALE
    positions = clip.model_positions()
    assert positions.shape == (3, 2, 3)
    np.testing.assert_allclose(positions, expected, atol=1e-9)

    pos, rot = clip.model_transforms()
    np.testing.assert_allclose(pos, positions, atol=1e-12)
    assert rot.shape == (3, 2, 4)
    np.testing.assert_allclose(np.linalg.norm(rot, axis=2), 1.0, atol=1e-12)
    # The end site of the chest on frame 2 (chest rotated 30 degrees about file X) is where the
    # world orientation puts it.
    tip = pos[2, 1] + _rotation(rot[2, 1]) @ clip.end_sites[1]
    tip_file = np.array([0, 4000, 0]) + _rot_x(30) @ [0, 1000, 0]
    np.testing.assert_allclose(tip, m @ tip_file * SCALE, atol=1e-9)


def test_arrays_outlive_the_clip(native, raw):
    clip = native.import_clip(raw, unit_scale=SCALE)
    translations = clip.translations
    expected = translations.copy()
    del clip
    np.testing.assert_array_equal(translations, expected)


def test_other_axes(native, raw):
    clip = native.import_clip(raw, SCALE, axis_forward="Y", axis_up="Z")
    np.testing.assert_allclose(clip.axis_conversion, np.eye(3), atol=1e-12)


def test_invalid_axes_raise(native, raw):
    with pytest.raises(native.Error):
        native.import_clip(raw, SCALE, axis_forward="Y", axis_up="Y")
    with pytest.raises(native.Error):
        native.import_clip(raw, SCALE, axis_forward="W", axis_up="Y")


def test_undetectable_unit_raises(native, raw):
    with pytest.raises(native.Error):
        native.import_clip(raw)


def test_role_presets(native):
    presets = native.role_presets()
    assert presets and all(isinstance(p, str) and p for p in presets)
    assert len(set(presets)) == len(presets)


def test_map_roles_shape_on_a_skeleton_without_legs(native):
    roles = native.map_roles(["Hips", "Chest"], [-1, 0])
    assert set(roles) >= {"preset", "pelvis", "spine", "neck", "head", "left", "right", "complete", "missing"}
    assert roles["complete"] is False and roles["missing"]
    for side in ("left", "right"):
        assert set(roles[side]) == {"hip", "knee", "ankle", "toe", "clavicle", "shoulder", "elbow", "wrist"}
        assert roles[side]["knee"] == -1


def test_map_roles_rejects_bad_input(native):
    with pytest.raises(native.Error, match="parents"):
        native.map_roles(["Hips", "Chest"], [-1])
    with pytest.raises(native.Error, match="parents\\[1\\]"):
        native.map_roles(["Hips", "Chest"], [-1, 1])
    with pytest.raises(native.Error, match="no_such_preset"):
        native.map_roles(["Hips", "Chest"], [-1, 0], "no_such_preset")


def test_shared_clip_import_and_roles(native, shared_walk):
    raw = native.read_bvh(shared_walk)
    clip = native.import_clip(raw)
    assert clip.unit_detected is True
    assert clip.unit_scale == pytest.approx(0.056444, rel=1e-6)
    assert clip.frame_count == raw.frame_count and clip.joint_count == raw.joint_count == 31
    positions = clip.model_positions()
    assert positions.shape == (clip.frame_count, 31, 3)
    np.testing.assert_allclose(clip.model_transforms()[0], positions, atol=1e-9)
    roles = native.map_roles(clip.joint_names, clip.parents)
    assert roles["complete"] is True, roles["missing"]
    assert roles["preset"] in native.role_presets()
    # Z is up: on a walking frame the head is well above both ankles.
    f = clip.frame_count // 2
    head, l_ankle, r_ankle = roles["head"], roles["left"]["ankle"], roles["right"]["ankle"]
    assert positions[f, head, 2] - max(positions[f, l_ankle, 2], positions[f, r_ankle, 2]) > 1.0
