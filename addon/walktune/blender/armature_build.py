"""Builds a Blender armature from an imported clip: one bone per joint, heads at the rest positions.

Bone tails follow Blender's bundled BVH importer (io_anim_bvh) so that the two importers give the
same armature: a bone points at its End Site, at its only child, or at the mean of its children; a
bone that would have no length is given one the way the bundled importer does it. Bones are also
oriented the same way: the bundled importer builds them with zero roll in the file's axes and then
rotates the whole armature by the axis conversion, so each bone here gets
conversion * (zero-roll matrix in file axes). With the same rest orientations, the quaternion
channels equal the bundled importer's too (Euler ones differ only where NATIVE picks another order).
"""

import bpy
import numpy as np
from mathutils import Matrix

from .. import rotations

# Rotation modes offered by the importer, as in the bundled importer. NATIVE keeps each joint's own
# channel order from the file.
ROTATION_MODES = ("QUATERNION", "NATIVE") + rotations.EULER_MODES


class BuiltArmature:
    """What the motion writer needs about an armature built from a clip, indexed by joint."""

    def __init__(self, obj, bone_names, bone_rest, rest_heads, rest_rotations, has_location,
                 rotation_modes):
        self.obj = obj
        self.bone_names = bone_names          # Blender may shorten or de-duplicate joint names.
        self.bone_rest = bone_rest            # (J, 3, 3) Bone.matrix_local rotations.
        self.rest_heads = rest_heads          # (J, 3) metres, armature space.
        self.rest_rotations = rest_rotations  # (J, 3, 3) joints' world rest rotations.
        self.has_location = has_location      # (J,) bool: the file animates this joint's position.
        self.rotation_modes = rotation_modes  # Blender rotation_mode of each pose bone.


def native_euler_mode(channel_names):
    """Blender Euler mode equal to a BVH joint's rotation channel order, e.g. Z Y X -> 'XYZ'.

    BVH composes rotations in listed order (R = R_first * R_second * R_third, the last applied to the
    child first); Blender names its modes by the axis applied first, so the order reverses.
    Joints without rotation channels get 'XYZ'.
    """
    axes = [c[0].upper() for c in channel_names if c.lower().endswith("rotation")]
    if len(axes) != 3 or sorted(axes) != ["X", "Y", "Z"]:
        return "XYZ"
    return "".join(reversed(axes))


def bone_tails(parents, heads, rest_rotations, has_end_site, end_sites, unit_scale, file_y):
    """Tail positions (J, 3), exactly as the bundled importer places them, and which bones it padded.

    The bundled importer decides in two passes, on vectors it calls "local" (a joint's offset, and
    for a bone with several children the mean of their offsets alone); its choices are reproduced
    as they are, so both importers build the same bones:
    1. A bone whose tail "local" minus head "local" is within a thousandth of a file unit gets a
       tenth of a unit along the file's +Y (CMU's hips).
    2. A bone still shorter than 1 mm continues its parent's offset (CMU's Spine1, hands), or
       points along +Y by the mean bone length when its parent has no offset or it is a root.
    `file_y` is the file's +Y axis in the armature's axes.
    """
    joint_count = len(parents)
    children = [[] for _ in range(joint_count)]
    for jnt, par in enumerate(parents):
        if par >= 0:
            children[par].append(jnt)
    offsets = np.array([heads[j] - heads[p] if p >= 0 else heads[j] for j, p in enumerate(parents)])
    tails = np.empty_like(heads)
    tails_local = np.empty_like(heads)
    for jnt in range(joint_count):
        if has_end_site[jnt]:
            end = rest_rotations[jnt] @ end_sites[jnt]
            tails[jnt] = heads[jnt] + end
            tails_local[jnt] = offsets[jnt] + end
        elif not children[jnt]:
            tails[jnt] = heads[jnt]
            tails_local[jnt] = offsets[jnt]
        elif len(children[jnt]) == 1:
            tails[jnt] = heads[children[jnt][0]]
            tails_local[jnt] = offsets[jnt] + offsets[children[jnt][0]]
        else:
            tails[jnt] = heads[children[jnt]].mean(axis=0)
            tails_local[jnt] = offsets[children[jnt]].mean(axis=0)
        if np.linalg.norm(tails_local[jnt] - offsets[jnt]) <= 0.001 * unit_scale:
            tails[jnt] = tails[jnt] + file_y * (unit_scale / 10.0)
            tails_local[jnt] = tails_local[jnt] + file_y * (unit_scale / 10.0)
    lengths = np.linalg.norm(offsets - tails_local, axis=1)
    nonzero = lengths[lengths > 0.0]
    mean_length = float(nonzero.mean()) if nonzero.size else 0.1
    padded = np.zeros(joint_count, dtype=bool)
    for jnt in range(joint_count):
        if np.linalg.norm(heads[jnt] - tails[jnt]) < 0.001:
            par = parents[jnt]
            parent_offset = offsets[par] - tails_local[par] if par >= 0 else np.zeros(3)
            if par >= 0 and np.linalg.norm(parent_offset) > 0.0:
                tails[jnt] = tails[jnt] - parent_offset
            else:
                tails[jnt] = tails[jnt] + file_y * mean_length
            padded[jnt] = True
    return tails, padded


def build_armature(context, name, clip, rotate_mode, created):
    """Creates the armature object for `clip` in the active collection and makes it active.

    Every datablock made is appended to `created` at once, so the caller can remove them all if a
    later step fails and leave the scene as it was.
    """
    if rotate_mode not in ROTATION_MODES:
        raise ValueError("unknown rotation mode %r (expected one of %s)" % (rotate_mode, ", ".join(ROTATION_MODES)))
    parents = [int(p) for p in clip.parents]
    raw = clip.raw
    unit_scale = float(clip.unit_scale)
    conversion = np.asarray(clip.axis_conversion, dtype=np.float64)
    heads, rest_rotations = rotations.rest_world(parents, clip.rest_translations, clip.rest_rotations)
    tails, padded = bone_tails(parents, heads, rest_rotations, list(clip.has_end_site),
                               np.asarray(clip.end_sites, dtype=np.float64), unit_scale,
                               conversion @ np.array([0.0, 1.0, 0.0]))
    has_location = np.array([any(c.lower().endswith("position") for c in chans) for chans in raw.channels])

    arm_data = bpy.data.armatures.new(name)
    created.append(arm_data)
    obj = bpy.data.objects.new(name, arm_data)
    created.append(obj)
    context.collection.objects.link(obj)

    if context.view_layer.objects.active is not None and context.view_layer.objects.active.mode != 'OBJECT':
        bpy.ops.object.mode_set(mode='OBJECT')
    for other in context.view_layer.objects.selected:
        other.select_set(False)
    obj.select_set(True)
    context.view_layer.objects.active = obj
    bpy.ops.object.mode_set(mode='EDIT')
    try:
        to_core = Matrix(conversion.tolist()).to_4x4()
        to_file = conversion.T
        edit_bones = arm_data.edit_bones
        bones = []
        for jnt, joint_name in enumerate(clip.joint_names):
            bone = edit_bones.new(joint_name)
            # Zero roll in the file's axes, then rotated into Z up like the bundled importer's
            # transform_apply, so rest orientations (and thus pose channels) agree with it.
            bone.head = (to_file @ heads[jnt]).tolist()
            bone.tail = (to_file @ tails[jnt]).tolist()
            bone.roll = 0.0
            bone.matrix = to_core @ bone.matrix
            bones.append(bone)
        for jnt, par in enumerate(parents):
            if par < 0:
                continue
            bones[jnt].parent = bones[par]
            # Connected bones draw as one chain; only when the child starts exactly at the parent's
            # tail and the file never moves the child.
            if (not has_location[jnt] and not padded[par]
                    and np.linalg.norm(tails[par] - heads[jnt]) <= 1e-6 * max(unit_scale, 1e-3)):
                bones[jnt].use_connect = True
        bone_names = [b.name for b in bones]
    finally:
        bpy.ops.object.mode_set(mode='OBJECT')

    bone_rest = np.array([np.array(arm_data.bones[n].matrix_local.to_3x3()) for n in bone_names])
    if rotate_mode == "NATIVE":
        modes = [native_euler_mode(chans) for chans in raw.channels]
    else:
        modes = [rotate_mode] * len(bone_names)
    pose_bones = obj.pose.bones
    for bone_name, mode in zip(bone_names, modes):
        pose_bones[bone_name].rotation_mode = mode
    return BuiltArmature(obj, bone_names, bone_rest, heads, rest_rotations, has_location, modes)
