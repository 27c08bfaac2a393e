"""The "Library" panel of the Walk tab: the scene's gait library (sample count and coverage) and its
add / build / save / load operators."""

import bpy

from . import library_ops, library_store, tuned_sets


class WALKTUNE_PT_library(bpy.types.Panel):
    """The scene's gait library of tuned samples"""

    bl_idname = "WALKTUNE_PT_library"
    bl_label = "Library"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "Walk"

    def draw(self, context):
        draw_library(self.layout, context)


def draw_library(layout, context):
    """The Library panel's content, into `layout`; every line fits the sidebar at its default width."""
    scene = context.scene
    doc = library_store.document(scene)
    count, lengths, heights = library_store.summary(doc)
    col = layout.box().column(align=True)
    text = library_store.text_of(scene)
    if text is None:
        col.label(text="No library yet", icon='INFO')
    elif doc is None:
        col.label(text="Not a library:", icon='ERROR')
        col.label(text="Text %s" % text.name)
    else:
        col.label(text="%d sample%s" % (count, "" if count == 1 else "s"), icon='OUTLINER_DATA_LIGHTPROBE')
        if count:
            # The samples' own steps: what Tune shows as the Set's step, not the MoCap's.
            col.label(text="Sets' steps (m):")
            col.label(text="Length %.3f-%.3f" % lengths)
            col.label(text="Height %.3f-%.3f" % heights)
            if count >= 3:
                col.label(text="Triangulated", icon='CHECKMARK')
            else:
                col.label(text="Needs %d more samples" % (3 - count), icon='ERROR')

    obj = context.active_object
    sets = tuned_sets.load_or_empty(obj) if obj is not None and obj.type == 'ARMATURE' else []
    col = layout.column(align=True)
    row = col.row(align=True)
    row.enabled = bool(sets)
    row.operator(library_ops.WALKTUNE_OT_add_to_library.bl_idname,
                 text="Add %d Set%s" % (len(sets), "" if len(sets) == 1 else "s"), icon='ADD')
    row = col.row(align=True)
    op = row.operator(library_ops.WALKTUNE_OT_build_library.bl_idname, text="Build", icon='MOD_TRIANGULATE')
    op.selected_only = scene.walktune_library.selected_only
    row.prop(scene.walktune_library, "selected_only", text="", icon='RESTRICT_SELECT_OFF')
    row = col.row(align=True)
    sub = row.row(align=True)
    sub.enabled = doc is not None
    sub.operator(library_ops.WALKTUNE_OT_save_library.bl_idname, text="Save", icon='EXPORT')
    row.operator(library_ops.WALKTUNE_OT_load_library.bl_idname, text="Load", icon='IMPORT')


CLASSES = (WALKTUNE_PT_library,)
