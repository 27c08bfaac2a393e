"""The ground of a path walk from the scene: the evaluated meshes of a collection's objects (modifiers
applied, world space), as the ground document walktune.path_walk takes, in world space (for
"Segments from ground", which measures along the world path) or in a rig's armature space (for Plan
and Bake, which walk there)."""

import numpy as np


class GroundError(ValueError):
    """The ground collection holds nothing a foot can stand on; the message names it."""


def _is_part_of(obj, rig):
    while obj is not None:
        if obj == rig:
            return True
        obj = obj.parent
    return False


def world_mesh(collection, depsgraph, rig=None):
    """(vertices (N, 3), triangles (T, 3), object names) of the collection's mesh objects (nested
    collections included), evaluated and in world space. Meshes parented to `rig` (its body) are left
    out. GroundError when the collection holds no mesh with a face."""
    objects = sorted((o for o in collection.all_objects if o.type == 'MESH' and not _is_part_of(o, rig)),
                     key=lambda o: o.name)
    vertices, triangles, names, offset = [], [], [], 0
    for obj in objects:
        evaluated = obj.evaluated_get(depsgraph)
        mesh = evaluated.to_mesh()
        try:
            mesh.calc_loop_triangles()
            co = np.empty(3 * len(mesh.vertices), dtype=float)
            mesh.vertices.foreach_get("co", co)
            tri = np.empty(3 * len(mesh.loop_triangles), dtype=np.int64)
            mesh.loop_triangles.foreach_get("vertices", tri)
            matrix = np.array(evaluated.matrix_world, dtype=float)
        finally:
            evaluated.to_mesh_clear()
        if not len(tri):
            continue
        co = co.reshape(-1, 3)
        vertices.append(co @ matrix[:3, :3].T + matrix[:3, 3])
        triangles.append(tri.reshape(-1, 3) + offset)
        offset += len(co)
        names.append(obj.name)
    if not triangles:
        raise GroundError("ground collection %r holds no mesh object with faces (%d objects in it); put the "
                          "floor, blocks and stairs the walk steps on into it" % (collection.name,
                                                                                   len(collection.all_objects)))
    return np.concatenate(vertices), np.concatenate(triangles), names


def world_ground(collection, depsgraph, rig=None):
    """The collection's ground document ({"mesh": ...}) in world space."""
    vertices, triangles, _ = world_mesh(collection, depsgraph, rig)
    return {"mesh": {"vertices": vertices, "triangles": triangles}}


def armature_ground(collection, depsgraph, rig):
    """The collection's ground document in the armature space of `rig` (where its walk is made)."""
    vertices, triangles, _ = world_mesh(collection, depsgraph, rig)
    inverse = np.array(rig.matrix_world.inverted(), dtype=float)
    local = vertices @ inverse[:3, :3].T + inverse[:3, 3]
    return {"mesh": {"vertices": np.ascontiguousarray(local), "triangles": triangles}}
