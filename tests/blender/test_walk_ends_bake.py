"""A walk that starts from standing and stops standing, baked through the Path Walk panel's settings
(start_mode, end_mode, hold_start, hold_end) onto a BVH-imported armature, the Rigify metarig and a
Rigify-generated rig:
walktune.walk_checks.measure_ends on the EVALUATED bone heads of the first and last frames (feet planted
side by side on their footprints, pelvis over their midpoint, every bone at rest), the holds standing
still, and mid-stride ends left as they were."""

import os

import bpy
import numpy as np
import pytest

import rigify_fixture
import support
from walktune import walk_checks
from walktune.blender import rig_skeleton, walk_props

CMU_LIKE = os.path.join(support.REPO_ROOT, "tests", "data", "bvh", "skeletons", "cmu_like.bvh")


def _path(rig, length_legs=5.0):
    """A straight Poly curve on the ground under the rig's rest feet, with two segments."""
    skeleton = rig_skeleton.rig_clip(rig)
    rest = skeleton.clip.model_positions()[0]
    matrix = np.array(rig.matrix_world)
    world = rest @ matrix[:3, :3].T + matrix[:3, 3]
    pelvis, ground = world[skeleton.roles["pelvis"]], float(world[:, 2].min())
    from walktune.native import _native

    leg = float(_native.leg_length(skeleton.clip)) * float(np.linalg.norm(matrix[:3, 0]))
    curve = bpy.data.curves.new("path", 'CURVE')
    curve.dimensions = '3D'
    spline = curve.splines.new('POLY')
    spline.points.add(1)
    spline.points[0].co = (pelvis[0], pelvis[1], ground, 1.0)
    spline.points[1].co = (pelvis[0], pelvis[1] + length_legs * leg, ground, 1.0)
    path = bpy.data.objects.new("path", curve)
    bpy.context.scene.collection.objects.link(path)
    walk_props.set_segments(path, [
        {"start_m": 0.0, "step_length_m": 0.8 * leg, "step_height_m": 0.12 * leg, "rise_m": 0.0},
        {"start_m": 2.5 * leg, "step_length_m": 0.6 * leg, "step_height_m": 0.2 * leg, "rise_m": 0.0}])
    return path


def _metarig():
    bpy.ops.preferences.addon_enable(module="rigify")
    bpy.ops.object.armature_human_metarig_add()
    return bpy.context.active_object


def _bvh_rig():
    return support.walktune_import(CMU_LIKE)


def _rigify_generated(tmp_path_factory):
    return rigify_fixture.generated_rig(tmp_path_factory.getbasetemp())[0]


def _bake(rig, start="STANDING", end="STANDING", hold_start=0, hold_end=0):
    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = 30, 1.0
    path = _path(rig)
    settings = scene.walktune_path_walk
    settings.rig, settings.path = rig, path
    settings.start_mode, settings.end_mode = start, end
    settings.hold_start, settings.hold_end = hold_start, hold_end
    assert bpy.ops.walktune.walk_bake() == {'FINISHED'}
    return support.baked_ends(rig, path)


@pytest.mark.parametrize("make_rig", [lambda _: _bvh_rig(), lambda _: _metarig(), _rigify_generated],
                         ids=["bvh_armature", "rigify_metarig", "rigify_generated"])
def test_a_baked_walk_starts_and_stops_standing(make_rig, tmp_path_factory):
    bpy.ops.wm.read_homefile(use_empty=True)
    rig = make_rig(tmp_path_factory)
    metrics, result, _ = _bake(rig)
    for name in ("start", "end"):
        m = metrics[name]
        print("%s %s: planted %.2f mm, arc gap %.2f mm, pelvis offset %.2f mm, fastest bone %.4f m/s"
              % (rig.name, name, 1000 * m["planted_m"], 1000 * m["arc_gap_m"], 1000 * m["pelvis_offset_m"],
                 m["joint_speed_m_s"]))
    assert walk_checks.end_failures(metrics) == []
    assert result["start"] == result["end"] == "standing"


def test_holds_stand_still_before_and_after_the_walk():
    bpy.ops.wm.read_homefile(use_empty=True)
    _, plain, plain_world = _bake(_bvh_rig())
    bpy.ops.wm.read_homefile(use_empty=True)
    metrics, result, world = _bake(_bvh_rig(), hold_start=6, hold_end=4)
    assert walk_checks.end_failures(metrics) == []
    assert result["frame_count"] == plain["frame_count"] + 10
    assert result["footsteps"][1]["contact_frame"] == 6
    # Every bone where it is on the walk's first (last) frame, and the walk itself unchanged.
    assert np.abs(world[:7] - world[6]).max() < 1e-5
    assert np.abs(world[-5:] - world[-5]).max() < 1e-5
    assert np.abs(world[6:-4] - plain_world).max() < 1e-5


def test_a_mid_stride_bake_is_cut_out_of_the_gait():
    bpy.ops.wm.read_homefile(use_empty=True)
    metrics, result, _ = _bake(_bvh_rig(), start="MID_STRIDE", end="MID_STRIDE")
    assert result["start"] == result["end"] == "mid-stride"
    failing = walk_checks.end_failures(metrics)
    assert any(line.startswith("start") for line in failing) and any(line.startswith("end") for line in failing)
    assert result["footsteps"][0]["arc_m"] < result["footsteps"][1]["arc_m"]


def test_batch_bake_start_stop_options(tmp_path, capsys):
    from walktune.blender import batch_commands

    for argv, message in ((["--start", "run"], "argument --start: invalid choice: 'run'"),
                          (["--hold-start", "-1"], "--hold-start: must be a whole number of frames"),
                          (["--hold-end", "2", "--end", "mid-stride"], "--hold-end: holds the standing pose")):
        status = batch_commands.run(["bake", "--rig", "r", "--path", "p", *argv])
        err = capsys.readouterr().err.strip().splitlines()
        assert status == 2 and err and message in err[-1] and err[-1].startswith("walktune batch"), (argv, err)
    bpy.ops.wm.read_homefile(use_empty=True)
    rig = _bvh_rig()
    _path(rig)
    out = tmp_path / "baked.blend"
    status = batch_commands.run(["bake", "--rig", rig.name, "--path", "path", "--end", "mid-stride",
                                 "--hold-start", "3", "--save", str(out)])
    assert status == 0, capsys.readouterr().err
    bpy.ops.wm.open_mainfile(filepath=str(out))
    settings = bpy.context.scene.walktune_path_walk
    assert (settings.start_mode, settings.end_mode, settings.hold_start) == ('STANDING', 'MID_STRIDE', 3)
    result = walk_props.stored_plan(bpy.data.objects["path"])
    assert result["end"] == "mid-stride" and result["footsteps"][1]["contact_frame"] == 3
