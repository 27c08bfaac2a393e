"""Registers everything the Blender layer defines, in one place.

Each UI module exports a ``CLASSES`` tuple (in dependency order: property groups before what
points at them); some also export ``MENUS`` ((menu, draw function) pairs), ``POINTERS``
((type, attribute, property factory) triples) and ``add_handlers()`` / ``remove_handlers()`` (draw
handlers and the like, added last). Unregistering undoes it in reverse.
"""

import atexit

import bpy

from . import (footprint_draw, import_bvh, library_ops, library_panel, panels, preferences, properties, tune_ops,
               tune_panel, walk_ops, walk_panel, walk_props)

# Property groups first: panels and pointers refer to them.
MODULES = (preferences, properties, walk_props, import_bvh, tune_ops, library_ops, walk_ops, panels, tune_panel,
           library_panel, walk_panel, footprint_draw)

_registered = []
_exit_hook = []


def _classes():
    for module in MODULES:
        yield from getattr(module, "CLASSES", ())


def register():
    if _registered:
        return  # Registering twice would raise; the add-on is already live.
    try:
        for cls in _classes():
            bpy.utils.register_class(cls)
            _registered.append(cls)
        for module in MODULES:
            for owner, attribute, factory in getattr(module, "POINTERS", ()):
                setattr(owner, attribute, factory())
            for menu, draw in getattr(module, "MENUS", ()):
                menu.append(draw)
        for module in MODULES:
            getattr(module, "add_handlers", lambda: None)()
        # The bpy module of 4.5 hangs while Python shuts down when a class with a draw method (a
        # panel, the preferences) is still registered; the Blender program unregisters add-ons itself.
        if not bpy.app.binary_path and not _exit_hook:
            atexit.register(unregister)
            _exit_hook.append(unregister)
    except Exception:
        unregister()
        raise


def unregister():
    for module in reversed(MODULES):
        getattr(module, "remove_handlers", lambda: None)()
    for module in reversed(MODULES):
        for menu, draw in getattr(module, "MENUS", ()):
            try:
                menu.remove(draw)
            except (ValueError, RuntimeError):
                pass  # Never appended (a failed register).
        for owner, attribute, _ in getattr(module, "POINTERS", ()):
            if hasattr(owner, attribute):
                delattr(owner, attribute)
    while _registered:
        bpy.utils.unregister_class(_registered.pop())
