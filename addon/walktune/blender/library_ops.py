"""Operators of the Library panel: add tuned sets, build, save and load the scene's gait library.

The library document lives in a Text datablock of the scene (library_store); these operators are
thin wrappers over walktune.io.library_file, which builds the native Delaunay index and validates.
"""

import os
import traceback

import bpy
from bpy.props import BoolProperty, StringProperty
from bpy_extras.io_utils import ExportHelper, ImportHelper

from . import library_store, preferences, tuned_sets


def _format_errors():
    from ..io.json_util import FormatError
    from .tune_job import TuneFailed

    return (FormatError, TuneFailed, OSError)


def _coverage_text(doc):
    count, lengths, heights = library_store.summary(doc)
    if not count:
        return "empty"
    return "%d samples, step length %.3f-%.3f m, step height %.3f-%.3f m" % (
        count, lengths[0], lengths[1], heights[0], heights[1])


class WALKTUNE_OT_add_to_library(bpy.types.Operator):
    """Add the active armature's tuned parameter sets to the scene's gait library"""

    bl_idname = "walktune.add_to_library"
    bl_label = "Add Tuned Sets"
    bl_description = ("Add the tuned parameter sets of the active armature (one per tuned gait cycle) to the "
                      "scene's gait library and rebuild its triangulation; a re-tuned cycle replaces its sample")
    bl_options = {'REGISTER', 'UNDO'}

    armature: StringProperty(name="Armature", description="Armature whose sets are added (empty: the active object)")

    def execute(self, context):
        obj = bpy.data.objects.get(self.armature) if self.armature else context.active_object
        if obj is None or obj.type != 'ARMATURE':
            self.report({'ERROR'}, "select an armature with tuned parameter sets (run Tune first)")
            return {'CANCELLED'}
        try:
            new = library_store.samples_of([obj])
            if not new:
                self.report({'ERROR'}, "%s has no tuned parameter sets; run Tune first" % obj.name)
                return {'CANCELLED'}
            old = library_store.document(context.scene)
            samples = library_store.merged((old or {}).get("samples") or [], new)
            doc = library_store.build(samples)
            library_store.set_document(context.scene, doc)
        except (tuned_sets.TunedSetsError,) + _format_errors() as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        self.report({'INFO'}, "Added %d sets of %s; library: %s" % (len(new), obj.name, _coverage_text(doc)))
        return {'FINISHED'}


class WALKTUNE_OT_build_library(bpy.types.Operator):
    """Build the scene's gait library from the tuned parameter sets of its armatures"""

    bl_idname = "walktune.build_library"
    bl_label = "Build Library"
    bl_description = ("Build the scene's gait library anew from the tuned parameter sets of every armature in "
                      "the scene (or the selected ones), with its Delaunay triangulation over step length "
                      "and step height")
    bl_options = {'REGISTER', 'UNDO'}

    selected_only: BoolProperty(name="Selected Only", description="Use the selected armatures only", default=False)

    def execute(self, context):
        objects = context.selected_objects if self.selected_only else context.scene.objects
        try:
            samples = library_store.merged([], library_store.samples_of(objects))
            if not samples:
                self.report({'ERROR'}, "no armature %shas tuned parameter sets; run Tune first"
                            % ("selected " if self.selected_only else "in the scene "))
                return {'CANCELLED'}
            doc = library_store.build(samples)
            text = library_store.set_document(context.scene, doc)
        except (tuned_sets.TunedSetsError,) + _format_errors() as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        except Exception as exc:
            traceback.print_exc()
            self.report({'ERROR'}, "walktune library build failed unexpectedly: %s" % exc)
            return {'CANCELLED'}
        self.report({'INFO'}, "Built library in Text %r: %s" % (text.name, _coverage_text(doc)))
        return {'FINISHED'}


class _LibraryFileDialog:
    """The file dialog of Save Library and Load Library: JSON files, opening at the preferences' path."""

    filename_ext = ".json"
    filter_glob: StringProperty(default="*.json", options={'HIDDEN'})

    def invoke(self, context, event):
        default = preferences.get(context).library_path
        if default and not self.filepath:
            self.filepath = bpy.path.abspath(default)
        return super().invoke(context, event)


class WALKTUNE_OT_save_library(_LibraryFileDialog, bpy.types.Operator, ExportHelper):
    """Write the scene's gait library to a walktune.library JSON file"""

    bl_idname = "walktune.save_library"
    bl_label = "Save Library"
    bl_description = "Write the scene's gait library to a JSON file (walktune.library), atomically"

    def execute(self, context):
        from ..io.library_file import save_library

        path = bpy.path.abspath(self.filepath)
        try:
            library = library_store.validated(context.scene)
            if not os.path.isdir(os.path.dirname(os.path.abspath(path))):
                raise OSError("folder %s does not exist" % os.path.dirname(os.path.abspath(path)))
            save_library(path, library.doc)
        except _format_errors() as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        self.report({'INFO'}, "Saved the gait library (%s) to %s" % (_coverage_text(library.doc), path))
        return {'FINISHED'}


class WALKTUNE_OT_load_library(_LibraryFileDialog, bpy.types.Operator, ImportHelper):
    """Load a walktune.library JSON file as the scene's gait library"""

    bl_idname = "walktune.load_library"
    bl_label = "Load Library"
    bl_description = "Read and validate a gait library file (walktune.library JSON) and make it the scene's library"
    bl_options = {'REGISTER', 'UNDO'}

    def execute(self, context):
        from ..io.library_file import load_library

        path = bpy.path.abspath(self.filepath)
        try:
            library = load_library(path)
        except _format_errors() as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        library_store.set_document(context.scene, library.doc)
        self.report({'INFO'}, "Loaded the gait library %s: %s" % (path, _coverage_text(library.doc)))
        return {'FINISHED'}


CLASSES = (WALKTUNE_OT_add_to_library, WALKTUNE_OT_build_library, WALKTUNE_OT_save_library,
           WALKTUNE_OT_load_library)
