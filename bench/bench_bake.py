"""Baking a walk onto a rig: walktune's bulk bake against the same keys written with keyframe_insert, one run.

    blender -b --factory-startup --python bench/bench_bake.py -- [--bones 60] [--frames 1000] [--repeat 3]

The rig is walktune's importer's armature of tests/data/bvh/skeletons/cmu_like.bvh (31 bones, quaternion
rotation mode) with extra finger-like bones up to --bones. Every bone gets a smooth rotation on every
frame and the root a moving location (so no channel is still and collapsed to one key). The bulk side is
the whole walk_bake.bake_walk (channels computed from the clip, the Action set up, every curve written
with foreach_set), best of --repeat; the other side writes exactly the same keys with
pose_bone.keyframe_insert, frame by frame, bone by bone, as a script without bulk access would (the
values are set on the pose bone, then keyed), best of --insert-repeat. Both results are then compared
key by key. Target: >= 100x at 1000 frames x 60 bones.
"""

import argparse
import os
import sys
import time

import bpy
import numpy as np

REPO_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(REPO_ROOT, "addon"))
SKELETON = os.path.join(REPO_ROOT, "tests", "data", "bvh", "skeletons", "cmu_like.bvh")


def _args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="bench_bake")
    parser.add_argument("--bones", type=int, default=60, help="bones of the rig (at least 31)")
    parser.add_argument("--frames", type=int, default=1000)
    parser.add_argument("--repeat", type=int, default=3, help="bulk bakes (best is reported)")
    parser.add_argument("--insert-repeat", type=int, default=1, help="keyframe_insert runs (best is reported)")
    args = parser.parse_args(argv)
    if args.bones < 31 or args.frames < 2 or args.repeat < 1 or args.insert_repeat < 1:
        parser.error("need --bones >= 31, --frames >= 2, --repeat and --insert-repeat >= 1")
    return args


class _Motion:
    """Clip-like local motion on the rig's skeleton (what bake_walk reads of a walk clip)."""

    def __init__(self, rest, rotations, translations, fps):
        self.joint_names, self.parents = list(rest.joint_names), list(rest.parents)
        self.joint_count, self.frame_count, self.fps = rest.joint_count, rotations.shape[0], fps
        self.rotations, self.translations = rotations, translations


def _rig(bone_count):
    """The importer's cmu_like armature plus extra bones (chains off the hands) up to bone_count."""
    result = bpy.ops.walktune.import_bvh(filepath=SKELETON, rotate_mode='QUATERNION', update_scene_fps=False,
                                         update_scene_duration=False)
    assert result == {'FINISHED'}, result
    obj = bpy.context.active_object
    obj.animation_data_clear()
    extra = bone_count - len(obj.data.bones)
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.mode_set(mode='EDIT')
    bones = obj.data.edit_bones
    for k in range(extra):
        parent = bones["LeftHand" if k % 2 == 0 else "RightHand"] if k < 2 else bones["extra.%03d" % (k - 2)]
        bone = bones.new("extra.%03d" % k)
        bone.head = parent.tail
        bone.tail = parent.tail + (parent.tail - parent.head) * 0.5
        bone.parent = parent
        bone.use_connect = True
    bpy.ops.object.mode_set(mode='OBJECT')
    for pose_bone in obj.pose.bones:
        pose_bone.rotation_mode = 'QUATERNION'
    assert len(obj.data.bones) == bone_count
    return obj


def _motion(rig, frames, fps=30.0):
    rng = np.random.default_rng(1)
    joints = rig.joint_count
    t = np.arange(frames)[:, None, None] / fps
    phase = rng.uniform(0, 2 * np.pi, size=(1, joints, 3))
    speed = rng.uniform(0.5, 2.0, size=(1, joints, 3))
    half_angles = 0.4 * np.sin(speed * 2 * np.pi * t + phase)            # (F, J, 3) small, smooth
    q = np.concatenate([np.ones((frames, joints, 1)), half_angles], axis=2)
    q /= np.linalg.norm(q, axis=2, keepdims=True)
    translations = np.repeat(np.asarray(rig.clip.rest_translations)[None], frames, axis=0)
    translations[:, 0, 1] += 1.3 * t[:, 0, 0]
    translations[:, 0, 2] += 0.02 * np.sin(2 * np.pi * 2 * t[:, 0, 0])
    return _Motion(rig.clip, q, translations, fps)


def _insert_keys(obj, channels, frame_start):
    """The channels' keys through pose_bone.keyframe_insert: set the values, key them, frame by frame.

    Keys what the bulk bake keys: a component that never changes (one key in the bulk bake) is keyed
    once, the others on every frame (the whole vector in one call when none of it is still).
    """
    from walktune.blender.walk_bake import bone_of_path

    plan = []
    for data_path, count, group, values in channels:
        pose_bone = obj.pose.bones[bone_of_path(data_path)]
        prop = data_path.rsplit(".", 1)[1]
        values = np.asarray(values, dtype=np.float64)
        stored = values.astype(np.float32)
        still = [values.shape[0] == 1 or bool(np.all(stored[:, i] == stored[0, i])) for i in range(count)]
        plan.append((pose_bone, prop, group, values, still))
    frames = max(v.shape[0] for _, _, _, v, _ in plan)
    for f in range(frames):
        frame = frame_start + f
        for pose_bone, prop, group, values, still in plan:
            row = values[min(f, values.shape[0] - 1)]
            if f == 0:
                setattr(pose_bone, prop, row)
                pose_bone.keyframe_insert(prop, frame=frame, group=group)
            elif not any(still):
                setattr(pose_bone, prop, row)
                pose_bone.keyframe_insert(prop, frame=frame, group=group)
            elif not all(still):
                setattr(pose_bone, prop, row)
                for index, is_still in enumerate(still):
                    if not is_still:
                        pose_bone.keyframe_insert(prop, index=index, frame=frame, group=group)


def _keys(action):
    from walktune.blender import fcurves

    slot = action.slots[0] if fcurves.uses_slotted_actions() and len(action.slots) else None
    return {(c.data_path, c.array_index): np.array([k.co for k in c.keyframe_points])
            for c in fcurves.action_curves(action, slot)}


def main():
    args = _args()
    import walktune

    walktune.register()
    from walktune.blender import rig_skeleton, walk_bake

    bpy.ops.wm.read_factory_settings(use_empty=True)
    obj = _rig(args.bones)
    rig = rig_skeleton.rig_clip(obj)
    motion = _motion(rig, args.frames)

    bulk_walls, bulk_cpus, report = [], [], None
    for _ in range(args.repeat):
        walk_bake.remove_walk(obj)
        started, started_cpu = time.perf_counter(), time.process_time()
        report = walk_bake.bake_walk(obj, motion, rig)
        bulk_walls.append(time.perf_counter() - started)
        bulk_cpus.append(time.process_time() - started_cpu)
    channels = walk_bake.armature_channels(obj, motion, rig)
    bulk_keys = _keys(walk_bake.walk_action(obj))

    twin = obj.copy()
    twin.data = obj.data
    twin.name = "keyframe_insert"
    bpy.context.scene.collection.objects.link(twin)
    insert_walls, insert_cpus = [], []
    for _ in range(args.insert_repeat):
        twin.animation_data_clear()
        started, started_cpu = time.perf_counter(), time.process_time()
        _insert_keys(twin, channels, report.frame_start)
        insert_walls.append(time.perf_counter() - started)
        insert_cpus.append(time.process_time() - started_cpu)
    insert_keys = _keys(twin.animation_data.action)

    assert sorted(bulk_keys) == sorted(insert_keys), "the two bakes wrote different curves"
    uneven = [k for k in bulk_keys if bulk_keys[k].shape != insert_keys[k].shape]
    assert not uneven, "different key counts on %s" % uneven[:3]
    worst = max(np.abs(bulk_keys[k] - insert_keys[k]).max() for k in bulk_keys)
    total = sum(len(v) for v in bulk_keys.values())
    bulk, insert = min(bulk_walls), min(insert_walls)
    print("bench_bake: %d bones, %d frames: %d curves, %d keys (Blender %s)" % (
        args.bones, args.frames, len(bulk_keys), total, bpy.app.version_string))
    print("  walktune bulk bake (bake_walk)   %8.4f s wall  %8.4f s cpu  (best of %d)" % (
        bulk, min(bulk_cpus), args.repeat))
    print("  pose_bone.keyframe_insert        %8.4f s wall  %8.4f s cpu  (best of %d)" % (
        insert, min(insert_cpus), args.insert_repeat))
    print("  ratio                            %8.1fx wall  %8.1fx cpu   (target >= 100x)" % (
        insert / bulk, min(insert_cpus) / min(bulk_cpus)))
    print("  same keys: largest difference %.3g" % worst)
    return 0


if __name__ == "__main__":
    sys.exit(main())
