"""walktune: tunable procedural walks from motion capture (Blender add-on and bpy-free package).

Nothing here imports bpy at module level, so ``python3 -m walktune`` works outside Blender; the
Blender layer (``walktune.blender``) is imported only by ``register()``.
"""

bl_info = {
    "name": "walktune",
    "author": "walktune developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "3D Viewport > Sidebar > Walk; File > Import > MoCap BVH (walktune)",
    "description": "Import MoCap, tune a procedural walk to it, and bake walks along paths",
    "category": "Animation",
}

__version__ = "0.1.0"


def register():
    from .blender import registration

    registration.register()


def unregister():
    from .blender import registration

    registration.unregister()
