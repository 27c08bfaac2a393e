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
    panel = types.SimpleNamespace(layout=_Layout(log), _draw_steps=panels.WALKTUNE_PT_mocap._draw_steps,
                                  _draw_cycles=panels.WALKTUNE_PT_mocap._draw_cycles)
    context = types.SimpleNamespace(active_object=obj, scene=bpy.context.scene)
    panels.WALKTUNE_PT_mocap.draw(panel, context)
    return [kwargs.get("text", "") for name, _, kwargs in log if name in ("label", "operator")]


def test_panel_without_a_clip_offers_the_importer():
    texts = _draw(None)
    assert any("Import MoCap BVH" in t for t in texts)


def test_panel_shows_the_missing_analysis():
    obj = support.walktune_import(support.data_file("tiny_chain.bvh"), scale=0.1)
    texts = _draw(obj)
    assert "tiny_chain.bvh" in texts
    assert "No gait analysis" in texts


def test_panel_lists_steps_and_cycles_of_a_real_clip():
    obj = support.walktune_import(support.shared_clip("cmu_07_01_walk.bvh"), scale=0.0)
    settings = bpy.context.scene.walktune_mocap_panel
    settings.show_steps = True
    settings.show_cycles = True
    settings.max_rows = 2
    texts = _draw(obj)
    assert any(t.startswith("Speed ") for t in texts)
    assert any(" steps, mean length " in t for t in texts)
    assert "Foot" in texts and "Length" in texts and "Start" in texts
    steps = len(clip_info.load(obj)["gait"]["steps"])
    if steps > 2:
        assert "... %d more" % (steps - 2) in texts
