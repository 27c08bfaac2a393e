"""The truncation check (label_fit) itself, and every Walk-tab panel in the states the UI tests drive,
drawn headless at Blender's default sidebar width and UI scale 1. The windowed tests
(test_addon_ui.py, test_walk_ui.py) run the same check on the panels Blender really draws, at the
region's real width."""

import types

import bpy
import pytest

import label_fit
import support
from walktune.blender import library_panel, panels, tune_panel, walk_panel, walk_props

WIDTH = label_fit.layout_width(label_fit.DEFAULT_SIDEBAR_PX, 1.0)


def _overflows(draw, context=None):
    return label_fit.check_panel(draw, context or bpy.context, width=WIDTH, scale=1.0)


def _labels(*texts, icon='NONE', box=False):
    def draw(layout, _context):
        col = layout.box().column() if box else layout.column()
        for text in texts:
            col.label(text=text, icon=icon)
    return draw


def test_the_check_measures_text_in_the_interface_font():
    assert label_fit.text_width("Scale", 1.0) > 20
    assert label_fit.text_width("Scale 0.056444 m per unit", 2.0) == pytest.approx(
        2 * label_fit.text_width("Scale 0.056444 m per unit", 1.0), rel=0.1)


def test_a_label_longer_than_the_sidebar_is_caught_and_a_short_one_is_not():
    assert _overflows(_labels("Speed 1.23 m/s")) == []
    # One the issue saw cut at the default width.
    (where, texts, need, given), = _overflows(_labels("Scale 0.056444 m per unit (detected)"))
    assert texts == ["Scale 0.056444 m per unit (detected)"] and need > given == pytest.approx(WIDTH)
    # What fits in a column is cut in a box beside an icon.
    assert _overflows(_labels("3 steps, mean length 0.75 m, height 0.187 m", box=True))
    assert _overflows(_labels("21 Scale 0.056444 m per", icon='ERROR', box=True))
    assert _overflows(_labels("A deliberately long label that no sidebar holds"))


def test_a_row_shares_its_width_and_cuts_all_when_too_full():
    settings = bpy.context.scene.walktune_mocap_panel

    def toggles(layout, _context):
        row = layout.row(align=True)
        row.prop(settings, "show_steps", toggle=True)
        row.prop(settings, "show_cycles", toggle=True)
        row.prop(settings, "max_rows")

    # The MoCap panel's old row ("Gait Cy...", "R 12").
    cut = _overflows(toggles)
    assert [texts for _, texts, _, _ in cut] == [["Steps"], ["Gait Cycles"], ["Rows", "12"]]

    def two(layout, _context):
        row = layout.row(align=True)
        row.prop(settings, "show_steps", toggle=True)
        row.prop(settings, "show_cycles", text="Cycles", toggle=True)

    assert _overflows(two) == []


def test_columns_of_a_grid_and_a_split_get_their_share():
    def grid(layout, _context):
        flow = layout.box().grid_flow(columns=4, even_columns=True)
        for text in ("Foot", "Frame", "Length", "Height"):
            flow.label(text=text)

    assert {texts[0] for _, texts, _, _ in _overflows(grid)} >= {"Length", "Height"}

    def split(layout, _context):
        parts = layout.split(factor=0.2)
        parts.label(text="Step length")
        parts.label(text="0.751")

    assert [texts for _, texts, _, _ in _overflows(split)] == [["Step length"]]


def _context(**kw):
    base = {"active_object": bpy.context.view_layer.objects.active, "scene": bpy.context.scene,
            "preferences": bpy.context.preferences, "region": None}
    base.update(kw)
    return types.SimpleNamespace(**base)


PANELS = (panels.draw_mocap, tune_panel.draw_tune, library_panel.draw_library, walk_panel.draw_path_walk)


def _all_fit(state):
    context = _context()
    for draw in PANELS:
        assert _overflows(draw, context) == [], "%s, %s" % (state, draw.__name__)
    path = bpy.context.scene.walktune_path_walk.path
    if path is not None:
        for index, segment in enumerate(path.walktune_segments):
            def row(layout, _context, segment=segment, index=index):
                walk_panel.WALKTUNE_UL_walk_segments.draw_item(None, _context, layout, path, segment, 0, path,
                                                               "walktune_segments", index)
            assert label_fit.check_panel(row, context, width=WIDTH - label_fit.LIST_MARGIN_U * 20,
                                         scale=1.0) == [], state


def test_every_panel_fits_in_the_states_the_ui_tests_drive(tmp_path):
    from test_addon_operators import write_walks
    from test_walk_ui import build_scene

    _all_fit("an empty file")
    clip = write_walks(tmp_path, ((0.6, 0.1),), cycles=4)[0]
    support.walktune_import(clip, scale=0.0)
    settings = bpy.context.scene.walktune_mocap_panel
    settings.show_steps = settings.show_cycles = True
    _all_fit("imported, steps and cycles listed")
    assert bpy.ops.walktune.tune(cycle=0, budget=300) == {'FINISHED'}
    assert bpy.ops.walktune.preview(cycles=2) == {'FINISHED'}
    assert bpy.ops.walktune.build_library() == {'FINISHED'}
    _all_fit("tuned, previewed, library of one")
    # A clip whose file name is longer than the sidebar is wide.
    long_name = tmp_path / "cmu_03_01_walk_uneven_terrain_take_two.bvh"
    long_name.write_bytes(open(clip, "rb").read())
    support.walktune_import(str(long_name), scale=0.0)
    _all_fit("a clip with a long name")

    bpy.ops.wm.read_factory_settings(use_empty=True)
    rig, path = build_scene()
    walk = bpy.context.scene.walktune_path_walk
    walk.rig = walk.path = None
    with pytest.raises(RuntimeError):
        bpy.ops.walktune.walk_bake()
    _all_fit("Bake without a rig")
    walk.rig = rig
    _all_fit("rig, no path")
    walk.path = path
    walk.library = 'SCENE'
    with pytest.raises(RuntimeError):
        bpy.ops.walktune.walk_bake()
    _all_fit("Bake without a scene library")
    walk.library = 'DEFAULT'
    assert bpy.ops.walktune.walk_plan() == {'FINISHED'}
    _all_fit("planned")
    path.walktune_segments[1].step_length_m = 1.5
    with pytest.raises(RuntimeError):
        bpy.ops.walktune.walk_plan()
    _all_fit("a failed plan over the old one")
    path.walktune_segments[1].step_length_m = 0.8
    rig.scale = (1.0, 1.0, 1.5)
    bpy.context.view_layer.update()
    _all_fit("a rig scaled unevenly")
    rig.scale = (1.0, 1.0, 1.0)
    assert bpy.ops.walktune.walk_bake() == {'FINISHED'}
    _all_fit("baked")
    bpy.data.actions[walk_props.stored_bake(rig)["action"]].name = "a_walk_with_a_name_longer_than_the_sidebar"
    walk_props.store_bake(rig, dict(walk_props.stored_bake(rig), action="a_walk_with_a_name_longer_than_the_sidebar"))
    _all_fit("baked into an Action with a long name")
