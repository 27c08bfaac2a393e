"""The add-on's preferences (Edit > Preferences > Add-ons > walktune): defaults for the operators.

The operators take their budget, threads and library path from here when their own property is left
at 0 / empty, so a studio sets them once. When the add-on is registered without Blender's add-on
manager (the tests and the batch entry point call walktune.register() directly) there is no
preferences entry; ``get()`` then returns the same defaults from a plain object.
"""

import os

import bpy
from bpy.props import IntProperty, StringProperty

# The package Blender knows the add-on by: "walktune" when installed as an add-on, or
# "bl_ext.<repository>.walktune" when installed as a 4.2+ extension. AddonPreferences.bl_idname must
# be exactly that name.
ADDON_PACKAGE = __package__.rsplit(".", 1)[0]

DEFAULT_BUDGET = 96000  # As the CLI's `walktune tune` (cli/cmd_tune.py): a few seconds a cycle.
DEFAULT_THREADS = max(1, min(4, os.cpu_count() or 1))


class WalktunePreferences(bpy.types.AddonPreferences):
    bl_idname = ADDON_PACKAGE

    threads: IntProperty(
        name="Threads",
        description="Threads running the annealing chains; the tuned result does not depend on it",
        default=DEFAULT_THREADS, min=1, max=64,
    )
    budget: IntProperty(
        name="Budget",
        description="Objective evaluations per tuned gait cycle (more is slower and fits better)",
        default=DEFAULT_BUDGET, min=100, soft_max=200000,
    )
    library_path: StringProperty(
        name="Default Library",
        description="Gait library file (walktune.library JSON) offered by Save/Load Library",
        default="", subtype='FILE_PATH',
    )

    def draw(self, _context):
        layout = self.layout
        layout.use_property_split = True
        layout.prop(self, "threads")
        layout.prop(self, "budget")
        layout.prop(self, "library_path")


class _Defaults:
    threads = DEFAULT_THREADS
    budget = DEFAULT_BUDGET
    library_path = ""


def get(context=None):
    """The add-on's preferences, or an object with the same defaults when it has none."""
    context = context or bpy.context
    addon = context.preferences.addons.get(ADDON_PACKAGE) if context.preferences else None
    prefs = getattr(addon, "preferences", None) if addon is not None else None
    return prefs if prefs is not None else _Defaults()


CLASSES = (WalktunePreferences,)
