"""Registers everything the Blender layer defines, in one place.

Each UI module exports a ``CLASSES`` tuple (in dependency order: property groups before what
points at them); some also export ``MENUS`` ((menu, draw function) pairs) and ``POINTERS``
((type, attribute, property factory) triples). Unregistering undoes it in reverse.
"""

import bpy

from . import (import_bvh, library_ops, library_panel, panels, preferences, properties, tune_ops,
               tune_panel)

# Property groups first: panels and pointers refer to them.
MODULES = (preferences, properties, import_bvh, tune_ops, library_ops, panels, tune_panel, library_panel)

_registered = []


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
    except Exception:
        unregister()
        raise


def unregister():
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
