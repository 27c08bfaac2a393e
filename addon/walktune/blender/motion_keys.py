"""Turns a clip's motion into pose-bone keys on a built armature: one Action, every frame keyed.

All channels are computed for all frames at once from the core's local pose (rotations by the
native BoneBasisJob, locations with numpy in pose_channels), then written curve by curve in bulk
(fcurves); nothing here loops over frames.
"""

import bpy
import numpy as np

from .. import pose_channels
from . import fcurves


def key_times(frame_count, frame_start, time_scale=1.0):
    """Scene frame of each clip frame: clip frame i lands on frame_start + i * time_scale."""
    return float(frame_start) + np.arange(frame_count, dtype=np.float64) * float(time_scale)


def write_motion(built, clip, action_name, times, created, still_channels_one_key=False):
    """Keys every joint of `clip` on `built.obj` at scene frames `times` in a new Action.

    Location is keyed only for joints the file animates the position of (as the bundled importer
    does); rotation for every joint, in the pose bone's rotation mode. The Action is appended to
    `created` as soon as it exists. With `still_channels_one_key`, a channel whose keys would all be
    the same value gets one key (an F-curve holds its only key's value on every frame).
    """
    translations = np.asarray(clip.translations, dtype=np.float64)
    frame_count = translations.shape[0]
    if len(times) != frame_count:
        raise ValueError("%d key times for a clip of %d frames" % (len(times), frame_count))
    location_joints = np.flatnonzero(built.has_location)
    basis_loc = pose_channels.basis_locations(
        clip.parents, translations, clip.rest_translations, built.rest_rotations, built.bone_rest,
        location_joints)

    writer = fcurves.ActionWriter(built.obj, action_name)
    created.append(writer.action)
    # The rotations of every bone on every frame are the importer's hot loop: the core computes them
    # (the same math as tests/pose_reference.py's basis_channels, which tests compare).
    from ..native import _native

    to_bone = pose_channels.bone_frames(built.bone_rest, built.rest_rotations)
    basis = _native.bone_basis(clip.rotations, to_bone, list(built.rotation_modes))
    rotation_of = {}
    for jnt, mode in enumerate(built.rotation_modes):
        if mode == "QUATERNION":
            rotation_of[jnt] = ("rotation_quaternion", basis[:, jnt, :])
        else:
            rotation_of[jnt] = ("rotation_euler", basis[:, jnt, :3])
    location_of = {jnt: column for column, jnt in enumerate(location_joints)}

    for jnt, bone_name in enumerate(built.bone_names):
        prefix = 'pose.bones["%s"].' % bpy.utils.escape_identifier(bone_name)
        group = bone_name
        if jnt in location_of:
            writer.add_curves(prefix + "location", times, basis_loc[:, location_of[jnt]], group,
                              collapse_constant=still_channels_one_key)
        prop, values = rotation_of[jnt]
        writer.add_curves(prefix + prop, times, values, group, collapse_constant=still_channels_one_key)
    return writer.action
