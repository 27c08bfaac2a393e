"""Acceptance of the walk along a path (issue 7) on the sample scenes, baked headless.

sample_scenes/generate.py writes the eight scenes; each is baked by the batch command (its own Blender
process, as a pipeline would), and the baked rig's EVALUATED bone heads are read back here, frame by
frame, through the rig's matrix_world. walktune.walk_checks measures them against the footprints the
bake stored on the path: every planted ankle and toe within 1 cm of its footprint, stance slide at most
5 mm, every swing clearing its segment's step height to within 1 cm, no ankle or toe more than 1 cm
through the ground or a stair; each walk starts and stops standing (walk_checks.measure_ends on every
bone). The same on armatures of subjects the default library was not tuned on: the fixture skeletons,
and a shared CMU clip of subject 03 (skipped when ../shared/mocap is absent); and on a Rigify metarig
and a Rigify-generated rig in every scene walktune's BVH import walks. No foot goes into the corridor's
walls or the room's furniture.

Each walk's smoothness figure (walk_checks.measure_smoothness: peak joint accelerations against the
CMU walks in ../shared/mocap/ nearest its speed, velocity jumps at segment boundaries, start and stop)
is printed (-s) with its own consistency asserted; so is the same walk generated at 240 fps, where a
velocity jump is a kink and not a foot's quick landing, and there no joint jumps by 0.5 m/s (docs/walk.md,
"Smoothness", has both against the targets). Without ../shared/mocap/ it is printed without the MoCap
ratio.
"""

import json
import os

import bpy
import numpy as np
import pytest

import support
from walktune import path_walk, walk_checks
from walktune.blender import ground_collection, rig_skeleton, walk_ops, walk_props

GENERATE = os.path.join(support.REPO_ROOT, "sample_scenes", "generate.py")
SCENES = ("stepping_stones", "obstacle", "stairs", "curved_path", "l_corridor", "u_turn", "start_stop", "terrain")
FIXTURES = os.path.join(support.REPO_ROOT, "tests", "data", "bvh", "skeletons")
# The rate the walk is also read at for its velocity jumps: at the scenes' 30 fps a foot's landing (3 m/s
# to rest in 0.1 s) spans the three frames the jump measure needs to tell a kink from an acceleration.
FINE_FPS = 240.0
# What the fine-rate jumps stay under on every scene and rig: the 0.5 m/s (docs/walk.md,
# "Smoothness"; before the swing's kinks were taken out they reached 3.5 m/s on the U-turn, 33 on the
# terrain, and 0.82 there until the floors' lift stopped turning where a riser came into its reach).
FINE_JUMP_BOUND_MPS = 0.5
# A CMU subject whose walks are not in the default library (its provenance lists subjects 2, 5, 7, 8, 143).
OTHER_SUBJECT_CLIP = "cmu_03_01_walk_uneven_terrain.bvh"


def _blender(*args, blend=None, timeout=300):
    return support.blender(*args, blend=blend, timeout=timeout)


@pytest.fixture(scope="module")
def scenes(tmp_path_factory):
    out = tmp_path_factory.mktemp("sample_scenes")
    run = _blender("--python", GENERATE, "--", str(out))
    assert run.returncode == 0, run.stdout + run.stderr
    with open(out / "scenes.json") as f:
        manifest = json.load(f)
    assert sorted(manifest["scenes"]) == sorted(SCENES)
    return out, manifest["scenes"]


def test_sample_scenes_open_with_their_footprints_on_the_ground(scenes):
    # Before any Plan: what the viewport draws on opening is the stored plan through the rig's matrix.
    from walktune.blender import curve_path

    out, manifest = scenes
    for name, entry in sorted(manifest.items()):
        bpy.ops.wm.open_mainfile(filepath=str(out / entry["blend"]))
        rig, path = bpy.data.objects[entry["rig"]], bpy.data.objects[entry["path"]]
        plan = walk_props.stored_plan(path)
        assert plan is not None and plan["footsteps"], "%s: no stored footprints" % name
        matrix = np.array(rig.matrix_world)
        world_path = curve_path.world_points(path)
        ground_of_scene = _baked_ground(rig)
        if ground_of_scene is not None:
            # On a ground from the scene: each footprint on the surface under it (armature space).
            surface = path_walk.ground_surface(ground_of_scene)
            scale = float(np.linalg.norm(matrix[:3, 0]))
            for k, step in enumerate(plan["footsteps"]):
                for key in ("position", "toe_position"):
                    ground = path_walk.ground_height(plan, step[key], surface)
                    assert abs(step[key][2] - ground) * scale < 0.01, (
                        "%s: footprint %d's %s is %.3f m above the ground" % (
                            name, k, key, (step[key][2] - ground) * scale))
            continue
        for k, step in enumerate(plan["footsteps"]):
            rise = plan["requested_segments"][step["segment"]]["rise_m"]
            for key in ("position", "toe_position"):
                world = matrix[:3, :3] @ np.array(step[key]) + matrix[:3, 3]
                nearest = world_path[np.argmin(np.linalg.norm(world_path[:, :2] - world[:2], axis=1))]
                ground = nearest[2] + rise
                assert abs(world[2] - ground) < 0.01, "%s: footprint %d's %s is %.3f m above the ground" % (
                    name, k, key, world[2] - ground)


def _bake(blend, rig, path, out, *options):
    run = support.batch("bake", "--rig", rig, "--path", path, *options, "--save", str(out), blend=str(blend))
    assert run.returncode == 0, run.stdout + run.stderr
    assert "walktune bake: 100%" in run.stdout and "walktune bake: action " in run.stdout, run.stdout
    return run


def _default_library_subjects():
    from walktune.io.library_file import load_default_library

    return {s["provenance"]["clip"].split("_")[1] for s in load_default_library().samples}


def measure_baked(blend, rig_name="walker", path_name="path"):
    """walk_checks metrics of the baked rig in `blend`, from its evaluated bone heads, with the walk
    result the bake stored on the path; also the result, the world tracks and the bake record."""
    return measure_baked_smoothness(blend, rig_name, path_name)[:4]


def measure_baked_smoothness(blend, rig_name="walker", path_name="path"):
    """measure_baked's four and the smoothness figure (walk_checks.measure_smoothness) of the same
    evaluated bone heads, every joint of the walk skeleton, in world metres."""
    bpy.ops.wm.open_mainfile(filepath=str(blend))
    rig, path = bpy.data.objects[rig_name], bpy.data.objects[path_name]
    result = walk_props.stored_plan(path)
    bake = walk_props.stored_bake(rig)
    assert result is not None and bake is not None, "the bake stored no plan or record"
    assert result["rig"] == rig_name and result["frame_count"] == bake["frame_count"]
    skeleton = rig_skeleton.rig_clip(rig)
    names = {(foot, joint): skeleton.bone_names[skeleton.roles[side][joint]]
             for foot, side in (("L", "left"), ("R", "right")) for joint in walk_checks.JOINTS}
    keys = sorted(names)
    frames = [bake["frame_start"] + f for f in range(result["frame_count"])]
    # Every joint of the walk skeleton, the feet first: the smoothness figure measures them all.
    bones = [names[k] for k in keys] + skeleton.bone_names
    world = support.world_heads([rig], frames, bones)[rig.name]
    inverse = np.array(rig.matrix_world.inverted())
    local = world @ inverse[:3, :3].T + inverse[:3, 3]
    joints, world_joints = {"L": {}, "R": {}}, {"L": {}, "R": {}}
    for column, (foot, joint) in enumerate(keys):
        joints[foot][joint] = local[:, column]
        world_joints[foot][joint] = world[:, column]
    # A walk on a ground from the scene is measured on that ground (the path's height is not it).
    ground = _baked_ground(rig)
    if ground is None:
        metrics = walk_checks.measure(joints, result, scale=bake["scale"])
    else:
        surface = path_walk.ground_surface(ground)
        metrics = walk_checks.measure(joints, result, scale=bake["scale"],
                                      ground_height=lambda r, p: path_walk.ground_height(r, p, surface))
        metrics["terrain"] = walk_checks.measure_terrain(joints, result, ground, scale=bake["scale"])
    render = bpy.context.scene.render
    smoothness = walk_checks.measure_smoothness(world[:, len(keys):], render.fps / render.fps_base,
                                                skeleton.roles, result, reference=_mocap_reference())
    smoothness["fine_rate"] = _fine_rate_jumps(rig_name, path_name, bake)
    return metrics, result, world_joints, bake, smoothness


def _fine_rate_jumps(rig_name, path_name, bake):
    """The velocity-jump windows of the same walk (the bake's inputs, read from the scene as the bake
    reads them) generated at FINE_FPS on the rig's skeleton: the procedure's motion, not the keys."""
    inputs = walk_ops.WalkInputs(bpy.context, rig_name, path_name)
    fine = inputs.walk(fps=FINE_FPS)
    measured = walk_checks.measure_smoothness(fine["clip"].model_positions(), FINE_FPS, inputs.skeleton.roles, fine,
                                              scale=bake["scale"])
    return {"fps": FINE_FPS, "velocity_jumps": measured["velocity_jumps"],
            "largest_velocity_jump": measured["largest_velocity_jump"],
            "segments": len(fine["segments"]), "duration_s": fine["frame_count"] / FINE_FPS}


def _ground_options(entry):
    # The terrain scene's one flat segment knows nothing of its blocks and stairs: its segments come
    # from the ground, as the panel's Segments from Ground fills them.
    if not entry.get("terrain_collection"):
        return ()
    return ("--ground", entry["terrain_collection"], "--segments-from-ground")


def _baked_ground(rig):
    """The Path Walk panel's Ground of the open scene in the rig's armature space, or None."""
    collection = bpy.context.scene.walktune_path_walk.ground_collection
    if collection is None:
        return None
    return ground_collection.armature_ground(collection, bpy.context.evaluated_depsgraph_get(), rig)


_reference = {}


def _mocap_reference():
    """walk_checks.mocap_reference of ../shared/mocap/ at the scenes' 30 fps, or None without it (the
    smoothness figure is then printed without its MoCap ratio)."""
    if "value" not in _reference:
        folder = support.SHARED_MOCAP_DIR
        _reference["value"] = walk_checks.mocap_reference(folder, 30.0) if os.path.isdir(folder) else None
    return _reference["value"]


def _smoothness_summary(name, smoothness):
    jump = smoothness["largest_velocity_jump"]
    windows = "; ".join("%s %.2f (%s, frame %d; pelvis %.2f)" % (
        w["event"], w["value"], w["joint"], w["frame"], w["per_role"]["pelvis"]["value"])
        for w in smoothness["velocity_jumps"])
    line = "%s smoothness: %.2f m/s; largest velocity jump %.2f m/s (%s, %s, frame %d); jumps %s" % (
        name, smoothness["speed_mps"], jump["value"], jump["joint"], jump["event"], jump["frame"], windows)
    fine = smoothness.get("fine_rate")
    if fine is not None:
        top = fine["largest_velocity_jump"]
        line += "; at %g fps largest %.2f m/s (%s, %s)" % (fine["fps"], top["value"], top["joint"], top["event"])
    near = smoothness["reference"]
    if near is None:
        return line + "; no MoCap ratio: ../shared/mocap/ is absent"
    ratios = " ".join("%s %.2f" % (role, ratio) for role, ratio in smoothness["acceleration_ratio"].items())
    paces = ", ".join("%s %.2f m/s (%d clips %.2f-%.2f)" % (
        "segment %d" % p["segment"] if p["segment"] is not None else "walk", p["speed_mps"], p["reference"]["nearest"],
        min(c["speed_mps"] for c in p["reference"]["clips"]), max(c["speed_mps"] for c in p["reference"]["clips"]))
        for p in smoothness["parts"])
    worst = smoothness["worst_ratio"]
    failing = walk_checks.smoothness_failures(smoothness)
    return line + "; peak acceleration / MoCap at each part's pace (%s): %s; worst %s %.2f (segment %s)%s" % (
        paces, ratios, worst["role"], worst["value"], worst["segment"],
        "" if not failing else "; misses the targets (%s): %d" % (
            ", ".join("%s %g" % kv for kv in walk_checks.SMOOTHNESS_LIMITS.items()), len(failing)))


def _assert_smoothness_consistent(name, smoothness, result, bake):
    # What holds of the figure whatever the walk: it reads the whole walk, one window per segment
    # boundary of the stored plan plus the start and the stop, the largest jump is the largest
    # window's, each ratio is the peak over the reference's median, and the pace it compares at is
    # one the planned steps walk (within 5%).
    print(_smoothness_summary(name, smoothness))
    assert smoothness["frame_count"] == result["frame_count"]
    boundaries = sorted({s["segment"] for k, s in enumerate(result["footsteps"])
                         if k and s["segment"] != result["footsteps"][k - 1]["segment"]})
    events = [w["event"] for w in smoothness["velocity_jumps"]]
    assert events == ["start"] + ["segment %d" % b for b in boundaries] + ["stop"], events
    for window in smoothness["velocity_jumps"]:
        assert np.isfinite(window["value"]) and window["value"] >= 0.0, window
        assert window["value"] == max(v["value"] for v in window["per_role"].values()), window
        assert window["frames"][0] <= window["frame"] <= window["frames"][1], window
    assert smoothness["largest_velocity_jump"]["value"] == max(w["value"] for w in smoothness["velocity_jumps"])
    # The same walk at the fine rate: the same events (the same segments and time), and no joint's
    # velocity jumps by FINE_JUMP_BOUND_MPS there.
    fine = smoothness["fine_rate"]
    assert [w["event"] for w in fine["velocity_jumps"]] == events, fine["velocity_jumps"]
    assert fine["duration_s"] == pytest.approx(result["frame_count"] / bake["fps"], abs=2.0 / bake["fps"])
    assert fine["largest_velocity_jump"]["value"] < FINE_JUMP_BOUND_MPS, (name, fine["largest_velocity_jump"])
    paces = [s["step_length_m"] / s["seconds"] * bake["scale"] for s in result["steps"] if s["seconds"] > 0]
    assert 0.95 * min(paces) <= smoothness["speed_mps"] <= 1.05 * max(paces), (smoothness["speed_mps"], paces)
    near = smoothness["reference"]
    if near is not None:
        # The parts follow each other over the whole walk, one per segment; each ratio is the part's peak
        # over the MoCap walks nearest its own pace; the walk's ratio is the largest part's.
        parts = smoothness["parts"]
        assert parts[0]["frames"][0] == 0 and parts[-1]["frames"][1] == result["frame_count"] - 1
        assert all(a["frames"][1] + 1 == b["frames"][0] for a, b in zip(parts, parts[1:]))
        assert [p["segment"] for p in parts] == sorted({s["segment"] for s in result["footsteps"]})
        for part in parts:
            assert part["reference"]["nearest"] == walk_checks.NEAREST_CLIPS
            for role, ratio in part["acceleration_ratio"].items():
                peak = part["peak_acceleration_mps2"][role]
                assert ratio == pytest.approx(peak["value"] / part["reference"]["peak_acceleration_mps2"][role]), role
                assert part["frames"][0] <= peak["frame"] <= part["frames"][1], (role, peak, part["frames"])
                assert peak["value"] <= smoothness["peak_acceleration_mps2"][role]["value"] + 1e-9, role
        for role, ratio in smoothness["acceleration_ratio"].items():
            assert ratio == max(p["acceleration_ratio"][role] for p in parts), role
        assert smoothness["worst_ratio"]["value"] == max(smoothness["acceleration_ratio"].values())


def _fixed_geometry(entry):
    """The boxes of a scene whose geometry is fixed by the scene, walls and furniture: no foot goes
    into them, whatever rig walks."""
    return entry.get("walls", []) + entry.get("furniture", [])


def _summary(name, metrics):
    heights = metrics["planted_heights_m"]
    return ("%s: %d frames, %d swings: planted %.3f mm, slide %.3f mm, clearance shortfall %.3f mm "
            "(|error| %.3f mm), penetration %.3f mm; planted heights (%s) ankle %.3f/%.3f toe %.3f/%.3f m" % (
                name, metrics["frame_count"], len(metrics["swings"]), 1000 * metrics["planted_distance_m"],
                1000 * metrics["stance_slide_m"], 1000 * metrics["swing_clearance_shortfall_m"],
                1000 * metrics["swing_clearance_error_m"], 1000 * metrics["ground_penetration_m"],
                metrics["planted_heights_source"], heights["L"]["ankle"], heights["R"]["ankle"],
                heights["L"]["toe"], heights["R"]["toe"]))


def _assert_accepted(name, metrics, result):
    print(_summary(name, metrics))
    assert len(metrics["swings"]) >= len(result["footsteps"]) - 3, "fewer swings than steps"
    problems = walk_checks.failures(metrics)
    assert problems == [], "%s:\n  %s" % (name, "\n  ".join(problems))


def _depths_into(boxes, joints, metrics):
    """[(box name, foot, joint, depth m)]: how far below each box's top the sole under a foot joint
    goes while over the box, where it does. Boxes and `joints` are in world space."""
    out = []
    for box in boxes:
        lo, hi = np.array(box["min"]), np.array(box["max"])
        for foot in joints:
            for joint, track in joints[foot].items():
                over = np.all((track[:, :2] >= lo[:2]) & (track[:, :2] <= hi[:2]), axis=1)
                if not over.any():
                    continue
                sole = track[over, 2] - metrics["planted_heights_m"][foot][joint]
                out.append((box["name"], foot, joint, float(hi[2] - sole.min())))
    return out


def _assert_over_obstacles(obstacles, joints, metrics):
    # The obstacle is not in the path's ground; a joint over its top must stay its planted height above
    # it.
    for box, foot, joint, depth in _depths_into(obstacles, joints, metrics):
        assert depth <= walk_checks.TOLERANCES["penetration_m"], "%s %s goes %.3f m into %s" % (
            foot, joint, depth, box)


def _assert_keep_out(name, entry, joints, metrics):
    # The U-turn's post: a walk that took the turn in one or two steps swung a foot through it; turning
    # a step at a time keeps every foot out.
    if not entry.get("keep_out"):
        return
    into = [(box, foot, joint, depth) for box, foot, joint, depth in _depths_into(entry["keep_out"], joints, metrics)
            if depth > walk_checks.TOLERANCES["penetration_m"]]
    print("%s keep-out: %s" % (name, "; ".join("%s %s %.3f m into %s" % (foot, joint, depth, box)
                                               for box, foot, joint, depth in into) or "no foot goes in"))
    assert into == [], name


def _assert_standing_ends(rig_name, path_name):
    # The open baked scene starts and stops standing: measure_ends on every evaluated bone head.
    ends, _, _ = support.baked_ends(bpy.data.objects[rig_name], bpy.data.objects[path_name])
    problems = walk_checks.end_failures(ends)
    assert problems == [], "%s:\n  %s" % (path_name, "\n  ".join(problems))


@pytest.mark.parametrize("name", SCENES)
def test_sample_scene_bakes_headless_within_the_acceptance_limits(scenes, name, tmp_path):
    folder, manifest = scenes
    entry = manifest[name]
    baked = tmp_path / (name + "_baked.blend")
    ground = _ground_options(entry)
    _bake(folder / entry["blend"], entry["rig"], entry["path"], baked, *ground)
    metrics, result, joints, bake, smoothness = measure_baked_smoothness(baked, entry["rig"], entry["path"])
    _assert_accepted(name, metrics, result)
    if ground:
        terrain = metrics["terrain"]
        print("%s: sole gap %.2f mm, penetration %.2f mm, smallest swing margin %.1f mm (margin %.1f mm) over %d "
              "swings, %d segments from the ground" % (
                  name, 1000 * terrain["sole_gap_m"], 1000 * terrain["penetration_m"],
                  1000 * min(sw["over_m"] for sw in terrain["swings"]), 1000 * terrain["margin_m"],
                  len(terrain["swings"]), len(result["segments"])))
        assert walk_checks.terrain_failures(terrain) == []
        assert len(result["segments"]) > 1
    _assert_smoothness_consistent(name, smoothness, result, bake)
    _assert_over_obstacles(entry["obstacles"] + _fixed_geometry(entry), joints, metrics)
    _assert_keep_out(name, entry, joints, metrics)
    _assert_standing_ends(entry["rig"], entry["path"])
    # Each swing is held to at least its own segment's step height (the larger one where it crosses
    # into a segment that asks for more).
    heights = {s["index"]: s["step_height_m"] for s in result["segments"]}
    for swing in metrics["swings"]:
        assert swing["requested_m"] >= heights[swing["segment"]] * bake["scale"] - 1e-6, swing
    _assert_footprints_turn_within_the_limit(name, result)


def _assert_footprints_turn_within_the_limit(name, result):
    footprints = walk_checks.measure_footprints(result)
    print("%s: footprints turn at most %.1f degrees a step (limit %g), %d turning steps, soles overlap %.4f m, "
          "cross %.4f m" % (name, footprints["max_turn_deg"], footprints["limit_deg"], footprints["turning_steps"],
                            footprints["sole_overlap_m"], footprints["crossing_m"]))
    problems = walk_checks.footprint_failures(footprints)
    assert problems == [], "%s:\n  %s" % (name, "\n  ".join(problems))
    return footprints


# Turning: a 3 m leg and a right angle, and a U-turn 0.6 m wide, drawn as poly curves in the curved-path
# scene (its Rigify metarig walks them), baked with a turn limit per step.
TURN_PATHS = {
    "corner": ([(0, 0, 0), (0, 3, 0), (-3, 3, 0)], 40.0, False),
    "u_turn": ([(0, 0, 0), (0, 3, 0), (0.6, 3, 0), (0.6, 0, 0)], 35.0, True),
}


@pytest.mark.parametrize("name", sorted(TURN_PATHS))
def test_a_corner_is_turned_within_the_limit_on_the_footprints(scenes, name, tmp_path):
    folder, manifest = scenes
    entry = manifest["curved_path"]
    points, limit, turning = TURN_PATHS[name]
    bpy.ops.wm.open_mainfile(filepath=str(folder / entry["blend"]))
    curve = bpy.data.curves.new(name, 'CURVE')
    curve.dimensions = '3D'
    spline = curve.splines.new('POLY')
    spline.points.add(len(points) - 1)
    for point, xyz in zip(spline.points, points):
        point.co = (*xyz, 1.0)
    path = bpy.data.objects.new(name, curve)
    bpy.context.scene.collection.objects.link(path)
    walk_props.set_segments(path, [{"start_m": 0.0, "step_length_m": 0.7, "step_height_m": 0.1}])
    blend = tmp_path / (name + ".blend")
    bpy.ops.wm.save_as_mainfile(filepath=str(blend), check_existing=False)
    baked = tmp_path / (name + "_baked.blend")
    run = _bake(blend, entry["rig"], name, baked, "--max-turn-deg", str(limit))
    metrics, result, _, bake = measure_baked(baked, entry["rig"], name)
    _assert_accepted(name, metrics, result)
    assert result["max_turn_deg"] == limit and bake["max_turn_deg"] == limit
    footprints = _assert_footprints_turn_within_the_limit(name, result)
    assert footprints["max_turn_deg"] > 0.5 * limit  # It turns, a step at a time.
    assert (result["turning_steps"] > 0) == turning
    assert "walktune bake: turning: at most %g degrees a step, %d turning steps" % (
        limit, result["turning_steps"]) in run.stdout


def _with_rig(scenes, tmp_path, clip, rig_name):
    """The stepping-stone scene with one more rig, imported with walktune from `clip`, saved to tmp."""
    folder, manifest = scenes
    bpy.ops.wm.open_mainfile(filepath=str(folder / manifest["stepping_stones"]["blend"]))
    scene = bpy.context.scene
    rate = scene.render.fps, scene.render.fps_base
    rig = support.walktune_import(clip)
    rig.name = rig_name
    # Importing sets the scene's rate to the clip's; the walk is baked at the scene's 30 fps.
    scene.render.fps, scene.render.fps_base = rate
    blend = tmp_path / ("stepping_stones_%s.blend" % rig_name)
    bpy.ops.wm.save_as_mainfile(filepath=str(blend), check_existing=False)
    return blend


def test_a_fixture_subject_the_library_never_saw_walks_the_stones(scenes, tmp_path):
    # Another naming preset, centimetres and an A-pose: the Rigify-named fixture is covered by the
    # metarig of the curved path, the Rigify-generated rig by the Rigify tests.
    fixture = "mixamo_like.bvh"
    stem = fixture[:-4]
    assert stem not in _default_library_subjects()
    blend = _with_rig(scenes, tmp_path, os.path.join(FIXTURES, fixture), stem)
    baked = tmp_path / ("stones_%s_baked.blend" % stem)
    _bake(blend, stem, "path", baked)
    metrics, result, _, bake, smoothness = measure_baked_smoothness(baked, stem, "path")
    _assert_accepted("stepping_stones on %s" % fixture, metrics, result)
    _assert_smoothness_consistent("stepping_stones on %s" % fixture, smoothness, result, bake)


def test_a_cmu_subject_outside_the_library_walks_the_stones(scenes, tmp_path):
    clip = support.shared_clip(OTHER_SUBJECT_CLIP)
    subject = OTHER_SUBJECT_CLIP.split("_")[1]
    assert subject not in _default_library_subjects(), "subject %s is in the default library" % subject
    blend = _with_rig(scenes, tmp_path, clip, "cmu_03")
    baked = tmp_path / "stones_cmu_03_baked.blend"
    _bake(blend, "cmu_03", "path", baked)
    metrics, result, _, bake, smoothness = measure_baked_smoothness(baked, "cmu_03", "path")
    _assert_accepted("stepping_stones on %s" % OTHER_SUBJECT_CLIP, metrics, result)
    _assert_smoothness_consistent("stepping_stones on %s" % OTHER_SUBJECT_CLIP, smoothness, result, bake)


# The scenes walked by walktune's BVH import, walked by Rigify rigs instead: the human metarig and a
# rig Rigify generated from it (walked on its ORG- bones, keyed on its controls). Their footprints
# are their own, so the obstacle and the stones placed for the walker's are not checked against them.
BVH_SCENES = tuple(name for name in SCENES if name != "curved_path")
RIGIFY_KINDS = ("rigify_metarig", "rigify_generated")
# Every scene on the three kinds of rig: the scenes' own walker (a BVH import, or the curved path's
# metarig) walks them in test_sample_scene_bakes_headless_within_the_acceptance_limits; here the others.
OTHER_RIGS = [(name, kind) for name in BVH_SCENES for kind in RIGIFY_KINDS] + [
    ("curved_path", "bvh_import"), ("curved_path", "rigify_generated")]


@pytest.mark.parametrize("name,kind", OTHER_RIGS)
def test_another_kind_of_rig_walks_the_scene_within_the_acceptance_limits(scenes, name, kind, tmp_path):
    import rigify_fixture

    folder, manifest = scenes
    if kind == "rigify_generated":
        rigify_fixture.generated_rig(tmp_path.parent)  # Generating resets the file: before opening the scene.
    bpy.ops.wm.open_mainfile(filepath=str(folder / manifest[name]["blend"]))
    if kind == "rigify_metarig":
        bpy.ops.preferences.addon_enable(module="rigify")
        bpy.ops.object.armature_human_metarig_add()
        rig = bpy.context.active_object
    elif kind == "bvh_import":
        scene = bpy.context.scene
        rate = scene.render.fps, scene.render.fps_base
        rig = support.walktune_import(os.path.join(FIXTURES, "cmu_like.bvh"))
        scene.render.fps, scene.render.fps_base = rate  # The import sets the clip's rate; bake at 30 fps.
    else:
        rig, _metarig = rigify_fixture.generated_rig(tmp_path.parent)
    rig_name = rig.name
    blend = tmp_path / ("%s_%s.blend" % (name, kind))
    bpy.ops.wm.save_as_mainfile(filepath=str(blend), check_existing=False)
    baked = tmp_path / ("%s_%s_baked.blend" % (name, kind))
    _bake(blend, rig_name, manifest[name]["path"], baked, *_ground_options(manifest[name]))
    metrics, result, joints, bake, smoothness = measure_baked_smoothness(baked, rig_name, manifest[name]["path"])
    label = "%s on the %s" % (name, kind.replace("_", " "))
    _assert_accepted(label, metrics, result)
    if "terrain" in metrics:
        assert walk_checks.terrain_failures(metrics["terrain"]) == [], label
    _assert_smoothness_consistent(label, smoothness, result, bake)
    _assert_over_obstacles(_fixed_geometry(manifest[name]), joints, metrics)
    _assert_keep_out(label, manifest[name], joints, metrics)
    _assert_standing_ends(rig_name, manifest[name]["path"])
    _assert_footprints_turn_within_the_limit(label, result)


@pytest.mark.parametrize("kind", ("walker", "rigify_metarig"))
def test_the_terrain_walked_on_its_ground_with_the_flat_segment_stays_out_of_it(scenes, kind, tmp_path):
    # Without Segments from Ground the one flat segment's 0.65 m steps take two stair treads in a
    # swing and land just past a nosing; the ground still decides where the feet go.
    folder, manifest = scenes
    entry = manifest["terrain"]
    bpy.ops.wm.open_mainfile(filepath=str(folder / entry["blend"]))
    rig_name = entry["rig"]
    if kind == "rigify_metarig":
        bpy.ops.preferences.addon_enable(module="rigify")
        bpy.ops.object.armature_human_metarig_add()
        rig_name = bpy.context.active_object.name
    blend = tmp_path / ("terrain_%s.blend" % kind)
    bpy.ops.wm.save_as_mainfile(filepath=str(blend), check_existing=False)
    baked = tmp_path / ("terrain_%s_flat_baked.blend" % kind)
    _bake(blend, rig_name, entry["path"], baked, "--ground", entry["terrain_collection"])
    metrics, result, _, _, _ = measure_baked_smoothness(baked, rig_name, entry["path"])
    label = "terrain with its flat segment on the %s" % kind.replace("_", " ")
    assert len(result["segments"]) == 1, label
    print("%s: penetration %.1f mm (%s), sole gap %.2f mm" % (
        label, 1000 * metrics["terrain"]["penetration_m"], metrics["terrain"]["penetration_worst"],
        1000 * metrics["terrain"]["sole_gap_m"]))
    _assert_accepted(label, metrics, result)
    assert walk_checks.terrain_failures(metrics["terrain"]) == [], label
