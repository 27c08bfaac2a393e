"""The path walk on a ground from the scene (issue 15, item 3): a collection with a floor, a low block
and a staircase the path's segments know nothing about. "Segments from ground" reads the segments off
it; `batch.py bake --ground` bakes the walk on it (its own Blender process); the baked rig's evaluated
bone heads are measured with walktune.walk_checks: every sole on the surface while planted, nothing
through it, every block and riser cleared by the margin, and planted joints on their footprints
without sliding."""

import os

import bpy
import numpy as np
import pytest

import support
from walktune import path_walk, walk_checks
from walktune.blender import ground_collection, rig_skeleton, walk_props

FIXTURES = os.path.join(support.REPO_ROOT, "tests", "data", "bvh", "skeletons")
CMU_LIKE = os.path.join(FIXTURES, "cmu_like.bvh")
SEGMENTS = [{"start_m": 0.0, "step_length_m": 0.6, "step_height_m": 0.08, "rise_m": 0.0}]
BLOCK = ((-0.5, 0.9, 0.0), (0.5, 1.25, 0.1))  # Across the path, 10 cm high.
RISER_M, TREAD_M, FIRST_RISER_Y, TREADS = 0.12, 0.35, 2.2, 4


def _box(name, lo, hi, collection):
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    vertices = [(x, y, z) for z in (z0, z1) for y in (y0, y1) for x in (x0, x1)]
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(vertices, [], faces)
    obj = bpy.data.objects.new(name, mesh)
    collection.objects.link(obj)
    return obj


def _metarig():
    bpy.ops.preferences.addon_enable(module="rigify")
    bpy.ops.object.armature_human_metarig_add()
    return bpy.context.active_object


def _terrain_scene(tmp_path, rig_kind="cmu_like"):
    """The scene, saved: the rig ("walker": an imported fixture or a Rigify metarig) at the origin, the
    path along +Y, the collection "terrain" (floor, block, stairs and a ceiling; the stairs in a nested
    collection, the floor a plane with a Solidify)."""
    scene = bpy.context.scene
    if rig_kind == "metarig":
        rig = _metarig()
    else:
        rig = support.walktune_import(os.path.join(FIXTURES, rig_kind + ".bvh"))
    rig.name = "walker"
    scene.render.fps, scene.render.fps_base = 30, 1.0
    curve = bpy.data.curves.new("path", 'CURVE')
    curve.dimensions = '3D'
    spline = curve.splines.new('POLY')
    spline.points.add(1)
    spline.points[0].co, spline.points[1].co = (0, 0, 0, 1), (0, 5.6, 0, 1)
    path = bpy.data.objects.new("path", curve)
    scene.collection.objects.link(path)
    walk_props.set_segments(path, SEGMENTS)

    terrain = bpy.data.collections.new("terrain")
    scene.collection.children.link(terrain)
    floor_mesh = bpy.data.meshes.new("floor")
    floor_mesh.from_pydata([(-2, -2, 0), (2, -2, 0), (2, 8, 0), (-2, 8, 0)], [], [(0, 1, 2, 3)])
    floor = bpy.data.objects.new("floor", floor_mesh)
    terrain.objects.link(floor)
    solid = floor.modifiers.new("solid", 'SOLIDIFY')  # Evaluated: the top stays at z = 0.
    solid.thickness, solid.offset = 0.05, -1.0
    _box("block", BLOCK[0], BLOCK[1], terrain)
    ceiling = bpy.data.meshes.new("ceiling")  # Overhead: more than a leg above the floor and the stairs.
    ceiling.from_pydata([(-2, -2, 2.6), (2, -2, 2.6), (2, 8, 2.6), (-2, 8, 2.6)], [], [(0, 1, 2, 3)])
    terrain.objects.link(bpy.data.objects.new("ceiling", ceiling))
    stairs = bpy.data.collections.new("stairs")
    terrain.children.link(stairs)
    for i in range(TREADS):
        _box("tread%d" % i, (-0.8, FIRST_RISER_Y + TREAD_M * i, 0.0), (0.8, 8.0, RISER_M * (i + 1)), stairs)
    settings = scene.walktune_path_walk
    settings.rig, settings.path, settings.ground_collection = rig, path, terrain
    settings.library = 'DEFAULT'
    blend = tmp_path / "terrain.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(blend), check_existing=False)
    return blend


def test_segments_from_ground_fill_the_path_from_the_collection(tmp_path):
    _terrain_scene(tmp_path)
    path = bpy.data.objects["path"]
    assert bpy.ops.walktune.walk_segments_from_ground() == {'FINISHED'}
    segments = walk_props.segments_of(path)
    rises = [round(s["rise_m"], 3) for s in segments]
    assert rises == [0.0, 0.1, 0.0] + [round(RISER_M * (i + 1), 3) for i in range(TREADS)], segments
    starts = [s["start_m"] for s in segments]
    assert starts[1:3] == pytest.approx([BLOCK[0][1], BLOCK[1][1]], abs=0.011)
    assert starts[3:] == pytest.approx([FIRST_RISER_Y + TREAD_M * i for i in range(TREADS)], abs=0.011)
    # A short stretch gets one step; every step clears at least the margin.
    assert segments[1]["step_length_m"] == pytest.approx(BLOCK[1][1] - BLOCK[0][1], abs=0.011)
    from walktune.native import _native

    leg = float(_native.leg_length(rig_skeleton.rig_clip(bpy.data.objects["walker"]).clip))
    assert all(s["step_height_m"] >= max(0.08, _native.GROUND_CLEARANCE_LEGS * leg) - 1e-4 for s in segments)
    # Without a ground collection it is not offered; with an empty one it says why.
    empty = bpy.data.collections.new("nothing")
    bpy.context.scene.collection.children.link(empty)
    bpy.context.scene.walktune_path_walk.ground_collection = empty
    with pytest.raises(RuntimeError, match="ground collection 'nothing' holds no mesh object with faces"):
        bpy.ops.walktune.walk_segments_from_ground()
    assert walk_props.segments_of(path) == segments
    with pytest.raises(RuntimeError, match="ground collection 'nothing' holds no mesh object with faces"):
        bpy.ops.walktune.walk_plan()  # Plan and Bake say so too, under the buttons.
    assert "holds no mesh object" in walk_props.current_error(path, bpy.data.objects["walker"])["message"]
    bpy.context.scene.walktune_path_walk.ground_collection = None
    assert not bpy.ops.walktune.walk_segments_from_ground.poll()


def test_plan_puts_the_footprints_on_the_collection(tmp_path):
    _terrain_scene(tmp_path)
    path = bpy.data.objects["path"]
    assert bpy.ops.walktune.walk_plan() == {'FINISHED'}
    plan = walk_props.stored_plan(path)
    assert plan["ground_collection"] == "terrain" and plan["ground_surface"]["triangles"] > 0
    surface = path_walk.ground_surface(ground_collection.world_ground(
        bpy.data.collections["terrain"], bpy.context.evaluated_depsgraph_get(), bpy.data.objects["walker"]))
    for step in plan["footsteps"]:
        x, y, z = step["position"]  # The rig stands at the origin, unrotated: armature space is the world's.
        assert z >= surface.cast(x, y, z + 0.5)[0] - 1e-9
    assert max(step["position"][2] for step in plan["footsteps"]) == pytest.approx(RISER_M * TREADS)


def test_ground_in_armature_space_leaves_out_the_rig_s_own_meshes(tmp_path):
    _terrain_scene(tmp_path)
    rig = bpy.data.objects["walker"]
    body = bpy.data.meshes.new("body")
    body.from_pydata([(0, 0, 0), (1, 0, 2), (0, 1, 2)], [], [(0, 1, 2)])
    body_obj = bpy.data.objects.new("body", body)
    body_obj.parent = rig
    bpy.data.collections["terrain"].objects.link(body_obj)
    rig.location = (0.5, -1.0, 0.0)
    rig.rotation_euler = (0.0, 0.0, np.pi / 2)  # Armature +X is world +Y.
    bpy.context.view_layer.update()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    _, _, names = ground_collection.world_mesh(bpy.data.collections["terrain"], depsgraph, rig)
    assert "body" not in names and {"floor", "block", "tread0", "ceiling"} <= set(names)
    world = path_walk.ground_surface(ground_collection.world_ground(bpy.data.collections["terrain"], depsgraph, rig))
    local = path_walk.ground_surface(ground_collection.armature_ground(bpy.data.collections["terrain"], depsgraph, rig))
    assert world.cast(0.0, 1.0, 1.0)[0] == pytest.approx(0.1)
    # The same block seen from the moved, turned rig: world (0, 1) is armature (2, 0.5).
    assert local.cast(2.0, 0.5, 1.0)[0] == pytest.approx(0.1)
    assert local.cast(0.5, 0.5, 1.0)[0] == pytest.approx(0.0)


def _joints_of(blend):
    bpy.ops.wm.open_mainfile(filepath=str(blend))
    rig, path = bpy.data.objects["walker"], bpy.data.objects["path"]
    result, bake = walk_props.stored_plan(path), walk_props.stored_bake(rig)
    assert result is not None and bake is not None and result["ground_collection"] == "terrain"
    skeleton = rig_skeleton.rig_clip(rig)
    keys = [(foot, joint) for foot in walk_checks.FEET for joint in walk_checks.JOINTS]
    names = [skeleton.bone_names[skeleton.roles["left" if foot == "L" else "right"][joint]] for foot, joint in keys]
    frames = [bake["frame_start"] + f for f in range(result["frame_count"])]
    world = support.world_heads([rig], frames, names)[rig.name]
    inverse = np.array(rig.matrix_world.inverted())
    local = world @ inverse[:3, :3].T + inverse[:3, 3]
    joints = {"L": {}, "R": {}}
    for column, (foot, joint) in enumerate(keys):
        joints[foot][joint] = local[:, column]
    ground = ground_collection.armature_ground(bpy.data.collections["terrain"], bpy.context.evaluated_depsgraph_get(),
                                               rig)
    return joints, result, bake, ground


# The Mixamo-named fixture is in centimetres: its armature space is not the world's metres.
@pytest.mark.parametrize("rig_kind", ["cmu_like", "metarig", "mixamo_like"])
def test_bake_with_ground_steps_on_the_blocks_and_stairs(tmp_path, rig_kind):
    blend = _terrain_scene(tmp_path, rig_kind)
    assert bpy.ops.walktune.walk_segments_from_ground() == {'FINISHED'}
    bpy.context.scene.walktune_path_walk.ground_collection = None  # The batch option sets it again.
    bpy.ops.wm.save_as_mainfile(filepath=str(blend), check_existing=False)
    baked = tmp_path / "terrain_baked.blend"
    run = support.batch("bake", "--rig", "walker", "--path", "path", "--ground", "terrain", "--save", str(baked),
                        blend=str(blend))
    assert run.returncode == 0, run.stdout + run.stderr
    assert "walktune bake: on the ground of collection terrain" in run.stdout, run.stdout

    joints, result, bake, ground = _joints_of(baked)
    assert bpy.context.scene.walktune_path_walk.ground_collection.name == "terrain"
    terrain = walk_checks.measure_terrain(joints, result, ground, scale=bake["scale"])
    print("terrain (%s): sole gap %.2f mm, penetration %.2f mm, smallest swing margin %.1f mm over %d swings" % (
        rig_kind, 1000 * terrain["sole_gap_m"], 1000 * terrain["penetration_m"],
        1000 * min(s["over_m"] for s in terrain["swings"]), len(terrain["swings"])))
    assert walk_checks.terrain_failures(terrain) == []
    # The block and the top tread are stepped on or over, the landing reached.
    tops = sorted({round(f["ground_z"], 3) for f in result["footsteps"]})
    assert tops[-1] == pytest.approx(RISER_M * TREADS, abs=1e-3)
    highest = [s["highest_ground_m"] for s in terrain["swings"]]
    assert any(abs(h - BLOCK[1][2]) < 1e-6 for h in highest), highest
    # The existing planted and slide checks, on the surface's heights.
    surface = path_walk.ground_surface(ground)
    checks = walk_checks.measure(joints, result, scale=bake["scale"],
                                 ground_height=lambda r, p: path_walk.ground_height(r, p, surface))
    print("planted %.4f mm, slide %.4f mm" % (1000 * checks["planted_distance_m"], 1000 * checks["stance_slide_m"]))
    assert walk_checks.failures(checks) == []
    assert checks["planted_distance_m"] < 1e-4 and checks["stance_slide_m"] < 1e-4


def test_bake_refuses_an_unknown_ground_collection(tmp_path):
    blend = _terrain_scene(tmp_path)
    run = support.batch("bake", "--rig", "walker", "--path", "path", "--ground", "terain", blend=str(blend))
    assert run.returncode == 2, run.stdout + run.stderr
    assert "--ground 'terain': no such collection in the scene (collections: stairs, terrain)" in run.stderr
    assert "walktune bake: 100%" not in run.stdout
