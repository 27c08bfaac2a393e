"""Generates the sample scenes of the walk along a path (issue 7 §5), one .blend each, into OUTDIR:

    blender -b --factory-startup --python-exit-code 1 --python sample_scenes/generate.py -- OUTDIR [NAME ...]

NAME is any of stepping_stones, obstacle, stairs, curved_path, l_corridor, u_turn, start_stop, terrain
(default: all). Every scene holds a
rig called "walker" with a box mannequin skinned to it (so renders show the walk), a path curve called
"path" starting at the origin with its segments stored on it, the Path Walk panel set to both, the
geometry the segments describe, a camera and Workbench render settings:

- stepping_stones: a flat path over a river crossed on stones, placed where the planner puts the
  footprints of the stone segment (longer, higher steps); the paper's Fig. 3;
- obstacle: a low box across the path, stepped over by a segment with a large step height, placed
  between two footprints of that segment;
- stairs: a flat run, four treads (one segment each, one step per tread, rise_m per tread) and a
  landing; the generator checks that every planned ankle and toe lands on its own tread;
- curved_path: a Bezier path turning 90 degrees left, walked by a Rigify human metarig (Rigify ships
  with Blender), with longer steps after the turn;
- l_corridor: a 1.2 m wide corridor, walls on both sides, two 3 m legs joined by a 90-degree corner;
- u_turn: 3 m out, a 180-degree turn in a U 0.6 m wide around a post, 3 m back;
- start_stop: 4.4 m straight across a room (floor, two walls, furniture off the path): a walk that
  starts and stops;
- terrain: a 9 m path over uneven blocks and a short staircase (three steps up, a landing, two steps
  down) that its one flat segment (rise 0) says nothing about; the floor, blocks and stairs are in the
  collection "terrain".

The stones and the obstacle are placed from the plan and the treads checked against it; the geometry
of the last four is fixed by the scene, whatever the plan does.

The rig of all but the curved path is walktune's import of tests/data/bvh/skeletons/cmu_like.bvh (a made-up
subject, not one of the default library's). Footprints come from the walk a bake with the shipped
default library makes (walktune.path_walk.walk, deterministic), so the geometry matches the bake. The scenes are small and
deterministic; OUTDIR/scenes.json lists each one (file, rig, path, segments, obstacle boxes).
"""

import json
import math
import os
import sys

import bpy
import numpy as np
from mathutils import Vector

HERE = os.path.dirname(os.path.abspath(__file__))
REPO_ROOT = os.path.dirname(HERE)
SKELETON = os.path.join(REPO_ROOT, "tests", "data", "bvh", "skeletons", "cmu_like.bvh")
RIG, PATH = "walker", "path"
MANIFEST = "scenes.json"
FPS = 30

COLORS = {
    "ground": (0.42, 0.50, 0.33, 1.0), "bank": (0.55, 0.47, 0.36, 1.0), "water": (0.20, 0.38, 0.62, 1.0),
    "stone": (0.62, 0.62, 0.60, 1.0), "obstacle": (0.70, 0.30, 0.22, 1.0), "stair": (0.72, 0.70, 0.66, 1.0),
    "walkway": (0.66, 0.58, 0.46, 1.0), "body": (0.90, 0.82, 0.70, 1.0),
    "wall": (0.80, 0.78, 0.74, 1.0), "furniture": (0.48, 0.36, 0.28, 1.0), "block": (0.58, 0.56, 0.50, 1.0),
    "post": (0.75, 0.45, 0.15, 1.0),
}


class SceneError(Exception):
    """The planned footprints do not fit the geometry the scene was meant to have."""


def _material(name):
    mat = bpy.data.materials.get(name)
    if mat is None:
        mat = bpy.data.materials.new(name)
        mat.diffuse_color = COLORS[name]  # What Workbench shows (colour type Material).
        if mat.node_tree is None:  # Before 5.0 a new material has no node tree; 5.0 always makes one.
            mat.use_nodes = True
        mat.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = COLORS[name]
    return mat


def _mesh_object(name, vertices, faces, material):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([tuple(v) for v in vertices], [], [tuple(f) for f in faces])
    mesh.validate()
    mesh.materials.append(_material(material))
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    return obj


_BOX_FACES = ((0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7))


def _box_corners(lo, hi):
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    return [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
            (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]


def box(name, lo, hi, material):
    """An axis-aligned box from corner `lo` to corner `hi` (world metres)."""
    return _mesh_object(name, _box_corners(lo, hi), _BOX_FACES, material)


def cylinder(name, center, radius, z0, z1, material, sides=20):
    """A vertical cylinder (a stepping stone) from height z0 to z1."""
    ring = [(center[0] + radius * math.cos(2 * math.pi * i / sides),
             center[1] + radius * math.sin(2 * math.pi * i / sides)) for i in range(sides)]
    verts = [(x, y, z0) for x, y in ring] + [(x, y, z1) for x, y in ring]
    faces = [tuple(reversed(range(sides))), tuple(range(sides, 2 * sides))]
    faces += [(i, (i + 1) % sides, sides + (i + 1) % sides, sides + i) for i in range(sides)]
    return _mesh_object(name, verts, faces, material)


def ribbon(name, points, half_width, z, material):
    """A flat strip of `half_width` to each side of a polyline (a walkway along a curved path)."""
    points = np.asarray(points, dtype=float)
    tangents = np.gradient(points[:, :2], axis=0)
    tangents /= np.linalg.norm(tangents, axis=1, keepdims=True)
    normals = np.stack([-tangents[:, 1], tangents[:, 0]], axis=1)
    verts = []
    for p, n in zip(points, normals):
        verts.append((p[0] + n[0] * half_width, p[1] + n[1] * half_width, z))
        verts.append((p[0] - n[0] * half_width, p[1] - n[1] * half_width, z))
    faces = [(2 * i, 2 * i + 1, 2 * i + 3, 2 * i + 2) for i in range(len(points) - 1)]
    return _mesh_object(name, verts, faces, material)


def _bvh_rig():
    result = bpy.ops.walktune.import_bvh(filepath=SKELETON)
    if result != {'FINISHED'}:
        raise SceneError("importing %s failed" % SKELETON)
    rig = bpy.context.active_object
    # The import puts the hips at the origin; lift the rig so that its rest pose stands on the ground
    # (its lowest joint, a toe, at z = 0) at the path's start. The walk itself is placed by the path.
    rig.location.z -= min((rig.matrix_world @ b.head_local).z for b in rig.data.bones)
    return rig


def _metarig():
    bpy.ops.preferences.addon_enable(module="rigify")
    bpy.ops.object.armature_human_metarig_add()
    return bpy.context.active_object


def _face_bones(rig):
    face = rig.data.bones.get("face")
    return set() if face is None else {face.name} | {b.name for b in face.children_recursive}


def mannequin(rig):
    """A box per bone (skipping the metarig's face and bones shorter than 3 cm), skinned to the rig."""
    skip = _face_bones(rig)
    verts, faces, groups = [], [], []
    for bone in rig.data.bones:
        if bone.name in skip or bone.length < 0.03:
            continue
        half = min(0.07, max(0.022, 0.18 * bone.length))
        local = _box_corners((-half, 0.0, -half), (half, bone.length, half))
        base = len(verts)
        verts += [tuple(bone.matrix_local @ Vector(c)) for c in local]
        faces += [tuple(base + i for i in f) for f in _BOX_FACES]
        groups.append((bone.name, range(base, base + 8)))
    obj = _mesh_object("mannequin", verts, faces, "body")
    for name, indices in groups:
        obj.vertex_groups.new(name=name).add(list(indices), 1.0, 'REPLACE')
    obj.parent = rig
    obj.modifiers.new("Armature", 'ARMATURE').object = rig
    return obj


def path_curve(points, bezier_handles=None):
    """A one-spline curve called PATH through `points` (Poly, or Bezier with (left, right) handles)."""
    curve = bpy.data.curves.new(PATH, 'CURVE')
    curve.dimensions = '3D'
    curve.resolution_u = 16
    if bezier_handles is None:
        spline = curve.splines.new('POLY')
        spline.points.add(len(points) - 1)
        for point, co in zip(spline.points, points):
            point.co = (co[0], co[1], co[2], 1.0)
    else:
        spline = curve.splines.new('BEZIER')
        spline.bezier_points.add(len(points) - 1)
        for point, co, (left, right) in zip(spline.bezier_points, points, bezier_handles):
            point.co = co
            point.handle_left_type = point.handle_right_type = 'FREE'
            point.handle_left, point.handle_right = left, right
    obj = bpy.data.objects.new(PATH, curve)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def _setup(rig_kind, path_points, segments, bezier_handles=None):
    from walktune.blender import walk_props

    rig = _bvh_rig() if rig_kind == "bvh" else _metarig()
    rig.name = RIG
    rig.data.name = RIG
    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = FPS, 1.0
    mannequin(rig)
    path = path_curve(path_points, bezier_handles)
    walk_props.set_segments(path, segments)
    settings = scene.walktune_path_walk
    settings.rig, settings.path = rig, path
    settings.library = 'DEFAULT'
    return rig, path


def planned_footsteps(rig, path):
    """The walk a bake with the default library makes (walktune.path_walk.walk), stored on the path as
    a plan so the viewport draws its footprints; returns (footsteps in world space, with their toe
    points and ground heights; the walk result; the rig's skeleton)."""
    from walktune import path_walk
    from walktune.blender import walk_ops, walk_props

    inputs = walk_ops.WalkInputs(bpy.context, rig.name, path.name)
    result = path_walk.walk(inputs.skeleton.clip, inputs.points, inputs.armature_segments, library=inputs.library,
                            fps=inputs.fps, preset=inputs.skeleton.preset, start=inputs.start, end=inputs.end,
                            hold_start=inputs.hold_start, hold_end=inputs.hold_end, max_turn_deg=inputs.max_turn_deg,
                            ground=inputs.ground, smoothing_s=inputs.smoothing_s)
    walk_props.store_plan(path, rig, inputs.segments, result, inputs.settings)
    matrix = rig.matrix_world
    steps = []
    for step in result["footsteps"]:
        ground = matrix @ Vector((step["position"][0], step["position"][1], step["ground_z"]))
        steps.append(dict(step, position=tuple(matrix @ Vector(step["position"])),
                          toe_position=tuple(matrix @ Vector(step["toe_position"])), ground_z=ground.z))
    return steps, result, inputs.skeleton


def sole_tracks(rig, result, skeleton, substeps=8):
    """Per foot joint (L/R ankle and toe), its world track during the walk (frames subdivided linearly,
    so a fast swing does not jump over a thin obstacle) minus its planted height: the sole under it."""
    positions = result["clip"].model_positions()
    matrix = np.array(rig.matrix_world)
    world = positions @ matrix[:3, :3].T + matrix[:3, 3]
    u = np.linspace(0.0, 1.0, substeps, endpoint=False)
    tracks = []
    for side, foot in (("left", 0), ("right", 1)):
        for joint in ("ankle", "toe"):
            track = world[:, skeleton.roles[side][joint]]
            fine = (track[:-1, None] * (1 - u)[:, None] + track[1:, None] * u[:, None]).reshape(-1, 3)
            fine[:, 2] -= result["%s_height_m" % joint][foot]
            tracks.append(fine)
    return tracks


def _ground(y0, y1, material="ground", half_width=2.5, z=0.0, name="ground"):
    return box(name, (-half_width, y0, z - 0.2), (half_width, y1, z), material)


def stepping_stones():
    gap = (4 * 0.68, 4 * 0.68 + 3 * 0.80)
    segments = [{"start_m": 0.0, "step_length_m": 0.68, "step_height_m": 0.13, "rise_m": 0.0},
                {"start_m": gap[0], "step_length_m": 0.80, "step_height_m": 0.15, "rise_m": 0.0},
                {"start_m": gap[1], "step_length_m": 0.68, "step_height_m": 0.13, "rise_m": 0.0}]
    rig, path = _setup("bvh", [(0, 0, 0), (0, gap[1] + 4 * 0.68, 0)], segments)
    steps, _, _ = planned_footsteps(rig, path)
    _ground(-1.5, gap[0], "bank", name="bank_near")
    _ground(gap[1], 8.5, "bank", name="bank_far")
    box("river", (-2.5, gap[0], -0.45), (2.5, gap[1], -0.25), "water")
    stones = [s for s in steps if s["segment"] == 1]
    if not stones:
        raise SceneError("stepping_stones: the planner put no footprint in the stone segment")
    for k, step in enumerate(stones):
        ankle, toe = np.array(step["position"]), np.array(step["toe_position"])
        if not (gap[0] < ankle[1] < gap[1] and gap[0] < toe[1] < gap[1]):
            raise SceneError("stepping_stones: footprint %s is not over the river" % step)
        center = 0.5 * (ankle + toe)
        cylinder("stone_%02d" % k, center[:2], 0.19, -0.4, step["ground_z"], "stone")
    return rig, path, {"stones": len(stones), "obstacles": []}


def obstacle():
    segments = [{"start_m": 0.0, "step_length_m": 0.68, "step_height_m": 0.13, "rise_m": 0.0},
                {"start_m": 2.04, "step_length_m": 0.80, "step_height_m": 0.44, "rise_m": 0.0},
                {"start_m": 4.44, "step_length_m": 0.68, "step_height_m": 0.13, "rise_m": 0.0}]
    rig, path = _setup("bvh", [(0, 0, 0), (0, 4.44 + 4 * 0.68, 0)], segments)
    steps, result, skeleton = planned_footsteps(rig, path)
    _ground(-1.5, 8.0)
    inside = [s for s in steps if s["segment"] == 1]
    if len(inside) < 2:
        raise SceneError("obstacle: the high-step segment holds %d footprints, 2 are needed" % len(inside))
    # Between the middle two footprints of the segment (past the first one's toe, short of the next
    # heel), where the two swings that cross it keep their soles highest; as high as 60% of that, so
    # the picture shows what the step height buys and the test can check the feet stay above it.
    first, second = inside[len(inside) // 2 - 1], inside[len(inside) // 2]
    free_from, free_to = first["toe_position"][1] + 0.05, second["position"][1] - 0.08
    depth, half_width = 0.08, 0.5
    if free_to - free_from < depth:
        raise SceneError("obstacle: only %.3f m between footprints for the obstacle" % (free_to - free_from))
    tracks = sole_tracks(rig, result, skeleton)

    def lowest_sole(y0):
        over = [t[(t[:, 1] >= y0) & (t[:, 1] <= y0 + depth) & (np.abs(t[:, 0]) <= half_width), 2] for t in tracks]
        return min((float(z.min()) for z in over if len(z)), default=0.0)

    starts = np.linspace(free_from, free_to - depth, 12)
    best = max(starts, key=lowest_sole)
    height = math.floor(0.6 * lowest_sole(best) * 100) / 100
    if height < 0.06:
        raise SceneError("obstacle: the swings clear only %.3f m over it; raise the segment's step height"
                         % lowest_sole(best))
    lo, hi = (-half_width, float(best), 0.0), (half_width, float(best) + depth, height)
    box("obstacle", lo, hi, "obstacle")
    return rig, path, {"obstacles": [{"name": "obstacle", "min": list(lo), "max": list(hi)}]}


def stairs():
    tread, rise, count, run = 0.45, 0.12, 4, 3 * 0.68
    segments = [{"start_m": 0.0, "step_length_m": 0.68, "step_height_m": 0.13, "rise_m": 0.0}]
    for k in range(count):
        segments.append({"start_m": run + k * tread, "step_length_m": tread, "step_height_m": 0.10,
                         "rise_m": rise * (k + 1)})
    top = run + count * tread
    segments.append({"start_m": top, "step_length_m": 0.68, "step_height_m": 0.13, "rise_m": rise * count})
    rig, path = _setup("bvh", [(0, 0, 0), (0, top + 3 * 0.68, 0)], segments)
    steps, _, _ = planned_footsteps(rig, path)
    _ground(-1.5, top + 3.0)
    starts = [s["start_m"] for s in segments]
    for k in range(count):
        box("tread_%d" % (k + 1), (-0.6, starts[k + 1], 0.0), (0.6, starts[k + 2], rise * (k + 1)), "stair")
    box("landing", (-0.6, top, 0.0), (0.6, top + 3.0, rise * count), "stair")

    def tread_of(y):
        return max(k for k, s in enumerate(starts) if y >= s) if y >= 0 else 0

    for index, step in enumerate(steps):
        ankle, toe = step["position"][1], step["toe_position"][1]
        if not tread_of(ankle) == tread_of(toe) == step["segment"]:
            raise SceneError("stairs: footprint %d (segment %d) has its ankle over segment %d and its toe over %d; "
                             "the treads must hold the whole foot" % (index, step["segment"], tread_of(ankle),
                                                                      tread_of(toe)))
    return rig, path, {"treads": count, "obstacles": []}


def curved_path():
    radius, lead, tail = 2.0, 1.5, 1.5
    k = 0.5523 * radius  # Bezier handle length of a quarter circle.
    points = [(0, 0, 0), (0, lead, 0), (-radius, lead + radius, 0), (-radius - tail, lead + radius, 0)]
    handles = [((0, -0.5, 0), (0, 0.5, 0)),
               ((0, lead - 0.5, 0), (0, lead + k, 0)),
               ((-radius + k, lead + radius, 0), (-radius - 0.5, lead + radius, 0)),
               ((-radius - tail + 0.5, lead + radius, 0), (-radius - tail - 0.5, lead + radius, 0))]
    segments = [{"start_m": 0.0, "step_length_m": 0.62, "step_height_m": 0.12, "rise_m": 0.0},
                {"start_m": 5 * 0.62, "step_length_m": 0.76, "step_height_m": 0.14, "rise_m": 0.0}]
    rig, path = _setup("metarig", points, segments, handles)
    planned_footsteps(rig, path)
    from walktune.blender import curve_path

    box("ground", (-5.0, -1.5, -0.2), (1.5, 5.0, 0.0), "ground")
    ribbon("walkway", curve_path.world_points(path), 0.45, 0.002, "walkway")
    return rig, path, {"obstacles": []}


def _boxes(*specs):
    """Boxes from (name, lo, hi, material); returns their manifest entries (world metres)."""
    out = []
    for name, lo, hi, material in specs:
        box(name, lo, hi, material)
        out.append({"name": name, "min": list(lo), "max": list(hi)})
    return out


def _collect(name, entries):
    """Moves the objects of `entries` out of the scene's own collection into a new child collection NAME."""
    collection = bpy.data.collections.new(name)
    scene = bpy.context.scene
    scene.collection.children.link(collection)
    for entry in entries:
        obj = bpy.data.objects[entry["name"]]
        scene.collection.objects.unlink(obj)
        collection.objects.link(obj)
    return collection


# The four scenes below have geometry fixed by the scene, not placed from the plan: they show what
# the walk does with a corner, a U-turn, a start and a stop, and ground the segments are not told about.

CORRIDOR_HALF_WIDTH, CORRIDOR_LEG, WALL_HEIGHT, WALL = 0.6, 3.0, 0.9, 0.1


def l_corridor():
    """A 1.2 m wide corridor with a 90-degree corner to the left between two 3 m legs."""
    leg, w, h, t = CORRIDOR_LEG, CORRIDOR_HALF_WIDTH, WALL_HEIGHT, WALL
    segments = [{"start_m": 0.0, "step_length_m": 0.65, "step_height_m": 0.12, "rise_m": 0.0}]
    rig, path = _setup("bvh", [(0, 0, 0), (0, leg, 0), (-leg, leg, 0)], segments)
    planned_footsteps(rig, path)
    box("floor", (-leg - 1.0, -1.0, -0.2), (1.0, leg + 1.0, 0.0), "ground")
    walls = _boxes(("wall_outer_1", (w, -0.8, 0.0), (w + t, leg + w + t, h), "wall"),
                   ("wall_outer_2", (-leg - 0.3, leg + w, 0.0), (w, leg + w + t, h), "wall"),
                   ("wall_inner_1", (-w - t, -0.8, 0.0), (-w, leg - w, h), "wall"),
                   ("wall_inner_2", (-leg - 0.3, leg - w - t, 0.0), (-w, leg - w, h), "wall"))
    return rig, path, {"obstacles": [], "walls": walls}


def u_turn():
    """Out 3 m, a 180-degree turn to the left in a U 0.6 m wide (centre line to centre line) around a
    post, and 3 m back."""
    leg, radius = 3.0, 0.3
    turn = [(-radius + radius * math.cos(a), leg + radius * math.sin(a), 0.0)
            for a in np.linspace(0.0, math.pi, 9)]
    points = [(0, 0, 0)] + turn + [(-2 * radius, 0, 0)]
    segments = [{"start_m": 0.0, "step_length_m": 0.65, "step_height_m": 0.11, "rise_m": 0.0}]
    rig, path = _setup("bvh", points, segments)
    planned_footsteps(rig, path)
    _ground(-1.2, leg + 1.5, half_width=1.8, name="floor")
    post, post_radius = (-radius, leg), 0.05
    cylinder("post", post, post_radius, 0.0, 1.0, "post")
    keep_out = [{"name": "post", "min": [post[0] - post_radius, post[1] - post_radius, 0.0],
                 "max": [post[0] + post_radius, post[1] + post_radius, 1.0]}]
    return rig, path, {"obstacles": [], "keep_out": keep_out}


def start_stop():
    """Across a room from standing to standing: 4.4 m straight, furniture on both sides off the path."""
    length = 4.4
    segments = [{"start_m": 0.0, "step_length_m": 0.62, "step_height_m": 0.11, "rise_m": 0.0}]
    rig, path = _setup("bvh", [(0, 0, 0), (0, length, 0)], segments)
    planned_footsteps(rig, path)
    _ground(-1.5, 5.6, half_width=3.0, name="floor")
    room = _boxes(("wall_back", (-3.0, 5.6, 0.0), (3.0, 5.7, 1.2), "wall"),
                  ("wall_left", (-3.1, -1.5, 0.0), (-3.0, 5.7, 1.2), "wall"),
                  ("table", (0.9, 1.5, 0.0), (2.1, 2.3, 0.75), "furniture"),
                  ("chair", (1.0, 2.6, 0.0), (1.45, 3.05, 0.45), "furniture"),
                  ("sofa", (-2.6, 0.4, 0.0), (-1.7, 2.6, 0.45), "furniture"),
                  ("cabinet", (-2.9, 3.6, 0.0), (-2.4, 5.4, 1.0), "furniture"))
    return rig, path, {"obstacles": [], "furniture": room}


TERRAIN_COLLECTION = "terrain"


def terrain():
    """A flat 9 m path over uneven blocks and a short staircase up to a landing and down again; the
    one segment says nothing about them (rise 0). Every ground object is in the collection "terrain"."""
    length = 9.0
    segments = [{"start_m": 0.0, "step_length_m": 0.65, "step_height_m": 0.12, "rise_m": 0.0}]
    rig, path = _setup("bvh", [(0, 0, 0), (0, length, 0)], segments)
    box("floor", (-1.5, -1.5, -0.2), (1.5, length + 1.5, 0.0), "ground")
    ground = [{"name": "floor", "min": [-1.5, -1.5, -0.2], "max": [1.5, length + 1.5, 0.0]}]
    ground += _boxes(("block_1", (-0.5, 1.4, 0.0), (0.4, 2.0, 0.04), "block"),
                     ("block_2", (-0.3, 2.0, 0.0), (0.6, 2.5, 0.08), "block"),
                     ("block_3", (-0.6, 2.5, 0.0), (0.2, 3.3, 0.03), "block"),
                     ("block_4", (-0.4, 3.3, 0.0), (0.5, 3.8, 0.06), "block"))
    tread, rise = 0.32, 0.12
    y, heights = 5.2, [rise, 2 * rise, 3 * rise]
    for k, height in enumerate(heights):
        ground += _boxes(("stair_up_%d" % (k + 1), (-0.6, y, 0.0), (0.6, y + tread, height), "stair"))
        y += tread
    ground += _boxes(("landing", (-0.6, y, 0.0), (0.6, y + 1.0, 3 * rise), "stair"))
    y += 1.0
    for k, height in enumerate(reversed(heights[:-1])):
        ground += _boxes(("stair_down_%d" % (k + 1), (-0.6, y, 0.0), (0.6, y + tread, height), "stair"))
        y += tread
    _collect(TERRAIN_COLLECTION, ground)
    # The panel's Ground is the collection; the segments stay the one flat segment (Segments from
    # Ground, or bake --segments-from-ground, fills them from the scene).
    bpy.context.scene.walktune_path_walk.ground_collection = bpy.data.collections[TERRAIN_COLLECTION]
    bpy.context.view_layer.update()
    planned_footsteps(rig, path)
    return rig, path, {"obstacles": [], "terrain_collection": TERRAIN_COLLECTION, "terrain": ground}


SCENES = {"stepping_stones": stepping_stones, "obstacle": obstacle, "stairs": stairs, "curved_path": curved_path,
          "l_corridor": l_corridor, "u_turn": u_turn, "start_stop": start_stop, "terrain": terrain}

# Camera position and look-at point per scene (world metres).
CAMERAS = {
    "stepping_stones": ((6.3, 2.6, 2.7), (0.0, 3.9, 0.3)),
    "obstacle": ((4.8, 1.6, 1.7), (0.0, 3.0, 0.35)),
    "stairs": ((4.8, 0.8, 2.4), (0.0, 2.8, 0.7)),
    "curved_path": ((2.4, 5.6, 4.6), (-1.2, 1.9, 0.2)),
    "l_corridor": ((2.6, -2.4, 7.0), (-1.0, 1.9, 0.0)),
    "u_turn": ((2.2, -2.6, 4.8), (-0.3, 1.6, 0.2)),
    "start_stop": ((3.6, -3.2, 5.2), (0.0, 2.2, 0.3)),
    "terrain": ((6.6, 0.8, 3.4), (0.0, 4.9, 0.3)),
}


def camera_and_render(name):
    scene = bpy.context.scene
    location, target = (Vector(v) for v in CAMERAS[name])
    cam = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    cam.data.lens = 32
    cam.location = location
    cam.rotation_euler = (target - location).to_track_quat('-Z', 'Y').to_euler()
    scene.collection.objects.link(cam)
    scene.camera = cam
    world = bpy.data.worlds.new("sky")
    world.color = (0.62, 0.72, 0.82)  # Workbench's background.
    scene.world = world
    scene.render.engine = 'BLENDER_WORKBENCH'
    scene.render.resolution_x, scene.render.resolution_y = 960, 540
    scene.render.resolution_percentage = 100
    shading = scene.display.shading
    shading.light = 'STUDIO'
    shading.color_type = 'MATERIAL'
    shading.show_shadows = True
    shading.show_cavity = False
    scene.display.shadow_focus = 0.2


def generate(name, outdir):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    import walktune

    walktune.register()
    rig, path, extra = SCENES[name]()
    camera_and_render(name)
    from walktune.blender import walk_props

    bpy.context.scene.frame_set(1)
    blend = os.path.join(outdir, name + ".blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend, check_existing=False, compress=True)
    plan = walk_props.stored_plan(path)
    print("sample_scenes: %s: %d footprints, %d segments -> %s" % (
        name, len(plan["footsteps"]), len(plan["segments"]), blend), flush=True)
    for warning in plan.get("warnings") or []:
        print("sample_scenes: %s: planner warning: %s" % (name, warning), flush=True)
    return {"blend": name + ".blend", "rig": rig.name, "path": path.name,
            "rig_kind": "rigify_metarig" if name == "curved_path" else "bvh_import",
            "segments": walk_props.segments_of(path), **extra}


def main(argv):
    if not argv or argv[0].startswith("-"):
        print("usage: blender -b --factory-startup --python-exit-code 1 --python sample_scenes/generate.py -- "
              "OUTDIR [%s ...]" % " | ".join(SCENES), file=sys.stderr)
        return 2
    outdir, names = os.path.abspath(argv[0]), argv[1:] or list(SCENES)
    unknown = [n for n in names if n not in SCENES]
    if unknown:
        print("sample_scenes: unknown scene %s (known: %s)" % (", ".join(unknown), ", ".join(SCENES)), file=sys.stderr)
        return 2
    os.makedirs(outdir, exist_ok=True)
    sys.path.insert(0, os.path.join(REPO_ROOT, "addon"))
    from walktune.io.atomic import write_json_atomic

    # Generating some scenes keeps the entries of the others already in OUTDIR.
    manifest_path = os.path.join(outdir, MANIFEST)
    try:
        with open(manifest_path) as f:
            scenes = json.load(f).get("scenes") or {}
    except (OSError, ValueError, AttributeError):
        scenes = {}
    try:
        for name in names:
            scenes[name] = generate(name, outdir)
    except SceneError as exc:
        print("sample_scenes: %s" % exc, file=sys.stderr)
        return 1
    write_json_atomic(manifest_path, {"format": "walktune.sample_scenes", "version": 1, "scenes": scenes})
    return 0


if __name__ == "__main__":
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    sys.exit(main(argv))
