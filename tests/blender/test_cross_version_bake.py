"""One stepping-stone bake on three kinds of rig, written out for the comparison across Blender versions.

Each rig (walktune's import of the cmu_like fixture, the Rigify human metarig, a rig Rigify generated
from it) walks the stepping-stone sample scene's path with the default library, through the batch
bake command. On every version the stance feet must sit on their footprints within 1 mm; the
evaluated heads of the bones the walk drives, on every frame, go to
$WALKTUNE_CROSS_VERSION_DIR/bone_heads_<major>.<minor>.json, which tests/cross_version/ compares
between versions once each version's suite has run (scripts/test.sh sets the folder).
"""

import json
import os
import sys

import bpy
import numpy as np
import pytest

import rigify_fixture
import support
from test_walk_scenes import measure_baked
from walktune.blender import batch_commands, rig_skeleton

FOOTPRINT_TOLERANCE_M = 1e-3
OUTPUT_ENV = "WALKTUNE_CROSS_VERSION_DIR"
RIG_KINDS = ("bvh_import", "rigify_metarig", "rigify_generated")
_results = {}


def output_name(version):
    return "bone_heads_%d.%d.json" % tuple(version[:2])


@pytest.fixture(scope="module")
def stepping_stones(tmp_path_factory):
    folder = tmp_path_factory.mktemp("cross_version")
    sys.path.insert(0, os.path.join(support.REPO_ROOT, "sample_scenes"))
    try:
        import generate
    finally:
        sys.path.pop(0)
    generate.generate("stepping_stones", str(folder))
    return folder, str(folder / "stepping_stones.blend")


def _add_rig(kind, folder):
    """The rig of `kind` in the opened stepping-stone scene, standing at the path's start."""
    if kind == "bvh_import":
        return bpy.data.objects["walker"]
    if kind == "rigify_metarig":
        bpy.ops.preferences.addon_enable(module="rigify")
        bpy.ops.object.armature_human_metarig_add()
        return bpy.context.active_object
    rig, _metarig = rigify_fixture.generated_rig(folder)
    return rig


@pytest.mark.parametrize("kind", RIG_KINDS)
def test_stepping_stone_bake_puts_the_feet_on_their_footprints(stepping_stones, kind, capsys):
    folder, scene = stepping_stones
    if kind != "bvh_import":
        import addon_utils

        assert "rigify" in {m.__name__ for m in addon_utils.modules()}, (
            "Rigify is not in this Blender (%s), although it ships as a core add-on" % bpy.app.version_string)
    if kind == "rigify_generated":
        rigify_fixture.generated_rig(folder)  # Generating resets the file; the scene is opened after it.
    bpy.ops.wm.open_mainfile(filepath=scene)
    rig = _add_rig(kind, folder)
    rig_name = rig.name
    blend = str(folder / ("baked_%s.blend" % kind))
    bpy.ops.wm.save_as_mainfile(filepath=str(folder / ("scene_%s.blend" % kind)), check_existing=False)
    status = batch_commands.run(["bake", "--rig", rig_name, "--path", "path", "--save", blend])
    printed = capsys.readouterr()
    assert status == 0, printed.out + printed.err

    metrics, result, _joints, bake = measure_baked(blend, rig_name, "path")
    print("%s on Blender %s: %d frames, %d footprints, planted feet off by %.4f mm" % (
        kind, bpy.app.version_string, result["frame_count"], len(result["footsteps"]),
        1000 * metrics["planted_distance_m"]))
    assert metrics["planted_distance_m"] <= FOOTPRINT_TOLERANCE_M, (
        "%s: a planted foot is %.3f mm off its footprint" % (kind, 1000 * metrics["planted_distance_m"]))

    rig = bpy.data.objects[rig_name]
    bones = list(rig_skeleton.rig_clip(rig).bone_names)
    frames = [bake["frame_start"] + f for f in range(result["frame_count"])]
    heads = support.world_heads([rig], frames, bones)[rig.name]
    assert np.all(np.isfinite(heads)) and len(frames) > 30
    _results[kind] = {"bones": bones, "frames": frames, "heads": heads.round(9).tolist(),
                      "planted_distance_m": metrics["planted_distance_m"]}


def test_bone_heads_are_written_for_the_comparison_across_versions(tmp_path):
    missing = [k for k in RIG_KINDS if k not in _results]
    assert not missing, "the bakes of %s did not run or failed" % ", ".join(missing)
    folder = os.environ.get(OUTPUT_ENV) or str(tmp_path)
    os.makedirs(folder, exist_ok=True)
    from walktune.io.atomic import write_json_atomic

    path = os.path.join(folder, output_name(bpy.app.version))
    write_json_atomic(path, {"format": "walktune.cross_version_heads", "version": 1,
                             "blender": bpy.app.version_string, "rigs": _results})
    with open(path) as f:
        assert sorted(json.load(f)["rigs"]) == sorted(RIG_KINDS)
