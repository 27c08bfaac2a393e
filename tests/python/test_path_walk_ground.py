"""The walk on a ground from the scene without Blender: the "ground" document (mesh or height field)
validated with the field named, the walk cast onto it and measured with walk_checks.measure_terrain,
segments read off it, and the `walk` CLI taking it from PATH.json."""

import json
import os

import numpy as np
import pytest

from conftest import TEST_DATA_DIR, foot_tracks, run_cli

CMU_LIKE = os.path.join(TEST_DATA_DIR, "bvh", "skeletons", "cmu_like.bvh")
PATH = [[0.0, 0.0, 0.0], [0.0, 5.5, 0.0]]
FLAT = [{"start_m": 0.0, "step_length_m": 0.6, "step_height_m": 0.08}]
RISER_M, TREAD_M, FIRST_RISER_Y = 0.12, 0.35, 2.0


def staircase():
    """A floor and four steps the path's segments know nothing about, as a mesh document (lists)."""
    vertices, triangles = [], []

    def quad(*corners):
        k = len(vertices)
        vertices.extend([list(c) for c in corners])
        triangles.extend([[k, k + 1, k + 2], [k, k + 2, k + 3]])

    quad((-2, -2, 0), (2, -2, 0), (2, 7, 0), (-2, 7, 0))
    for i in range(4):
        z, y0 = RISER_M * (i + 1), FIRST_RISER_Y + TREAD_M * i
        quad((-1, y0, z), (1, y0, z), (1, 7, z), (-1, 7, z))
        quad((-1, y0, 0), (1, y0, 0), (1, y0, z), (-1, y0, z))
    return {"mesh": {"vertices": vertices, "triangles": triangles}}


@pytest.fixture(scope="module")
def clip(native):
    return native.import_clip(native.read_bvh(CMU_LIKE))


def _joints(native, clip, result):
    return foot_tracks(result["clip"].model_positions(), native.map_roles(clip.joint_names, clip.parents))


def _error(func, *args, **kwargs):
    from walktune.path_walk import PathWalkError

    with pytest.raises(PathWalkError) as info:
        func(*args, **kwargs)
    return str(info.value)


def _mesh(vertices=None, triangles=None):
    return {"mesh": {"vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]] if vertices is None else vertices,
                     "triangles": [[0, 1, 2]] if triangles is None else triangles}}


def _field(**kwargs):
    return {"height_field": dict({"origin": [0, 0], "cell_m": 0.5, "heights": [[0, 0], [0, 0]]}, **kwargs)}


@pytest.mark.parametrize("doc, expected", [
    ([], "P.json: ground: expected an object with \"mesh\" or \"height_field\""),
    ({}, "P.json: ground: expected exactly one of \"mesh\" and \"height_field\", found neither"),
    (dict(_mesh(), **_field()), "found mesh and height_field"),
    ({"meshes": {}}, "P.json: ground: unknown field 'meshes'"),
    ({"mesh": {"vertices": [[0, 0, 0]]}}, "P.json: ground.mesh.triangles: missing"),
    ({"mesh": dict(_mesh()["mesh"], normals=[])}, "P.json: ground.mesh: unknown field 'normals'"),
    (_mesh(vertices=[[0, 0, 0], [1, 0], [0, 1, 0]]), "P.json: ground.mesh.vertices[1]: expected [x, y, z]"),
    (_mesh(vertices=[[0, 0, 0], [1, 0, float("nan")], [0, 1, 0]]), "ground.mesh.vertices[1]: expected [x, y, z]"),
    (_mesh(vertices=[[0, 0, 0], [1, 0, True], [0, 1, 0]]), "ground.mesh.vertices[1]: expected [x, y, z]"),
    (_mesh(triangles=[[0, 1, 2], [0, 1, 3]]),
     "P.json: ground.mesh.triangles[1][2]: 3 is not a vertex index (there are 3 vertices)"),
    (_mesh(triangles=[[0, 1, -1]]), "ground.mesh.triangles[0][2]: -1 is not a vertex index"),
    (_mesh(triangles=[[0, 1, 1.5]]), "P.json: ground.mesh.triangles[0][2]: 1.5 is not a whole vertex index"),
    (_mesh(triangles=[[0, 1]]), "ground.mesh.triangles[0]: expected [i, j, k]"),
    (_mesh(vertices=[[0, 0, 0], [1, 0, 0], [2, 0, 0]]), "P.json: ground.mesh: triangles: all 1 triangles have no area"),
    (_field(origin=[0]), "P.json: ground.height_field.origin: expected [x0, y0]"),
    (_field(cell_m=0), "P.json: ground.height_field.cell_m: expected a positive number"),
    (_field(heights=[[0, 0]]), "ground.height_field.heights: at least 2 rows are needed"),
    (_field(heights=[[0, 0], [0, 0, 0]]), "ground.height_field.heights[1]: 3 values; every row needs the same"),
    (_field(heights=[[0, 0], [0, "x"]]), "ground.height_field.heights[1]: expected a row of finite heights"),
])
def test_ground_documents_are_validated_with_the_field_named(doc, expected):
    from walktune import path_walk

    assert expected in _error(path_walk.ground_surface, doc, "P.json")


def test_a_path_document_may_carry_a_ground(tmp_path):
    from walktune import path_walk

    doc = {"points": PATH, "segments": FLAT, "ground": _field()}
    points, segments = path_walk.path_from_json(doc, "P.json")
    assert len(points) == 2 and len(segments) == 1
    assert "height_field" in path_walk.ground_of_path_json(doc, "P.json")
    assert path_walk.ground_of_path_json({"points": PATH, "segments": FLAT}, "P.json") is None
    message = _error(path_walk.path_from_json, dict(doc, grund={}), "P.json")
    assert "unknown field 'grund' (known: points, segments, ground)" in message


def test_mesh_and_height_field_give_the_same_ground(native):
    from walktune import path_walk

    heights = [[0.05 * j + 0.02 * i + (0.1 if (i + j) % 3 == 0 else 0.0) for j in range(6)] for i in range(5)]
    field = path_walk.ground_surface({"height_field": {"origin": [-1.0, 2.0], "cell_m": 0.25, "heights": heights}})
    vertices = [[-1.0 + 0.25 * j, 2.0 + 0.25 * i, heights[i][j]] for i in range(5) for j in range(6)]
    triangles = []
    for i in range(4):
        for j in range(5):
            a, b, c, d = 6 * i + j, 6 * i + j + 1, 6 * (i + 1) + j + 1, 6 * (i + 1) + j
            triangles += [[a, b, c], [a, c, d]]
    mesh = path_walk.ground_surface({"mesh": {"vertices": vertices, "triangles": triangles}})
    xy = np.random.default_rng(3).uniform([-1.0, 2.0], [0.25, 3.0], size=(500, 2))
    assert np.allclose(field.heights(xy), mesh.heights(xy), atol=1e-12)
    assert np.isnan(field.heights(np.array([[5.0, 5.0]])))[0]
    z, normal, _ = field.cast(-0.9, 2.1)
    assert abs(z - heights[0][0]) < 0.1 and normal[2] > 0.9


def test_a_flat_ground_under_the_path_walks_as_without_one(native, clip):
    from walktune import path_walk

    flat = {"height_field": {"origin": [-3, -3], "cell_m": 1.0, "heights": [[0.0] * 7 for _ in range(11)]}}
    a = path_walk.walk(clip, PATH, FLAT)
    b = path_walk.walk(clip, PATH, FLAT, ground=flat)
    assert np.array_equal(a["clip"].model_positions(), b["clip"].model_positions())
    assert b["ground_surface"]["triangles"] == 2 * 6 * 10 and "ground_surface" not in a


def test_a_staircase_the_segments_do_not_know_is_climbed(native, clip):
    from walktune import path_walk, walk_checks

    ground = staircase()
    result = path_walk.walk(clip, PATH, FLAT, ground=ground)
    heights = sorted({round(f["ground_z"], 6) for f in result["footsteps"]})
    assert heights[0] == 0.0 and heights[-1] == pytest.approx(4 * RISER_M)
    assert len(heights) >= 3  # Some treads between the floor and the landing.
    joints = _joints(native, clip, result)
    metrics = walk_checks.measure_terrain(joints, result, ground)
    assert walk_checks.terrain_failures(metrics) == [], metrics
    assert metrics["margin_m"] == pytest.approx(native.GROUND_CLEARANCE_LEGS * result["leg_length_m"])
    assert len(metrics["swings"]) == len(result["swings"]) > 5
    # The planted and slide checks hold on the surface too (its heights as the ground).
    surface = path_walk.ground_surface(ground)
    checks = walk_checks.measure(joints, result, ground_height=lambda r, p: path_walk.ground_height(r, p, surface))
    assert walk_checks.failures(checks) == []
    # Without the surface, the path's ground is not this walk's: refused rather than answered wrongly.
    with pytest.raises(path_walk.PathWalkError, match="stood on a ground from the scene"):
        walk_checks.measure(joints, result)
    # Sunk by 2 cm, the same tracks fail on the sole and the penetration, naming them.
    sunk = {foot: {joint: track - [0, 0, 0.02] for joint, track in per.items()} for foot, per in joints.items()}
    problems = walk_checks.terrain_failures(walk_checks.measure_terrain(sunk, result, ground))
    assert any("planted sole" in p and "into the ground" in p for p in problems)
    assert any("through the ground" in p for p in problems)


def _ledge(edge_y, height, beyond=0.0):
    """A floor of `height` up to edge_y and one of `beyond` after it, as a mesh document: one step down
    (or up)."""
    return {"mesh": {"vertices": [[-1, -1, height], [1, -1, height], [1, edge_y, height], [-1, edge_y, height],
                                  [-1, edge_y, beyond], [1, edge_y, beyond], [1, 7, beyond], [-1, 7, beyond]],
                     "triangles": [[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]]}}


def _largest_leg_jump(native, clip, result, fps):
    from walktune import walk_checks

    roles = native.map_roles(clip.joint_names, clip.parents)
    legs = [roles[side][part] for side in ("left", "right") for part in ("hip", "knee", "ankle", "toe")]
    jumps = walk_checks.velocity_jumps(result["clip"].model_positions(), fps)[:, legs]
    return jumps.max(), int(np.argmax(jumps.max(axis=1)))


@pytest.mark.parametrize("edge_y", np.round(np.arange(1.9, 2.6, 0.06), 2))
def test_a_step_down_is_landed_past_its_edge_and_walked_without_a_velocity_jump(native, clip, edge_y):
    from walktune import path_walk

    # Wherever the edge falls between two footprints: the first footprint below keeps its heel clear
    # of the edge (it slides forward if it would land just past it, as far as its slide reaches), and
    # the foot reaches over and lowers: at 240 fps no leg joint's velocity jumps by 0.5 m/s. Before,
    # a heel landing flush with the riser dropped the 15 cm in the swing's last frames (9-14 m/s).
    result = path_walk.walk(clip, PATH, FLAT, ground=_ledge(edge_y, 0.15), fps=240.0)
    below = [s for s in result["footsteps"] if s["ground_z"] < 0.01]
    assert below and below[0]["position"][1] > edge_y, below[:1]
    sole = result["sole_m"][below[0]["foot"]]
    gap = below[0]["position"][1] - sole["heel_m"] - edge_y
    most = 0.15 * result["leg_length_m"]  # The planner's longest slide (kEdgeSlideLegs).
    assert gap > 0.04 or abs(below[0]["slid_m"]) > most - 0.005 * result["leg_length_m"], (gap, below[0]["slid_m"])
    jump, frame = _largest_leg_jump(native, clip, result, 240.0)
    assert jump < 0.5, "largest jump %.2f m/s at frame %d" % (jump, frame)


RISE_UP_M = 0.18
# The toes' room before a riser that rise needs: the swing climbs at most 1.2 m up per metre forward
# (the path walk's climbing slope), so 18 cm up wants 15 cm of level ground ahead of the toes' tip.
TOE_ROOM_M = RISE_UP_M / 1.2


@pytest.mark.parametrize("edge_y", np.round(np.arange(1.9, 2.6, 0.06), 2))
def test_a_step_up_leaves_the_toes_room_and_is_climbed_without_a_velocity_jump(native, clip, edge_y):
    from walktune import path_walk

    # Wherever the riser falls between two footprints, with a flat segment that knows nothing of it:
    # every footprint below keeps the tip of its toes room before the riser (it slides back, or onto
    # the step), and at 240 fps no leg joint's velocity jumps by 0.5 m/s. Before, a toe planted at the
    # riser lifted its 18 cm in a few frames (2-4 m/s at the worst positions).
    result = path_walk.walk(clip, PATH, FLAT, ground=_ledge(edge_y, 0.0, RISE_UP_M), fps=240.0)
    for k, step in enumerate(result["footsteps"]):
        if step["ground_z"] < 0.01:
            tip = step["position"][1] + result["sole_m"][step["foot"]]["front_m"]
            assert edge_y - tip > TOE_ROOM_M - 0.005, (k, edge_y - tip, step["slid_m"])
    assert max(s["ground_z"] for s in result["footsteps"]) == pytest.approx(RISE_UP_M)
    jump, frame = _largest_leg_jump(native, clip, result, 240.0)
    assert jump < 0.5, "largest jump %.2f m/s at frame %d" % (jump, frame)


def boxes(*corners):
    """Axis-aligned boxes (each (min, max) corners) as one mesh document: their tops and sides."""
    vertices, triangles = [], []
    for lo, hi in corners:
        k = len(vertices)
        for z in (lo[2], hi[2]):
            vertices += [[lo[0], lo[1], z], [hi[0], lo[1], z], [hi[0], hi[1], z], [lo[0], hi[1], z]]
        triangles += [[k + 4, k + 5, k + 6], [k + 4, k + 6, k + 7]]
        for a, b in ((0, 1), (1, 2), (2, 3), (3, 0)):
            triangles += [[k + a, k + b, k + 4 + b], [k + a, k + 4 + b, k + 4 + a]]
    return {"mesh": {"vertices": vertices, "triangles": triangles}}


def treads(y, rows):
    """Boxes 1.2 m wide along +Y from y, one per (height, depth) row, each beginning where the last ends:
    treads, landings, blocks. Returns the boxes and the y after the last."""
    run = []
    for height, depth in rows:
        run.append(((-0.6, y, 0.0), (0.6, y + depth, height)))
        y += depth
    return run, y


def blocks_and_stairs():
    """A 9 m run over four low blocks and three steps up to a landing and two down: the terrain sample
    scene's layout (sample_scenes/generate.py), which that scene builds in Blender."""
    run = [((-1.5, -1.5, -0.2), (1.5, 10.5, 0.0)),
           ((-0.5, 1.4, 0.0), (0.4, 2.0, 0.04)), ((-0.3, 2.0, 0.0), (0.6, 2.5, 0.08)),
           ((-0.6, 2.5, 0.0), (0.2, 3.3, 0.03)), ((-0.4, 3.3, 0.0), (0.5, 3.8, 0.06))]
    tread = 0.32
    stairs, _ = treads(5.2, ((0.12, tread), (0.24, tread), (0.36, tread), (0.36, 1.0), (0.24, tread), (0.12, tread)))
    return boxes(*run, *stairs)


TERRAIN_SEGMENT = {"start_m": 0.0, "step_length_m": 0.65, "step_height_m": 0.12, "rise_m": 0.0}


def _walk_from_the_ground(native, skeleton, ground, path):
    """(clip, segments, result): the fixture skeleton `skeleton` walked along `path` at 240 fps on
    `ground`, its segments filled from the ground as the panel's Segments from Ground does."""
    from walktune import path_walk

    clip = native.import_clip(native.read_bvh(os.path.join(TEST_DATA_DIR, "bvh", "skeletons", skeleton)))
    leg = native.leg_length(clip)
    segments = path_walk.segments_from_ground(path, ground, template=[TERRAIN_SEGMENT],
                                              margin_m=native.GROUND_CLEARANCE_LEGS * leg,
                                              reach_m=native.GROUND_REACH_LEGS * leg)
    return clip, segments, path_walk.walk(clip, path, segments, ground=ground, fps=240.0)


@pytest.mark.parametrize("skeleton", ["cmu_like.bvh", "mixamo_like.bvh", "rigify_metarig.bvh"])
def test_blocks_and_stairs_with_segments_from_the_ground_are_walked_without_a_velocity_jump(native, skeleton):
    from walktune import walk_checks

    # At 240 fps, where a jump is a kink and not a foot's landing, no joint's velocity jumps by 0.5 m/s
    # at a segment boundary, the start or the stop. Before, the swing leaving the floor for the first
    # stair turned the floors' lift within two frames there (0.7-0.9 m/s at a knee).
    clip, segments, result = _walk_from_the_ground(native, skeleton, blocks_and_stairs(),
                                                   [[0.0, 0.0, 0.0], [0.0, 9.0, 0.0]])
    assert len(segments) > 10
    measured = walk_checks.measure_smoothness(result["clip"].model_positions(), 240.0,
                                              native.map_roles(clip.joint_names, clip.parents), result)
    assert len(measured["velocity_jumps"]) == len(segments) + 1  # Each boundary, the start and the stop.
    assert measured["largest_velocity_jump"]["value"] < 0.5, measured["largest_velocity_jump"]


@pytest.mark.parametrize("skeleton", ["cmu_like.bvh", "mixamo_like.bvh", "rigify_metarig.bvh"])
@pytest.mark.parametrize("depth", [0.60, 0.65, 0.70, 0.75])
def test_a_swing_over_a_block_comes_down_onto_the_lower_ground_beyond_it_without_a_velocity_jump(native, skeleton,
                                                                                                 depth):
    # A 17 cm block, one step deep, with 6 cm ground beyond it: one foot stands on the block while the
    # other swings from the floor over it and lands past its far edge, below the block but above its
    # own take-off. That swing steps down as much as one leaving the block would, so it reaches over
    # the edge and lowers as they do: at 240 fps no leg joint jumps by 0.5 m/s. Before, only a take-off
    # higher than the landing counted as a step down; this foot came down in the swing's last frames
    # (0.65-0.89 m/s, the worst fixture at each depth from 65 to 75 cm).
    run, _ = treads(2.0, [(0.17, depth), (0.06, 3.0)])
    ground = boxes(((-1.5, -1.5, -0.2), (1.5, 8.0, 0.0)), *run)
    clip, _, result = _walk_from_the_ground(native, skeleton, ground, [[0.0, 0.0, 0.0], [0.0, 5.5, 0.0]])
    edge = 2.0 + depth
    over = [s for s in result["swings"] if result["footsteps"][s["from_step"]]["position"][1] < 2.0 < edge
            < result["footsteps"][s["to_step"]]["position"][1]]
    assert over and result["footsteps"][over[0]["to_step"]]["ground_z"] == pytest.approx(0.06), over
    jump, frame = _largest_leg_jump(native, clip, result, 240.0)
    assert jump < 0.5, "largest jump %.2f m/s at frame %d" % (jump, frame)


def test_plan_gives_the_footprints_the_walk_stands_on(clip):
    from walktune import path_walk

    planned = path_walk.plan(clip, PATH, FLAT, ground=staircase())
    walked = path_walk.walk(clip, PATH, FLAT, ground=staircase())
    for key in ("position", "toe_position", "ground_z", "pitch_rad"):
        assert [f[key] for f in planned["footsteps"]] == [f[key] for f in walked["footsteps"]], key
    assert planned["ground_surface"] == walked["ground_surface"]


def test_measure_terrain_refuses_a_walk_without_a_margin(native, clip):
    from walktune import path_walk, walk_checks

    result = path_walk.walk(clip, PATH, FLAT)
    with pytest.raises(walk_checks.WalkCheckError, match="margin_m"):
        walk_checks.measure_terrain(_joints(native, clip, result), result, staircase())


def test_segments_from_the_ground_follow_its_risers(native):
    from walktune import path_walk

    segments = path_walk.segments_from_ground(PATH, staircase(), template=FLAT, margin_m=0.1)
    assert [s["rise_m"] for s in segments] == pytest.approx([0.0, 0.12, 0.24, 0.36, 0.48])
    starts = [s["start_m"] for s in segments]
    assert starts[0] == 0.0
    assert starts[1:] == pytest.approx([FIRST_RISER_Y + TREAD_M * i for i in range(4)], abs=0.011)
    assert [s["step_length_m"] for s in segments[1:4]] == pytest.approx([TREAD_M] * 3, abs=0.011)
    assert all(s["step_height_m"] == 0.1 for s in segments)  # The template's 0.08 is under the margin.
    path_walk.segments_from_json({"segments": segments}, "from ground")  # A valid SEG.json.


def _with_ceiling(ground, z=2.4):
    mesh = ground["mesh"]
    k = len(mesh["vertices"])
    return {"mesh": {"vertices": mesh["vertices"] + [[-3, -3, z], [3, -3, z], [3, 8, z], [-3, 8, z]],
                     "triangles": mesh["triangles"] + [[k, k + 1, k + 2], [k, k + 2, k + 3]]}}


def test_a_ceiling_is_overhead_for_the_walk_its_checks_and_its_segments(native, clip):
    from walktune import path_walk, walk_checks

    room = _with_ceiling(staircase())
    a = path_walk.walk(clip, PATH, FLAT, ground=staircase())
    b = path_walk.walk(clip, PATH, FLAT, ground=room)
    assert np.array_equal(a["clip"].model_positions(), b["clip"].model_positions())
    metrics = walk_checks.measure_terrain(_joints(native, clip, b), b, room)
    assert walk_checks.terrain_failures(metrics) == []
    reach = native.GROUND_REACH_LEGS * a["leg_length_m"]
    assert path_walk.segments_from_ground(PATH, room, FLAT, reach_m=reach) == \
        path_walk.segments_from_ground(PATH, staircase(), FLAT, reach_m=reach)
    # Without a reach the highest surface counts: the ceiling.
    assert path_walk.segments_from_ground(PATH, room, FLAT)[0]["rise_m"] == pytest.approx(2.4)


def test_walk_cli_walks_on_the_ground_of_the_path_document(native, tmp_path):
    path = tmp_path / "PATH.json"
    path.write_text(json.dumps({"points": PATH, "segments": FLAT, "ground": staircase()}))
    out, steps = tmp_path / "walk.bvh", tmp_path / "F.json"
    result = run_cli("walk", "--path", str(path), "--skeleton", CMU_LIKE, "-o", str(out),
                     "--footsteps-json", str(steps))
    assert result.returncode == 0, result.stderr
    assert "ground from %s: 18 triangles" % path in result.stdout
    doc = json.loads(steps.read_text())
    assert max(f["ground_z"] for f in doc["footsteps"]) == pytest.approx(4 * RISER_M)
    assert all("pitch_rad" in f for f in doc["footsteps"])


def test_walk_cli_refuses_a_bad_ground_naming_the_field(tmp_path):
    ground = staircase()
    ground["mesh"]["triangles"][5][1] = 99
    path = tmp_path / "PATH.json"
    path.write_text(json.dumps({"points": PATH, "segments": FLAT, "ground": ground}))
    out = tmp_path / "walk.bvh"
    result = run_cli("walk", "--path", str(path), "--skeleton", CMU_LIKE, "-o", str(out))
    assert result.returncode == 2
    assert "%s: ground.mesh.triangles[5][1]: 99 is not a vertex index" % path in result.stderr
    assert not out.exists()
    # A slope steeper than a foot is pitched to is refused, naming the footprint.
    steep = {"height_field": {"origin": [-2, -2], "cell_m": 1.0,
                              "heights": [[0.6 * max(0.0, i - 3) for _ in range(5)] for i in range(10)]}}
    path.write_text(json.dumps({"points": PATH, "segments": FLAT, "ground": steep}))
    result = run_cli("walk", "--path", str(path), "--skeleton", CMU_LIKE, "-o", str(out))
    assert result.returncode == 2 and "ground: footprint" in result.stderr and "steeper than the 20.0" in result.stderr
    assert not out.exists()


@pytest.mark.parametrize("skeleton", ["cmu_like.bvh", "mixamo_like.bvh", "rigify_metarig.bvh"])
def test_stairs_of_ordinary_treads_are_climbed_a_riser_a_step(native, skeleton):
    # 28 cm treads and 17 cm risers, one step per tread from the ground: a footprint that wants room for
    # its toes before the next riser does not slide onto that tread (a step of two risers, which the
    # planner refuses), so the walk is planned and no step climbs more than one riser. The treads are
    # too short for that room, so a foot lifts off with its toes near the next riser: their floor rises
    # ahead of it at the swing's climbing slope, and the foot lifts before it moves forward. At 240 fps
    # no leg joint jumps by 0.5 m/s. Moving forward at once, the toes rose the riser's height in a few
    # frames (0.48-0.76 m/s on the three skeletons; 1.06 and 1.23 on two of them with the floor rising
    # at the riser's face).
    tread, riser = 0.28, 0.17
    flight, _ = treads(2.0, [(riser * (k + 1), tread) for k in range(5)] + [(5 * riser, 3.1)])
    ground = boxes(((-1.5, -1.5, -0.2), (1.5, 6.5, 0.0)), *flight)
    clip, _, result = _walk_from_the_ground(native, skeleton, ground, [[0.0, 0.0, 0.0], [0.0, 5.0, 0.0]])
    heights = [f["ground_z"] for f in result["footsteps"]]
    assert max(heights) == pytest.approx(5 * riser)
    assert max(abs(b - a) for a, b in zip(heights, heights[1:])) < riser + 0.005, heights
    jump, frame = _largest_leg_jump(native, clip, result, 240.0)
    assert jump < 0.5, "largest jump %.2f m/s at frame %d" % (jump, frame)


@pytest.mark.parametrize("skeleton", ["cmu_like.bvh", "mixamo_like.bvh", "rigify_metarig.bvh"])
def test_shallow_stairs_up_and_down_are_walked_without_a_velocity_jump(native, skeleton):
    # 40 cm treads and 10 cm risers, five up to a landing and four down, segments from the ground: at
    # 240 fps no leg joint jumps by 0.5 m/s. With the smoothing's taps 21 ms apart, a toe going down
    # turned its pitch in steps, one per tap, and jumped 1.13 m/s (`cmu_like`).
    tread, riser = 0.40, 0.10
    flights, end = treads(2.0, [(riser * k, tread) for k in range(1, 6)] + [(5 * riser, 1.0)] +
                          [(riser * k, tread) for k in range(4, 0, -1)])
    ground = boxes(((-1.5, -1.5, -0.2), (1.5, 10.5, 0.0)), *flights)
    clip, _, result = _walk_from_the_ground(native, skeleton, ground, [[0.0, 0.0, 0.0], [0.0, end + 1.5, 0.0]])
    assert max(f["ground_z"] for f in result["footsteps"]) == pytest.approx(5 * riser)
    jump, frame = _largest_leg_jump(native, clip, result, 240.0)
    assert jump < 0.5, "largest jump %.2f m/s at frame %d" % (jump, frame)
