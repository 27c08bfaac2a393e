"""The MoCap panel's draw code, run against a recording layout (background Blender has no UI)."""

import types

import bpy

import support
from walktune.blender import clip_info, panels


class _Layout:
    """Stands in for bpy.types.UILayout: every call returns another recorder and is logged."""

    def __init__(self, log):
        self._log = log
        self.use_property_split = False
        self.use_property_decorate = False
        self.enabled = True

    def __getattr__(self, name):
        def call(*args, **kwargs):
            self._log.append((name, args, kwargs))
            return _Layout(self._log)

        return call


def _draw(obj):
    log = []
    context = types.SimpleNamespace(active_object=obj, scene=bpy.context.scene)
    panels.draw_mocap(_Layout(log), context)
    return [kwargs.get("text", "") for name, _, kwargs in log if name in ("label", "operator")]


def test_panel_without_a_clip_offers_the_importer():
    texts = _draw(None)
    assert any("Import MoCap BVH" in t for t in texts)


def test_panel_shows_the_missing_analysis():
    obj = support.walktune_import(support.data_file("tiny_chain.bvh"), scale=0.1)
    texts = _draw(obj)
    assert "tiny_chain.bvh" in texts
    assert "No walk found" in texts


def test_panel_lists_steps_and_cycles_of_a_real_clip():
    obj = support.walktune_import(support.shared_clip("cmu_07_01_walk.bvh"), scale=0.0)
    settings = bpy.context.scene.walktune_mocap_panel
    settings.show_steps = True
    settings.show_cycles = True
    settings.max_rows = 2
    texts = _draw(obj)
    assert any(t.startswith("Speed ") for t in texts)
    assert any(t.endswith(" steps, mean:") for t in texts) and any(t.endswith(" m long") for t in texts)
    assert "Frame" in texts and "Length" in texts and "Start" in texts
    assert any(t.startswith("Legs found (CMU)") for t in texts)
    steps = len(clip_info.load(obj)["gait"]["steps"])
    if steps > 2:
        assert "... %d more" % (steps - 2) in texts


def test_redo_panels_hide_the_object_names_and_batch_options():
    # Set from the panels (or by the batch), not edited after the fact: empty fields in the redo panel.
    hidden = {"walk_bake": ("rig", "path", "library_file", "print_progress"), "walk_plan": ("rig", "path"),
              "walk_remove_bake": ("rig",), "tune": ("armature", "print_progress"), "preview": ("armature",),
              "show_action": ("armature",)}
    for name, props in hidden.items():
        rna = getattr(bpy.ops.walktune, name).get_rna_type()
        for prop in props:
            assert rna.properties[prop].is_hidden and rna.properties[prop].is_skip_save, (name, prop)
    assert not bpy.ops.walktune.tune.get_rna_type().properties["budget"].is_hidden  # Worth redoing with another.


def test_the_importer_says_its_unit_in_words_and_a_given_scale_wins():
    from walktune.blender.import_bvh import WALKTUNE_OT_import_bvh, unit_scale_of

    def drawn(unit):
        log = []
        operator = types.SimpleNamespace(layout=_Layout(log), unit=unit, scale=0.0, update_scene_fps=True)
        WALKTUNE_OT_import_bvh.draw(operator, bpy.context)
        return [args[1] for name, args, kwargs in log if name == "prop" and args[1] in ("unit", "scale")]

    # Automatic is a word in the menu, not a 0.000000 in a number field; the number shows for Custom only.
    assert drawn('AUTO') == ["unit"]
    assert drawn('CUSTOM') == ["unit", "scale"]
    items = {i.identifier: i.name for i in bpy.ops.walktune.import_bvh.get_rna_type().properties["unit"].enum_items}
    assert items['AUTO'] == "Automatic"
    assert unit_scale_of('AUTO', 0.0) == 0.0
    assert unit_scale_of('CENTIMETRE', 0.0) == 0.01
    assert unit_scale_of('CMU', 0.0) == 0.056444
    assert unit_scale_of('AUTO', 0.0254) == 0.0254  # A script's scale= wins.


