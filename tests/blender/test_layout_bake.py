"""A walk baked onto an armature imported from another studio's layout (folded rest, a placeholder
root, 6 channels everywhere, centimetres) moves its bones exactly as the same bake on the original
layout's armature (issue 12): the armature keeps the file's rest, the standing pose stored on import
is what the walk stands on."""

import os
import sys

import numpy as np
import pytest

import support
from walktune import path_walk
from walktune.blender import clip_info, fcurves, rig_skeleton, walk_bake
from walktune.native import _native

sys.path.insert(0, os.path.join(support.REPO_ROOT, "tests", "support"))
import bvh_layouts  # noqa: E402

CMU_LIKE = os.path.join(support.REPO_ROOT, "tests", "data", "bvh", "skeletons", "cmu_like.bvh")
TOLERANCE_M = 1e-3
POINTS = [[0.0, 0.0, 0.0], [0.0, 2.5, 0.0], [1.0, 4.0, 0.0]]
SEGMENTS = [{"start_m": 0.0, "step_length_m": 0.65, "step_height_m": 0.1, "rise_m": 0.0}]


def _fixture_walk(folder):
    """A walk the procedure makes on the fixture skeleton, written as BVH (needs nothing outside)."""
    raw = _native.read_bvh(CMU_LIKE)
    clip = _native.import_clip(raw)
    walk = _native.synthesize(clip, _native.default_params(), 3, 36, 30.0)
    path = os.path.join(folder, "fixture_walk.bvh")
    _native.write_bvh(walk.raw, path)
    return path


def _bake(obj):
    rig = rig_skeleton.rig_clip(obj)
    walk = path_walk.walk(rig.clip, POINTS, SEGMENTS, fps=30.0)["clip"]
    walk_bake.bake_walk(obj, walk, rig)
    return walk


@pytest.mark.parametrize("clip", ["fixture", "cmu_07_01_walk.bvh"])
def test_a_studio_armature_bakes_the_same_walk(clip, tmp_path):
    source = _fixture_walk(str(tmp_path)) if clip == "fixture" else support.shared_clip(clip)
    studio = str(tmp_path / "studio.bvh")
    names = bvh_layouts.reexpress(source, "studio", studio, support.CMU_UNIT)
    original = support.walktune_import(source, scale=support.CMU_UNIT)
    scale, forward, up = bvh_layouts.import_options("studio")
    other = support.walktune_import(studio, scale=scale, axis_forward=forward, axis_up=up)
    assert "standing" in clip_info.load(other)
    # The armature keeps the file's folded rest: the thigh lies along file +X, not hanging down.
    bones = other.data.bones
    thigh = np.array(bones["LowerLeg_L"].head_local) - np.array(bones["UpperLeg_L"].head_local)
    assert abs(thigh[2]) < 0.1 * np.linalg.norm(thigh)

    walk = _bake(original)
    _bake(other)
    original_bones = list(_native.read_bvh(source).joint_names)
    frames = [1 + f for f in range(walk.frame_count)]
    heads = support.world_heads([original], frames, original_bones)[original.name]
    other_heads = support.world_heads([other], frames, names)[other.name]
    error = np.abs(heads - other_heads).max()
    assert error < TOLERANCE_M, "the studio armature's bones are %.3g m off the original's" % error
    # And both follow the walk (the bake itself is checked in test_walk_bake).
    assert np.abs(heads - walk.model_positions()).max() < TOLERANCE_M


def test_tuning_a_studio_armature_in_the_panel_fits_as_the_original(tmp_path):
    import bpy
    from walktune.blender import tuned_sets

    source = _fixture_walk(str(tmp_path))
    studio = str(tmp_path / "studio.bvh")
    names = bvh_layouts.reexpress(source, "studio", studio, support.CMU_UNIT)
    scale, forward, up = bvh_layouts.import_options("studio")
    fits, heads = [], []
    for path, bones, options in (
            (source, list(_native.read_bvh(source).joint_names), {"scale": support.CMU_UNIT}),
            (studio, names, {"scale": scale, "axis_forward": forward, "axis_up": up})):
        obj = support.walktune_import(path, **options)
        assert bpy.ops.walktune.tune(cycle=1, budget=600, seed=3, threads=1) == {'FINISHED'}
        (entry,) = tuned_sets.load(obj)
        fits.append(entry["params"]["fit"]["mpjpe_m"])
        assert bpy.ops.walktune.preview(cycles=1) == {'FINISHED'}
        frames = sorted({int(k.co[0]) for fc in fcurves.action_fcurves(obj) for k in fc.keyframe_points})
        heads.append(support.world_heads([obj], frames, bones)[obj.name])
    assert abs(fits[0] - fits[1]) < TOLERANCE_M, fits
    # The previewed walks (the tuned sets on each armature) move the bones alike.
    assert heads[0].shape == heads[1].shape
    assert np.abs(heads[0] - heads[1]).max() < TOLERANCE_M
