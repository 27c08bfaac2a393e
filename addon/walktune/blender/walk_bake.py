"""Bakes a walk generated on a rig's own skeleton (rig_skeleton.rig_clip) into keys on that rig.

A plain armature is keyed bone by bone: with the rig skeleton's rest data taken from the bones (see
rig_skeleton), a joint's local pose rotation is exactly the bone's basis rotation, and a pose
translation t is the basis location R_rest^-1 (t - t_rest); bones that do not inherit their parent's
rotation or do not use local locations get the world-space equivalents. A generated Rigify rig is
keyed on its controls by ``rigify_rig.control_channels``. Either way the result is one list of
channels, written in bulk by fcurves (one F-curve at a time, ``foreach_set``; no keyframe_insert).

The keys go into walktune's own Action for the rig, marked with a custom property. The action the
rig had before is never written to: it gets a fake user (so it is saved) and is remembered on the
rig, and remove_walk gives it back. Baking again replaces only the curves the last bake wrote.
"""

import json
import math
import re
import time
from dataclasses import dataclass, field

import bpy
import numpy as np

from ..native import _native
from ..rotations import axis_angles, matrices_to_quaternions, quaternions_to_matrices
from . import fcurves
from .rig_skeleton import (KIND_ARMATURE, KIND_RIGIFY_GENERATED, RigError, RigSkeleton, check_armature_object,
                           check_walk_fits)

# On the Action: what the last bake wrote (JSON). On the rig object: the walk Action, the action it
# replaced and whether that one had a fake user before (so remove_walk can put things back).
ACTION_MARK = "walktune_walk"
RIG_ACTION = "walktune_walk_action"
RIG_PREVIOUS = "walktune_walk_previous_action"
RIG_PREVIOUS_FAKE_USER = "walktune_walk_previous_fake_user"
RIG_PREVIOUS_SLOT = "walktune_walk_previous_slot"
NLA_TRACK = "walktune"
MARK_VERSION = 1

# A joint whose translation stays this close to its rest offset is not given location keys.
_STILL_M = 1e-6
_BONE_PATH = re.compile(r'^pose\.bones\["((?:[^"\\]|\\.)*)"\]')


class BakeError(RigError):
    """A walk that cannot be baked onto this rig as asked; str() names the object and what is wrong."""


@dataclass
class BakeReport:
    """What a bake did. `frames` keys from `frame_start` to `frame_end` (inclusive)."""

    object_name: str
    action_name: str
    frame_start: int
    frame_end: int
    frames: int
    bones: int
    curves: int
    keys: int
    seconds: float
    replaced_curves: int = 0
    kept_action: str | None = None
    pushed_to_nla: bool = False
    nla_track: str | None = None
    notes: list = field(default_factory=list)
    warnings: list = field(default_factory=list)

    def summary(self):
        """One line for an operator report."""
        text = "Baked %d frames (%d-%d) on %d bones of '%s' into Action '%s' in %.2f s" % (
            self.frames, self.frame_start, self.frame_end, self.bones, self.object_name, self.action_name,
            self.seconds)
        if self.pushed_to_nla:
            text += ", pushed onto NLA track '%s'" % self.nla_track
        return "; ".join([text] + self.notes)


def _rigify_module():
    from . import rig_skeleton

    return rig_skeleton._rigify_module()


def _is_marked(action):
    return action is not None and isinstance(action.get(ACTION_MARK), str)


def _mark_of(action):
    try:
        mark = json.loads(action.get(ACTION_MARK, ""))
    except ValueError:
        return {}
    return mark if isinstance(mark, dict) else {}


def walk_action(obj):
    """walktune's walk Action of rig `obj`, or None when it has none (or it was deleted)."""
    action = obj.get(RIG_ACTION)
    if not (isinstance(action, bpy.types.Action) and _is_marked(action)):
        return None
    owner = _mark_of(action).get("rig")
    if owner and owner != obj.name:
        # A duplicate of a rig copies its properties, this pointer included; the walk stays the
        # original's while that rig still claims it (a renamed rig claims it under its new name).
        other = bpy.data.objects.get(owner)
        if other is not None and other.get(RIG_ACTION) == action:
            return None
    return action


def bone_of_path(data_path):
    """The pose bone a data path animates (unescaped), or None for other paths."""
    found = _BONE_PATH.match(data_path)
    if found is None:
        return None
    return re.sub(r"\\(.)", r"\1", found.group(1))


# --- Channels of a plain armature ----------------------------------------------------------------

def _check_walk(obj, walk_clip, rig):
    if not isinstance(rig, RigSkeleton):
        raise BakeError("armature '%s': expected the RigSkeleton from rig_clip, got %s" % (
            obj.name, type(rig).__name__))
    check_walk_fits(obj, walk_clip, rig, "armature '%s'" % obj.name, "skeleton", "rig_clip", BakeError)
    for label, values in (("translations", walk_clip.translations), ("rotations", walk_clip.rotations)):
        if not np.all(np.isfinite(values)):
            raise BakeError("armature '%s': the walk's %s are not all finite" % (obj.name, label))


def _animated_paths(action, slot=None):
    if action is None:
        return set()
    return {c.data_path for c in fcurves.action_curves(action, slot)}


def armature_channels(obj, walk_clip, rig, previous_action=None, animated_elsewhere=(), warnings=None):
    """The channel list (see fcurves.check_channels) that keys `walk_clip` on every bone of `rig`.

    Rotation in each pose bone's rotation mode (quaternions continuous over frames, Euler angles
    unwrapped); location for bones the walk moves, plus a reset key where the bone currently has an
    offset or `previous_action` animates its location; likewise a scale reset key where needed. No
    reset key is made for a data path in `animated_elsewhere` (curves the user added to walktune's
    own action, which animate that channel already). Problems are appended to `warnings`.
    """
    rotations = np.array(walk_clip.rotations, dtype=np.float64)          # (F, J, 4)
    translations = np.asarray(walk_clip.translations, dtype=np.float64)  # (F, J, 3)
    joint_count = rotations.shape[1]
    rest_t = np.asarray(rig.clip.rest_translations, dtype=np.float64)
    rest_local = quaternions_to_matrices(rig.clip.rest_rotations)   # (J, 3, 3)
    _, rest_world_q = rig.clip.model_transforms()
    rest_world = quaternions_to_matrices(rest_world_q[0])           # bone rest, (J, 3, 3)

    bones = obj.data.bones
    pose_bones = obj.pose.bones
    hinge = np.array([not bones[n].use_inherit_rotation for n in rig.bone_names], dtype=bool)
    local_location = [bones[n].use_local_location for n in rig.bone_names]
    delta = translations - rest_t[None]
    moves = np.abs(delta).max(axis=(0, 2)) > _STILL_M
    # Blender ignores the location of a bone connected to its parent: its head stays on the parent's
    # tail. A walk moving one cannot be baked exactly; say so instead of writing keys that do nothing.
    connected = np.array([bones[n].use_connect for n in rig.bone_names], dtype=bool)
    stuck = [rig.bone_names[j] for j in np.flatnonzero(moves & connected)]
    if stuck and warnings is not None:
        warnings.append("the walk moves the heads of connected bones, which Blender keeps on their parent's "
                        "tail: %s" % ", ".join(stuck))
    moves &= ~connected

    # A bone that does not inherit rotation is posed from its rest in armature space, so its basis
    # is B^T * W (W its world rotation) instead of the local pose rotation.
    if any(hinge):
        _, world_q = walk_clip.model_transforms()
        world_rot = quaternions_to_matrices(world_q[:, hinge])
        basis = np.swapaxes(rest_world[hinge], -1, -2)[None] @ world_rot
        rotations[:, hinge] = matrices_to_quaternions(basis)

    modes = []
    for name in rig.bone_names:
        mode = pose_bones[name].rotation_mode
        modes.append("QUATERNION" if mode == "AXIS_ANGLE" else mode)
    identity = np.ascontiguousarray(np.broadcast_to(np.eye(3), (joint_count, 3, 3)))
    basis = _native.bone_basis(np.ascontiguousarray(rotations), identity, modes)   # float32 (F, J, 4)

    previous_paths = _animated_paths(previous_action, _slot_of(obj, previous_action))
    channels = []
    for j, name in enumerate(rig.bone_names):
        prefix = fcurves.bone_path_prefix(name)
        pose_bone = pose_bones[name]
        mode = pose_bone.rotation_mode
        if mode == "QUATERNION":
            channels.append((prefix + ".rotation_quaternion", 4, name, basis[:, j, :4]))
        elif mode == "AXIS_ANGLE":
            quats = np.asarray(basis[:, j, :4], dtype=np.float64)
            channels.append((prefix + ".rotation_axis_angle", 4, name, axis_angles(quats)))
        else:
            channels.append((prefix + ".rotation_euler", 3, name, basis[:, j, :3]))

        location_path = prefix + ".location"
        if moves[j]:
            channels.append((location_path, 3, name, _basis_location(j, delta[:, j], rest_local, local_location[j])))
        elif not connected[j] and location_path not in animated_elsewhere and (
                any(abs(v) > 0.0 for v in pose_bone.location) or location_path in previous_paths):
            channels.append((location_path, 3, name, np.zeros((1, 3))))
        scale_path = prefix + ".scale"
        if scale_path not in animated_elsewhere and (
                any(abs(v - 1.0) > 0.0 for v in pose_bone.scale) or scale_path in previous_paths):
            channels.append((scale_path, 3, name, np.ones((1, 3))))
    return channels


def _basis_location(j, delta, rest_local, local_location):
    """Basis location (F, 3) that puts joint j's head at its walk translation (delta = t - t_rest).

    Blender applies a bone's location in its rest frame under the posed parent (local location), or
    in the posed parent's frame (no local location); "inherit rotation" does not change that.
    """
    return delta @ rest_local[j] if local_location else delta


# --- The Action ------------------------------------------------------------------------------------

def _slot_of(obj, action):
    """The slot `action` animates `obj` through (4.4+), if any, without creating one."""
    if action is None or not fcurves.uses_slotted_actions():
        return None
    anim = obj.animation_data
    if anim is not None and anim.action == action and anim.action_slot is not None:
        return anim.action_slot
    identifier = _mark_of(action).get("slot") if _is_marked(action) else None
    return fcurves.find_slot(action, identifier) if identifier else None


def _user_paths(obj, action):
    """Data paths of curves in walktune's `action` that the last bake did not write (the user's)."""
    if action is None:
        return set()
    written = {path for path, _ in _mark_of(action).get("paths", [])}
    return {c.data_path for c in fcurves.action_curves(action, _slot_of(obj, action))} - written


def _walk_track(anim):
    return anim.nla_tracks.get(NLA_TRACK) if anim is not None else None


def _unpush(anim, action):
    """Removes `action`'s strips from the walktune NLA track, and the track when it is left empty."""
    track = _walk_track(anim)
    if track is None:
        return False
    removed = False
    for strip in [s for s in track.strips if s.action == action]:
        track.strips.remove(strip)
        removed = True
    if len(track.strips) == 0:
        anim.nla_tracks.remove(track)
    return removed


def _push(obj, anim, action, slot, frame_start):
    track = _walk_track(anim)
    if track is None:
        track = anim.nla_tracks.new()
        track.name = NLA_TRACK
    try:
        strip = track.strips.new(action.name, int(math.floor(frame_start)), action)
    except RuntimeError as exc:
        raise BakeError("armature '%s': could not put the walk on NLA track '%s' (%s); move the strips "
                        "that are in its way" % (obj.name, track.name, str(exc).strip())) from None
    fcurves.assign_strip_slot(strip, action, obj, slot)
    return track


def _keep_previous(obj, anim, ours, notes):
    """Keeps the rig's current non-walktune action safe; returns its name (None when there is none)."""
    current = anim.action
    if current is None or current == ours:
        return None
    if obj.get(RIG_PREVIOUS) != current:
        obj[RIG_PREVIOUS] = current
        obj[RIG_PREVIOUS_FAKE_USER] = bool(current.use_fake_user)
        slot = getattr(anim, "action_slot", None)
        if slot is not None:
            obj[RIG_PREVIOUS_SLOT] = slot.identifier
        elif RIG_PREVIOUS_SLOT in obj:
            del obj[RIG_PREVIOUS_SLOT]
    current.use_fake_user = True
    notes.append("your action '%s' is kept unchanged (with a fake user); Remove Walk restores it" % current.name)
    return current.name


def _target_action(obj, action_name, notes):
    """walktune's action for `obj` (reused on a re-bake, renamed when asked) or a new marked one."""
    name = action_name or "%s_walktune_walk" % obj.name
    action = walk_action(obj)
    if action is None:
        action = bpy.data.actions.new(name=name)
        if action.name != name:
            notes.append("an Action named '%s' exists and is not walktune's, so the walk went into '%s'" % (
                name, action.name))
        action[ACTION_MARK] = json.dumps({"version": MARK_VERSION, "rig": obj.name, "paths": []})
        obj[RIG_ACTION] = action
    elif action_name and action.name != action_name:
        action.name = action_name
    return action


def apply_channels(obj, channels, frame_start=1, action_name=None, push_to_nla=False, progress=None,
                   kind=KIND_ARMATURE):
    """Writes a channel list into walktune's walk Action of `obj`, replacing what the last bake wrote.

    Returns (action, kept action name or None, replaced curve count, written F-curves, notes,
    NLA track name or None). `progress(fraction)` is called while the curves are written.
    """
    check_armature_object(obj)
    frame_count = _frame_count_of(channels)
    channels = fcurves.check_channels(channels, frame_count, source="armature '%s' channels" % obj.name)
    anim = obj.animation_data or obj.animation_data_create()
    if anim.use_tweak_mode:
        raise BakeError("armature '%s' is in NLA tweak mode; leave it (Tab in the NLA editor) before baking" % obj.name)
    notes = []
    action = _target_action(obj, action_name, notes)
    kept = _keep_previous(obj, anim, action, notes)

    mark = _mark_of(action)
    slot = fcurves.ensure_slot(action, obj, mark.get("slot")) if fcurves.uses_slotted_actions() else None
    old = {(path, index) for path, count in mark.get("paths", []) for index in range(int(count))}
    new = {(path, index) for path, count, _, _ in channels for index in range(count)}
    replaced = fcurves.remove_paths(action, old | new, slot)

    times = float(frame_start) + np.arange(frame_count, dtype=np.float64)
    writer = fcurves.ActionWriter(obj, action=action, assign=False, slot=slot)
    report = None if progress is None else (lambda done, total: progress(done / total))
    curves = fcurves.write_channels(writer, channels, times, progress=report)

    mark.update({"version": MARK_VERSION, "rig": obj.name, "kind": kind,
                 "paths": [[path, count] for path, count, _, _ in channels],
                 "frame_start": float(frame_start), "frame_count": int(frame_count)})
    if writer.slot is not None:
        mark["slot"] = writer.slot.identifier
    action[ACTION_MARK] = json.dumps(mark)

    track = None
    _unpush(anim, action)
    if push_to_nla:
        if anim.action == action or kept is not None:
            anim.action = None
        track = _push(obj, anim, action, writer.slot, frame_start).name
    else:
        fcurves.assign_action(obj, action, writer.slot)
    return action, kept, replaced, curves, notes, track


def _frame_count_of(channels):
    counts = {int(np.shape(values)[0]) for _, _, _, values in channels}
    counts.discard(1)
    if len(counts) > 1:
        raise BakeError("channels of different lengths: %s frames" % sorted(counts))
    return counts.pop() if counts else 1


def bake_walk(obj, walk_clip, rig, frame_start=1, action_name=None, push_to_nla=False, progress=None):
    """Keys `walk_clip` (generated on `rig.clip`, rig = rig_skeleton.rig_clip(obj)) on rig object `obj`.

    Clip frame i lands on scene frame frame_start + i. The keys go into walktune's walk Action of
    the rig (new, named `action_name` or "<rig>_walktune_walk"; on a re-bake the same one, where only
    the curves of the last bake are replaced). The rig's own action is kept (fake user) and restored by
    remove_walk. With `push_to_nla` the Action goes onto the NLA track "walktune" instead of being the
    active action. `progress(fraction)` is called as the bake goes. Returns a BakeReport; raises
    BakeError (a RigError) naming the object when the walk cannot be baked.
    """
    started = time.perf_counter()
    check_armature_object(obj)
    _check_walk(obj, walk_clip, rig)
    if not (isinstance(frame_start, (int, float)) and math.isfinite(frame_start)):
        raise BakeError("armature '%s': frame_start must be a finite number, not %r" % (obj.name, frame_start))
    warnings = list(rig.warnings)
    if progress is not None:
        progress(0.0)

    anim = obj.animation_data
    current = anim.action if anim is not None else None
    ours = walk_action(obj)
    previous = current if current is not None and current != ours else None
    if rig.kind == KIND_RIGIFY_GENERATED:
        rigify_rig = _rigify_module()
        if rigify_rig is None:
            raise BakeError("armature '%s' is a generated Rigify rig, but walktune's Rigify support "
                            "(rigify_rig) is not installed" % obj.name)
        # Solving the controls frame by frame is most of a Rigify bake; writing is most of the other.
        split = 0.8
        solve_progress = None if progress is None else (lambda done, total: progress(split * done / max(total, 1)))
        channels = rigify_rig.control_channels(obj, walk_clip, rig, progress=solve_progress)
    else:
        split = 0.3
        channels = armature_channels(obj, walk_clip, rig, previous, _user_paths(obj, ours), warnings)
    if progress is not None:
        progress(split)

    write_progress = None if progress is None else (lambda fraction: progress(split + (1.0 - split) * fraction))
    action, kept, replaced, curves, notes, track = apply_channels(
        obj, channels, frame_start, action_name, push_to_nla, write_progress, kind=rig.kind)

    scene = bpy.context.scene
    scene_fps = scene.render.fps / scene.render.fps_base
    if walk_clip.fps > 0 and abs(scene_fps - walk_clip.fps) > 1e-6 * walk_clip.fps:
        warnings.append("the walk is at %g fps but the scene plays %g fps, so it plays %.3gx as fast" % (
            walk_clip.fps, scene_fps, scene_fps / walk_clip.fps))
    bone_names = {bone_of_path(path) for path, _, _, _ in channels} - {None}
    frame_count = walk_clip.frame_count
    if progress is not None:
        progress(1.0)
    return BakeReport(
        object_name=obj.name, action_name=action.name, frame_start=int(math.floor(frame_start)),
        frame_end=int(math.floor(frame_start)) + frame_count - 1, frames=frame_count, bones=len(bone_names),
        curves=len(curves), keys=sum(len(c.keyframe_points) for c in curves),
        seconds=time.perf_counter() - started, replaced_curves=replaced, kept_action=kept,
        pushed_to_nla=track is not None, nla_track=track, notes=notes, warnings=warnings)


@dataclass
class RemoveReport:
    """What remove_walk did; true when there was a walk to remove."""

    object_name: str
    removed_action: str | None
    restored_action: str | None
    message: str

    def __bool__(self):
        return self.removed_action is not None


def remove_walk(obj, keep_action=False):
    """Takes walktune's walk off rig `obj` and gives back the action it had before the first bake.

    The walk Action (and its strip on the "walktune" NLA track) is removed, deleted unless
    `keep_action`; the previous action is made active again when nothing else took its place, with
    its fake-user setting as it was (otherwise it keeps the fake user, so it is not lost). Returns a RemoveReport (false when there was no walk).
    """
    check_armature_object(obj)
    anim = obj.animation_data
    if anim is not None and anim.use_tweak_mode:
        raise BakeError("armature '%s' is in NLA tweak mode; leave it before removing the walk" % obj.name)
    action = walk_action(obj)
    previous = obj.get(RIG_PREVIOUS)
    previous = previous if isinstance(previous, bpy.types.Action) else None
    removed_name = action.name if action is not None else None
    if action is not None and anim is not None:
        _unpush(anim, action)
        if anim.action == action:
            fcurves.assign_action(obj, None)
    restored = None
    if previous is not None and (anim is None or anim.action is None):
        slot = None
        if fcurves.uses_slotted_actions() and obj.get(RIG_PREVIOUS_SLOT):
            slot = fcurves.find_slot(previous, obj[RIG_PREVIOUS_SLOT])
        fcurves.assign_action(obj, previous, slot)
        restored = previous.name
    if restored is not None and RIG_PREVIOUS_FAKE_USER in obj:
        # Back in use, it no longer needs the fake user walktune gave it (when it had none).
        previous.use_fake_user = bool(obj[RIG_PREVIOUS_FAKE_USER])
    for key in (RIG_ACTION, RIG_PREVIOUS, RIG_PREVIOUS_FAKE_USER, RIG_PREVIOUS_SLOT):
        if key in obj:
            del obj[key]
    if action is not None and not keep_action:
        bpy.data.actions.remove(action)
    if removed_name is None:
        message = "'%s' has no walk baked by walktune" % obj.name
    else:
        message = "removed the walk '%s' from '%s'%s" % (
            removed_name, obj.name, "; restored its action '%s'" % restored if restored else "")
    return RemoveReport(obj.name, removed_name, restored, message)


# The name the Path Walk operators call it by.
remove_bake = remove_walk
