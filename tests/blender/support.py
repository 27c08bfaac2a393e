"""Helpers shared by the Blender-side tests: paths, the bundled importer, pose sampling; and tools/
on sys.path, for the windowed tests' sidebar clicks (tools/sidebar_clicks.py, shared with the
screenshot tools)."""

import builtins
import os
import subprocess
import sys

import bpy
import numpy as np
import pytest

import blender_cli

REPO_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ADDON_DIR = os.path.join(REPO_ROOT, "addon")
DATA_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")
SHARED_MOCAP_DIR = os.path.normpath(os.path.join(REPO_ROOT, "..", "shared", "mocap"))
TOOLS_DIR = os.path.join(REPO_ROOT, "tools")

# Appended, so nothing in tools/ shadows a module of the tests or of Python.
if TOOLS_DIR not in sys.path:
    sys.path.append(TOOLS_DIR)
# tests/ itself, for the reference math shared with the bpy-free tests (pose_reference.py).
TESTS_DIR = os.path.join(REPO_ROOT, "tests")
if TESTS_DIR not in sys.path:
    sys.path.append(TESTS_DIR)

BATCH = os.path.join(ADDON_DIR, "walktune", "batch.py")

# A test that opens a window runs the Blender program under Xvfb; the bpy module cannot.
needs_window = pytest.mark.skipif(blender_cli.is_module(),
                                  reason="needs a window: the bpy module (Blender %s) has none" % bpy.app.version_string)

# CMU cgspeed files: 1 unit = 1/0.45 inch.
CMU_UNIT = 0.056444


def blender(*args, blend=None, timeout=300, env=None):
    """Runs a background Blender child (the program or, on the bpy module, blender_cli.py) with `args`."""
    command = blender_cli.command("-b", *([blend] if blend else []), "--factory-startup", "--python-exit-code",
                                  "1", *args)
    return subprocess.run(command, capture_output=True, text=True, timeout=timeout, cwd=REPO_ROOT, env=env)


def batch(*args, blend=None, timeout=300, env=None):
    """Runs walktune's batch commands `args` the way a pipeline does on this Blender: ``blender -b
    [blend] --python batch.py -- args`` on the program, ``python -m walktune.batch [blend] args`` on
    the bpy module."""
    if not blender_cli.is_module():
        return blender("--python", BATCH, "--", *args, blend=blend, timeout=timeout, env=env)
    env = dict(os.environ if env is None else env)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (ADDON_DIR, env.get("PYTHONPATH")) if p)
    command = [sys.executable, "-m", "walktune.batch", *([blend] if blend else []), *args]
    return subprocess.run(command, capture_output=True, text=True, timeout=timeout, cwd=REPO_ROOT, env=env)


def data_file(name):
    return os.path.join(DATA_DIR, name)


def shared_clip(name):
    """Path of a clip in ../shared/mocap/, skipping the test when the folder or clip is absent."""
    path = os.path.join(SHARED_MOCAP_DIR, name)
    if not os.path.isfile(path):
        pytest.skip("shared MoCap clip %s not found (expected the folder ../shared/mocap/ next to the "
                    "repository)" % name)
    return path


def _open_without_universal_newlines(path, mode="r", *args, **kwargs):
    # Python 3.11 removed the 'U' mode the bundled importer of Blender 3.4 still asks for.
    return builtins.open(path, mode.replace("U", ""), *args, **kwargs)


def bundled_import(path, scale, axis_forward="-Z", axis_up="Y", rotate_mode="NATIVE", frame_start=1):
    """Imports with Blender's bundled BVH importer and returns its armature object."""
    from bpy_extras.io_utils import axis_conversion
    from io_anim_bvh import import_bvh

    import_bvh.open = _open_without_universal_newlines
    before = set(bpy.data.objects)
    import_bvh.load(bpy.context, path, global_scale=scale, rotate_mode=rotate_mode, frame_start=frame_start,
                    global_matrix=axis_conversion(from_forward=axis_forward, from_up=axis_up).to_4x4())
    (obj,) = [o for o in bpy.data.objects if o not in before and o.type == 'ARMATURE']
    return obj


def walktune_import(path, **options):
    """Imports with walktune's operator and returns its armature object."""
    before = set(bpy.data.objects)
    result = bpy.ops.walktune.import_bvh(filepath=path, **options)
    assert result == {'FINISHED'}
    (obj,) = [o for o in bpy.data.objects if o not in before]
    return obj


def world_heads(objects, frames, bone_names):
    """{object name: (len(frames), len(bone_names), 3)} world head positions on each frame."""
    scene = bpy.context.scene
    out = {obj.name: np.empty((len(frames), len(bone_names), 3)) for obj in objects}
    for row, frame in enumerate(frames):
        scene.frame_set(frame)
        for obj in objects:
            matrix = obj.matrix_world
            bones = obj.pose.bones
            out[obj.name][row] = [tuple(matrix @ bones[name].head) for name in bone_names]
    return out


def baked_ends(rig, path):
    """walk_checks.measure_ends of the walk baked onto `rig` along `path` (the plan and the bake record
    they store), on every evaluated bone head in the rig's armature space; also the plan and the world
    heads (frames, bones, 3)."""
    from walktune import walk_checks
    from walktune.blender import rig_skeleton, walk_props

    result, bake = walk_props.stored_plan(path), walk_props.stored_bake(rig)
    assert result is not None and bake is not None and result["frame_count"] == bake["frame_count"]
    skeleton = rig_skeleton.rig_clip(rig)
    frames = [bake["frame_start"] + f for f in range(bake["frame_count"])]
    world = world_heads([rig], frames, skeleton.bone_names)[rig.name]
    inverse = np.array(rig.matrix_world.inverted())
    local = world @ inverse[:3, :3].T + inverse[:3, 3]
    ankles = {"L": skeleton.roles["left"]["ankle"], "R": skeleton.roles["right"]["ankle"]}
    metrics = walk_checks.measure_ends(local, result, skeleton.roles["pelvis"], ankles, scale=bake["scale"])
    return metrics, result, world


def armature(name, bones):
    """An armature object linked to the scene from (name, head, tail, parent name) tuples, in Object Mode."""
    data = bpy.data.armatures.new(name)
    obj = bpy.data.objects.new(name, data)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.mode_set(mode='EDIT')
    for bone_name, head, tail, parent in bones:
        edit = data.edit_bones.new(bone_name)
        edit.head, edit.tail = head, tail
        if parent:
            edit.parent = data.edit_bones[parent]
    bpy.ops.object.mode_set(mode='OBJECT')
    return obj


def scene_state():
    """A comparable snapshot of what an import may touch."""
    scene = bpy.context.scene
    return {
        "objects": sorted(o.name for o in bpy.data.objects),
        "armatures": sorted(a.name for a in bpy.data.armatures),
        "actions": sorted(a.name for a in bpy.data.actions),
        "fps": (scene.render.fps, scene.render.fps_base),
        "range": (scene.frame_start, scene.frame_end, scene.frame_current),
    }
