"""The skeleton of an existing armature as the core sees it: a rest Clip, joint -> bone, joint roles.

The walk procedure runs on the rig's own skeleton (see walk_bake), so the Clip built here must be
such that a joint's pose is exactly its bone's basis: each joint's local rest rotation is its bone's
rest orientation relative to its parent bone (``parent.matrix_local^-1 * bone.matrix_local``) and
its local rest translation is the bone's head in the parent bone's frame. Armature space is taken as
metres, and the rig object's own transform maps the walk into the scene (which is why its scale must
be uniform: a non-uniform one would skew the walk's steps).

Generated Rigify rigs are walked on their ORG- bones and keyed on their controls; that lives in
``rigify_rig``, which rig_clip hands such rigs to when the module is there.
"""

import importlib

import numpy as np

from ..native import _native
from . import clip_info
from .fcurves import path_is_of_bone
from ..rotations import matrices_to_quaternions

# The kinds of RigSkeleton: a plain armature keyed bone by bone, or a rig whose controls are keyed.
KIND_ARMATURE = "armature"
KIND_RIGIFY_GENERATED = "rigify_generated"


class RigError(ValueError):
    """An armature the walk cannot be baked onto, or a bad request; str() names the object."""


class RigSkeleton:
    """What the walk and the bake need about a rig, joint by joint.

    clip: a one-frame rest `_native.Clip` (the walk procedure's input skeleton);
    bone_names: joint i -> name of the bone it was built from;
    roles: `_native.map_roles` result (joint indices per role, "preset", "complete", "missing");
    preset: the role preset that mapped the rig;
    kind: KIND_ARMATURE, or KIND_RIGIFY_GENERATED for a rig keyed through its controls;
    warnings: things about the rig that can make the evaluated pose differ from the walk.
    """

    def __init__(self, object_name, clip, bone_names, roles, preset, kind=KIND_ARMATURE, warnings=()):
        if len(bone_names) != clip.joint_count:
            raise RigError("armature '%s': %d bone names for a skeleton of %d joints" % (
                object_name, len(bone_names), clip.joint_count))
        self.object_name = object_name
        self.clip = clip
        self.bone_names = list(bone_names)
        self.roles = roles
        self.preset = preset
        self.kind = kind
        self.warnings = list(warnings)

    @property
    def joint_count(self):
        return self.clip.joint_count

    def joint_of(self, bone_name):
        """Joint index of a bone; raises RigError when the bone is not part of the skeleton."""
        try:
            return self.bone_names.index(bone_name)
        except ValueError:
            raise RigError("armature '%s': bone '%s' is not part of the walk skeleton" % (
                self.object_name, bone_name)) from None

    def __repr__(self):
        return "RigSkeleton(%r, %d joints, preset=%r, kind=%r)" % (
            self.object_name, self.joint_count, self.preset, self.kind)


def _rigify_module():
    # rigify_rig is optional: absent, every armature takes the plain path. Any other import error in
    # it is a real failure and is raised.
    name = __package__ + ".rigify_rig"
    try:
        return importlib.import_module(name)
    except ModuleNotFoundError as exc:
        if exc.name == name:
            return None
        raise


def check_armature_object(obj):
    """Raises RigError unless `obj` is an armature object the walk can be baked onto."""
    if obj is None:
        raise RigError("no armature given")
    name = getattr(obj, "name", repr(obj))
    if getattr(obj, "type", None) != 'ARMATURE':
        raise RigError("object '%s' is not an armature (it is a %s)" % (
            name, str(getattr(obj, "type", type(obj).__name__)).lower()))
    if obj.library is not None or (obj.data is not None and obj.data.library is not None):
        raise RigError("armature '%s' is linked from another file; make it local or use a library override "
                       "first" % name)
    if obj.mode == 'EDIT':
        raise RigError("armature '%s' is in Edit Mode; leave Edit Mode first (its bones are read from "
                       "the armature data)" % name)
    if len(obj.data.bones) == 0:
        raise RigError("armature '%s' has no bones" % name)
    scale = np.array(obj.matrix_world.to_scale(), dtype=np.float64)
    if obj.matrix_world.is_negative:
        raise RigError("armature '%s' has a mirroring (negative) scale %s; apply it or make it positive" % (
            name, _vec(scale)))
    if np.any(scale <= 0.0) or np.ptp(scale) > 1e-5 * np.max(scale):
        raise RigError("armature '%s' has a non-uniform scale %s (its parents included); the walk needs "
                       "a uniform scale: apply the scale (Ctrl+A) first" % (name, _vec(scale)))


def _vec(values):
    return "(%s)" % ", ".join("%.6g" % v for v in values)


def parents_first_order(bones):
    """Indices of `bones` (Blender bones) with every parent before its children; stable.

    Blender lists an armature's bones parents first already, so that order is kept when it holds.
    """
    index = {bone.name: i for i, bone in enumerate(bones)}
    order, placed = [], set()
    for start in range(len(bones)):
        chain = []
        bone = bones[start]
        while bone is not None and bone.name not in placed:
            chain.append(bone)
            bone = bone.parent
        for bone in reversed(chain):
            placed.add(bone.name)
            order.append(index[bone.name])
    return order


def _matrix3(m):
    return np.array([[m[r][c] for c in range(3)] for r in range(3)], dtype=np.float64)


def skeleton_from_bones(obj, bone_names=None, preset="auto", kind=KIND_ARMATURE, source=None):
    """A RigSkeleton of `obj` on the bones `bone_names` (all bones when None).

    With a subset, a joint's parent is its nearest ancestor bone in the subset (so e.g. a Rigify
    rig's ORG- bones form a skeleton of their own). Joints are in a parents-first order. Raises
    RigError when the roles the walk needs are not all mapped.
    """
    check_armature_object(obj)
    bones = obj.data.bones
    if bone_names is None:
        chosen = [bones[i] for i in parents_first_order(bones)]
    else:
        missing = [n for n in bone_names if bones.get(n) is None]
        if missing:
            raise RigError("armature '%s' has no bone %s" % (obj.name, ", ".join("'%s'" % n for n in missing)))
        wanted = set(bone_names)
        chosen = [bones[i] for i in parents_first_order(bones) if bones[i].name in wanted]
    if not chosen:
        raise RigError("armature '%s': no bones to build a skeleton from" % obj.name)
    joint_of = {bone.name: j for j, bone in enumerate(chosen)}

    names, parents = [], []
    rest_t = np.zeros((len(chosen), 3))
    rest_r = np.zeros((len(chosen), 3, 3))
    world_r = [_matrix3(b.matrix_local) for b in chosen]
    heads = [np.array(b.head_local, dtype=np.float64) for b in chosen]
    for j, bone in enumerate(chosen):
        ancestor = bone.parent
        while ancestor is not None and ancestor.name not in joint_of:
            ancestor = ancestor.parent
        par = joint_of[ancestor.name] if ancestor is not None else -1
        names.append(bone.name)
        parents.append(par)
        if par < 0:
            rest_t[j] = heads[j]
            rest_r[j] = world_r[j]
        else:
            rest_t[j] = world_r[par].T @ (heads[j] - heads[par])
            rest_r[j] = world_r[par].T @ world_r[j]
    # An armature walktune imported stands as its clip did; any other rig stands from its rest pose.
    try:
        standing = clip_info.standing_offsets(clip_info.load(obj), names)
    except ValueError as exc:
        raise RigError("armature '%s': %s; re-import the clip" % (obj.name, exc)) from None
    clip = _native.clip_from_rest(names, parents, rest_t, matrices_to_quaternions(rest_r),
                                  source=source or obj.name, standing_offsets=standing)
    roles = map_roles_or_fail(obj.name, names, parents, preset)
    return RigSkeleton(obj.name, clip, names, roles, roles["preset"], kind=kind,
                       warnings=rig_warnings(obj, names))


def map_roles_or_fail(object_name, names, parents, preset="auto"):
    """`_native.map_roles` of the bones, or RigError listing what is missing under each preset tried."""
    presets = list(_native.role_presets())
    if preset != "auto" and preset not in presets:
        raise RigError("armature '%s': unknown role preset '%s' (expected auto or one of %s)" % (
            object_name, preset, ", ".join(presets)))
    roles = _native.map_roles(names, parents, preset)
    if roles["complete"]:
        return roles
    tried = presets if preset == "auto" else [preset]
    results = {p: _native.map_roles(names, parents, p) for p in tried}
    best = min(tried, key=lambda p: (len(results[p]["missing"]), tried.index(p)))
    raise RigError("armature '%s': the walk needs a pelvis, spine, head, and hip, knee, ankle, toe, shoulder, "
                   "elbow and wrist bones on both sides, but no role preset maps them all (tried %s); the "
                   "closest, '%s', finds no bone for: %s" % (
                       object_name, ", ".join(tried), best, ", ".join(results[best]["missing"])))


def rig_warnings(obj, bone_names):
    """Why the evaluated pose of these bones may differ from the walk (constraints, drivers)."""
    warnings = []
    constrained = [n for n in bone_names
                   if any(not c.mute and c.influence > 0.0 for c in obj.pose.bones[n].constraints)]
    if constrained:
        warnings.append("bones with constraints (they may move away from the walk): %s" % _some(constrained))
    anim = obj.animation_data
    if anim is not None:
        driven = sorted({n for d in anim.drivers for n in bone_names if path_is_of_bone(d.data_path, n)})
        if driven:
            warnings.append("bones with drivers (drivers override keys): %s" % _some(driven))
    return warnings


def _some(names, limit=8):
    shown = ", ".join(names[:limit])
    return shown + (" and %d more" % (len(names) - limit) if len(names) > limit else "")


def check_walk_fits(obj, walk_clip, rig, what, skeleton_name, made_by, error=RigError):
    """Raises `error` unless `walk_clip` is a walk on `rig`'s skeleton, with frames, and every bone of
    `rig` is still on `obj`. `what` names the object ("armature 'x'"), `skeleton_name` the skeleton
    ("skeleton", "ORG- skeleton") and `made_by` the call that made `rig` (said when to call it again).
    """
    if list(walk_clip.joint_names) != list(rig.clip.joint_names) or list(walk_clip.parents) != list(rig.clip.parents):
        raise error("%s: the walk is not on this rig's %s (%d joints, first %s; the rig has %d, first %s); "
                    "generate it on %s(obj).clip" % (
                        what, skeleton_name, walk_clip.joint_count, list(walk_clip.joint_names[:3]),
                        rig.clip.joint_count, list(rig.clip.joint_names[:3]), made_by))
    if walk_clip.frame_count < 1:
        raise error("%s: the walk has no frames" % what)
    missing = [n for n in rig.bone_names if obj.pose.bones.get(n) is None]
    if missing:
        raise error("%s has no bone %s (the rig changed since %s; call it again)" % (
            what, ", ".join("'%s'" % n for n in missing[:5]), made_by))


def rig_clip(obj, preset="auto"):
    """The walk skeleton of armature object `obj`: a RigSkeleton (clip, bone_names, roles, preset).

    A generated Rigify rig goes to ``rigify_rig.walk_skeleton`` (its ORG- bones) when that module
    is present and `preset` is "auto" or "rigify_generated"; any other armature is read bone by
    bone. Raises RigError naming the object when it is not an armature, has a non-uniform or
    mirroring scale, is in Edit Mode or linked, or when no preset maps every role the walk needs.
    """
    check_armature_object(obj)
    if preset in ("auto", KIND_RIGIFY_GENERATED):
        rigify_rig = _rigify_module()
        if rigify_rig is not None and rigify_rig.is_generated_rigify(obj):
            return rigify_rig.walk_skeleton(obj)
    return skeleton_from_bones(obj, None, preset)
