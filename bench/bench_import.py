"""BVH import into Blender: walktune.import_bvh against Blender's bundled importer, same file, one run.

    blender -b --factory-startup --python bench/bench_import.py -- [CLIP.bvh] [--repeat N]

Default clip: the longest shared one, ../shared/mocap/cmu_03_04_walk_uneven_terrain.bvh. Each importer
runs N times (default 3) through its operator in a fresh empty scene with the same options (CMU unit
scale, -Z forward, Y up, native rotation order, scene settings untouched); the best time of each is
reported with their ratio, then the joint positions of the two results are compared on every frame. Target: >= 5x.
"""

import argparse
import builtins
import os
import sys
import time

import bpy

REPO_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_CLIP = os.path.join(REPO_ROOT, "..", "shared", "mocap", "cmu_03_04_walk_uneven_terrain.bvh")
CMU_UNIT = 0.056444


def _args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="bench_import")
    parser.add_argument("clip", nargs="?", default=DEFAULT_CLIP)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--scale", type=float, default=CMU_UNIT, help="metres per file unit for both importers")
    parser.add_argument("--compare-every", type=int, default=1, help="compare positions on every Nth frame")
    return parser.parse_args(argv)


def _bundled(path, scale):
    # Through its operator, as a user runs it, like walktune's below (both then pay the same
    # depsgraph update after the operator).
    from io_anim_bvh import import_bvh

    # Python 3.11 removed the 'U' open mode that Blender 3.4's bundled importer still asks for.
    import_bvh.open = lambda p, mode="r", *a, **k: builtins.open(p, mode.replace("U", ""), *a, **k)
    result = bpy.ops.import_anim.bvh(filepath=path, global_scale=scale, rotate_mode="NATIVE", frame_start=1,
                                     axis_forward="-Z", axis_up="Y", update_scene_fps=False,
                                     update_scene_duration=False)
    assert result == {"FINISHED"}, result


def _walktune(path, scale):
    result = bpy.ops.walktune.import_bvh(filepath=path, scale=scale, rotate_mode="NATIVE", frame_start=1,
                                         update_scene_fps=False, update_scene_duration=False)
    assert result == {"FINISHED"}, result


def _best_of(label, function, path, scale, repeat):
    # Wall time is what a user waits; process CPU time is printed too because on a shared, loaded
    # machine it is the steadier of the two.
    walls, cpus = [], []
    for _ in range(repeat):
        bpy.ops.wm.read_factory_settings(use_empty=True)
        started, started_cpu = time.perf_counter(), time.process_time()
        function(path, scale)
        walls.append(time.perf_counter() - started)
        cpus.append(time.process_time() - started_cpu)
    print("%-9s best %.3f s wall (%s), %.3f s CPU" % (
        label, min(walls), ", ".join("%.3f" % t for t in walls), min(cpus)), flush=True)
    return min(walls), min(cpus)


def _max_position_difference(path, scale, every):
    import numpy as np

    bpy.ops.wm.read_factory_settings(use_empty=True)
    _bundled(path, scale)
    (theirs,) = [o for o in bpy.data.objects if o.type == "ARMATURE"]
    _walktune(path, scale)
    ours = bpy.context.view_layer.objects.active
    from walktune.blender import clip_info

    frame_count = clip_info.load(ours)["frame_count"]
    names = [b.name for b in ours.pose.bones]
    worst = 0.0
    scene = bpy.context.scene
    for frame in range(1, frame_count + 1, every):
        scene.frame_set(frame)
        a = np.array([tuple(ours.matrix_world @ ours.pose.bones[n].head) for n in names])
        b = np.array([tuple(theirs.matrix_world @ theirs.pose.bones[n].head) for n in names])
        worst = max(worst, float(np.abs(a - b).max()))
    return worst, frame_count


def main():
    args = _args()
    path = os.path.abspath(args.clip)
    if not os.path.isfile(path):
        print("bench_import: clip %s not found (the shared clips live in ../shared/mocap/)" % path, file=sys.stderr)
        return 2
    sys.path.insert(0, os.path.join(REPO_ROOT, "addon"))
    import walktune

    walktune.register()
    print("bench_import: %s (%d bytes), Blender %s, best of %d" % (
        os.path.basename(path), os.path.getsize(path), bpy.app.version_string, args.repeat), flush=True)
    ours = _best_of("walktune", _walktune, path, args.scale, args.repeat)
    theirs = _best_of("bundled", _bundled, path, args.scale, args.repeat)
    print("ratio     bundled / walktune = %.1fx wall, %.1fx CPU (target >= 5x)" % (
        theirs[0] / ours[0], theirs[1] / ours[1]), flush=True)
    worst, frames = _max_position_difference(path, args.scale, args.compare_every)
    print("positions max difference %.3g m over %d frames (every %d)" % (worst, frames, args.compare_every), flush=True)
    return 0


sys.exit(main())
