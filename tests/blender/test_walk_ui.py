"""The Path Walk panel's parts: segments stored on the curve, the curve as a path in the rig's space,
the Plan / Bake / Remove operators and the failures they keep on the curve, the footprint outlines,
what the panel draws (into a recording stand-in for its layout, as panels do not draw in -b), the
batch bake's argument checks, and (in a second Blender with a window under Xvfb) the panel and the
footprint overlay drawing in every state.

The windowed part runs this same file as its script (``__main__`` below): a timer state machine
builds a small scene, opens the sidebar's Walk tab, runs Bake with nothing picked, plans, fails a
plan, scales the rig unevenly, bakes and removes the walk, redrawing in between, and on every draw
measures each text of the panel and of its segment list against the width it gets (label_fit); then
writes what drew, what would be cut (and any exception) as JSON for the pytest side to check.
"""

import json
import math
import re
import os
import shutil
import subprocess
import sys
import traceback

HERE = os.path.dirname(os.path.abspath(__file__))
REPO_ROOT = os.path.dirname(os.path.dirname(HERE))
CMU_LIKE = os.path.join(REPO_ROOT, "tests", "data", "bvh", "skeletons", "cmu_like.bvh")
SEGMENTS = [{"start_m": 0.0, "step_length_m": 0.68, "step_height_m": 0.13, "rise_m": 0.0},
            {"start_m": 2.04, "step_length_m": 0.8, "step_height_m": 0.2, "rise_m": 0.1}]


def build_scene():
    """A walktune-imported cmu_like rig and a straight 3.64 m Poly path with SEGMENTS, set in the panel."""
    import bpy

    from walktune.blender import walk_props

    assert bpy.ops.walktune.import_bvh(filepath=CMU_LIKE) == {'FINISHED'}
    rig = bpy.context.active_object
    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = 30, 1.0
    curve = bpy.data.curves.new("path", 'CURVE')
    curve.dimensions = '3D'
    spline = curve.splines.new('POLY')
    spline.points.add(1)
    spline.points[0].co = (0.0, 0.0, -1.03, 1.0)
    spline.points[1].co = (0.0, 3.64, -1.03, 1.0)
    path = bpy.data.objects.new("path", curve)
    scene.collection.objects.link(path)
    walk_props.set_segments(path, SEGMENTS)
    scene.walktune_path_walk.rig = rig
    scene.walktune_path_walk.path = path
    return rig, path


def _run_in_window(result_path):
    import bpy

    sys.path.insert(0, os.path.join(REPO_ROOT, "addon"))
    sys.path.insert(0, HERE)
    import support  # noqa: F401  (puts tools/ on sys.path)
    import label_fit
    import sidebar_clicks
    from walktune.blender import footprint_draw, walk_panel, walk_props

    draws, errors, overlay = {}, [], {"calls": 0, "with_lines": 0}
    # Every text drawn cut at the sidebar's width (label_fit), with the step it was drawn in.
    cut, widths = [], set()

    def keep_cut(items):
        for item in items:
            if [state["step"]] + list(item) not in cut:
                cut.append([state["step"]] + list(item))

    def panel_draw(self, context):
        try:
            keep_cut(label_fit.check_panel(walk_panel.draw_path_walk, context, real_layout=self.layout,
                                           where="WALKTUNE_PT_path_walk"))
        except Exception:
            errors.append("WALKTUNE_PT_path_walk: " + traceback.format_exc())
            raise
        widths.add((context.region.width, context.preferences.system.ui_scale))
        key = state["step"]
        draws[key] = draws.get(key, 0) + 1

    walk_panel.WALKTUNE_PT_path_walk.draw = panel_draw
    draw_item = walk_panel.WALKTUNE_UL_walk_segments.draw_item

    def list_row(self, context, layout, data, item, icon, active_data, active_prop, index=0):
        # (Blender checks a UIList's draw_item against its own signature when registering it.)
        draws["list_rows"] = draws.get("list_rows", 0) + 1
        scale = context.preferences.system.ui_scale
        width = label_fit.layout_width(context.region.width, scale) - label_fit.LIST_MARGIN_U * 20 * scale
        keep_cut(label_fit.check_panel(
            lambda fit, ctx: draw_item(self, ctx, fit, data, item, icon, active_data, active_prop, index), context,
            real_layout=layout, where="WALKTUNE_UL_walk_segments", width=width))

    walk_panel.WALKTUNE_UL_walk_segments.draw_item = list_row
    draw_footprints = footprint_draw.draw

    def counted_draw():
        try:
            draw_footprints()
        except Exception:
            errors.append("footprint_draw: " + traceback.format_exc())
            raise
        overlay["calls"] += 1
        if footprint_draw._lines_for(bpy.context.scene):
            overlay["with_lines"] += 1

    footprint_draw.draw = counted_draw  # add_handlers registers whatever draw is at register time.
    import walktune

    walktune.register()
    report = {"errors": errors, "steps": []}
    state = {"step": "setup", "tabs": 0, "wait": 0}

    def finish(ok, message=""):
        report.update(ok=ok, message=message, draws=draws, overlay=overlay, cut=cut, widths=sorted(widths))
        with open(result_path, "w") as f:
            json.dump(report, f, indent=1)
        bpy.ops.wm.quit_blender()

    def redraw():
        area = sidebar_clicks.main_view3d()[1]
        for region in area.regions:
            region.tag_redraw()

    def ops(window, area, region):
        return bpy.context.temp_override(window=window, area=area, region=region)

    def advance():
        window, area, region, ui = sidebar_clicks.main_view3d()
        s = state["step"]
        report["steps"].append(s)
        if s == "setup":
            for obj in list(bpy.data.objects):
                bpy.data.objects.remove(obj)
            with ops(window, area, region):
                build_scene()
            area.spaces.active.show_region_ui = True
            sidebar_clicks.close_splash(window)
            state["step"] = "tab"
            return 0.2
        if s == "tab":
            if draws.get("tab"):
                state["step"] = "unpicked"
                return 0.1
            redraw()
            sidebar_clicks.click_tab(window, ui, state["tabs"])
            state["tabs"] += 1
            return 0.1
        if s == "unpicked":
            # Nothing picked, Bake run anyway (F3): the message beside the Rig field.
            settings = bpy.context.scene.walktune_path_walk
            report["picked"] = (settings.rig.name, settings.path.name)
            settings.rig = settings.path = None
            with ops(window, area, region):
                try:
                    bpy.ops.walktune.walk_bake()
                except RuntimeError:  # The operator's error report, raised for a Python caller.
                    pass
            report["unpicked_error"] = walk_props.current_input_error(bpy.context.scene)
            state["step"] = "repicked"
            redraw()
            return 0.5
        if s == "repicked":
            settings = bpy.context.scene.walktune_path_walk
            settings.rig, settings.path = (bpy.data.objects[name] for name in report["picked"])
            state["step"] = "segments"
            redraw()
            return 0.3
        if s == "segments":
            path = bpy.context.scene.walktune_path_walk.path
            with ops(window, area, region):
                assert bpy.ops.walktune.walk_segment_add() == {'FINISHED'}
                assert bpy.ops.walktune.walk_segment_remove() == {'FINISHED'}
            report["segments_after_edit"] = walk_props.segments_of(path)
            state["step"] = "plan"
            redraw()
            return 0.3
        if s == "plan":
            with ops(window, area, region):
                assert bpy.ops.walktune.walk_plan() == {'FINISHED'}
            report["overlay_before_plan"] = dict(overlay)
            state["step"] = "planned"
            redraw()
            return 0.5
        if s == "planned":
            # A step the legs cannot make: the failure and the old plan are drawn.
            path = bpy.context.scene.walktune_path_walk.path
            path.walktune_segments[1].step_length_m = 1.5
            with ops(window, area, region):
                try:
                    bpy.ops.walktune.walk_plan()
                except RuntimeError:  # The operator's error report, raised for a Python caller.
                    pass
            report["failure"] = walk_props.current_error(path, bpy.context.scene.walktune_path_walk.rig)
            state["step"] = "failed"
            redraw()
            return 0.5
        if s == "failed":
            # A rig scaled differently along one axis: the panel says so under the rig.
            settings = bpy.context.scene.walktune_path_walk
            settings.path.walktune_segments[1].step_length_m = SEGMENTS[1]["step_length_m"]
            settings.rig.scale = (1.0, 1.0, 1.5)
            state["step"] = "scaled"
            redraw()
            return 0.5
        if s == "scaled":
            bpy.context.scene.walktune_path_walk.rig.scale = (1.0, 1.0, 1.0)
            with ops(window, area, region):
                assert bpy.ops.walktune.walk_bake('EXEC_DEFAULT') == {'FINISHED'}
            state["step"] = "baked"
            redraw()
            return 0.5
        if s == "baked":
            rig = bpy.context.scene.walktune_path_walk.rig
            report["baked_action"] = walk_props.stored_bake(rig)["action"]
            with ops(window, area, region):
                assert bpy.ops.walktune.walk_remove_bake() == {'FINISHED'}
            report["bake_after_remove"] = walk_props.stored_bake(rig)
            state["step"] = "removed"
            redraw()
            return 0.5
        if s == "removed":
            finish(True)
            return None
        raise AssertionError("unknown step %r" % s)

    def step():
        try:
            return advance()
        except Exception:
            finish(False, traceback.format_exc())
            return None

    bpy.app.timers.register(step, first_interval=0.5)


if __name__ == "__main__":
    _run_in_window(sys.argv[sys.argv.index("--") + 1])

else:
    import bpy
    import numpy as np
    import pytest
    from mathutils import Matrix, Vector

    import label_fit
    import support
    from walktune import walk_checks
    from walktune.blender import batch_commands, curve_path, footprint_draw, walk_props

    def _bezier_path(points, name="curve"):
        curve = bpy.data.curves.new(name, 'CURVE')
        curve.dimensions = '3D'
        curve.resolution_u = 8
        spline = curve.splines.new('BEZIER')
        spline.bezier_points.add(len(points) - 1)
        for bp, co in zip(spline.bezier_points, points):
            bp.co = co
            bp.handle_left_type = bp.handle_right_type = 'VECTOR'
        obj = bpy.data.objects.new(name, curve)
        bpy.context.scene.collection.objects.link(obj)
        return obj

    def test_segments_round_trip_on_the_curve_and_survive_saving(tmp_path):
        _, path = build_scene()
        assert walk_props.segments_of(path) == SEGMENTS  # Rounded back from single precision.
        out = str(tmp_path / "segments.blend")
        bpy.ops.wm.save_as_mainfile(filepath=out)
        bpy.ops.wm.open_mainfile(filepath=out)
        assert walk_props.segments_of(bpy.data.objects["path"]) == SEGMENTS
        assert bpy.context.scene.walktune_path_walk.path.name == "path"

    def test_add_and_remove_segments_keep_the_first_at_zero():
        _, path = build_scene()
        path.walktune_segment_index = 0
        assert bpy.ops.walktune.walk_segment_add() == {'FINISHED'}
        starts = [s["start_m"] for s in walk_props.segments_of(path)]
        assert starts == [0.0, 1.02, 2.04]  # Halfway between the active segment and the next.
        assert path.walktune_segment_index == 1
        path.walktune_segment_index = 0
        assert bpy.ops.walktune.walk_segment_remove() == {'FINISHED'}
        segments = walk_props.segments_of(path)
        assert [s["start_m"] for s in segments] == [0.0, 2.04]
        assert segments[0]["step_length_m"] == SEGMENTS[0]["step_length_m"]

    def test_bezier_curve_points_in_world_and_in_a_moved_rigs_space():
        path = _bezier_path([(0, 0, 0), (0, 2, 0), (1, 3, 0)])
        path.location = (1.0, 0.0, 0.5)
        bpy.context.view_layer.update()
        world = curve_path.world_points(path)
        assert world.shape == (17, 3)  # Two pieces of resolution 8.
        assert np.allclose(world[0], (1, 0, 0.5)) and np.allclose(world[-1], (2, 3, 0.5))
        assert curve_path.path_length(path) == pytest.approx(2 + math.sqrt(2), abs=1e-6)
        rig = bpy.data.objects.new("rig", bpy.data.armatures.new("rig"))
        bpy.context.scene.collection.objects.link(rig)
        rig.matrix_world = Matrix.Translation((0, 1, 0)) @ Matrix.Rotation(math.pi / 2, 4, 'Z') @ Matrix.Scale(2, 4)
        bpy.context.view_layer.update()
        local, scale = curve_path.armature_points(path, rig)
        assert scale == pytest.approx(2.0)
        back = np.array([tuple(rig.matrix_world @ Vector(p)) for p in local])
        assert np.allclose(back, world, atol=1e-6)  # Blender matrices are single precision.
        segs = curve_path.segments_in_armature_space(SEGMENTS, scale)
        assert segs[1] == pytest.approx({"start_m": 1.02, "step_length_m": 0.4, "step_height_m": 0.1, "rise_m": 0.05})

    def test_rigs_without_one_scale_and_paths_without_one_spline_are_refused():
        rig = bpy.data.objects.new("stretched", bpy.data.armatures.new("stretched"))
        bpy.context.scene.collection.objects.link(rig)
        rig.scale = (1.0, 1.0, 1.5)
        bpy.context.view_layer.update()
        with pytest.raises(curve_path.PathError, match=r"rig 'stretched' has non-uniform scale \(1, 1, 1.5\)"):
            curve_path.rig_scale(rig)
        rig.scale = (-1.0, 1.0, 1.0)
        bpy.context.view_layer.update()
        with pytest.raises(curve_path.PathError, match="mirrored"):
            curve_path.rig_scale(rig)
        path = _bezier_path([(0, 0, 0), (0, 1, 0)])
        path.data.splines.new('POLY').points.add(1)
        with pytest.raises(curve_path.PathError, match="path curve 'curve' has 2 splines"):
            curve_path.world_points(path)
        with pytest.raises(curve_path.PathError, match="not a curve"):
            curve_path.world_points(rig)

    def test_footprint_outline_is_the_plans_sole_along_the_heading_and_the_slope():
        sole = [0.06, 0.25, 0.04]  # heel_m, front_m, half_width_m
        step = {"foot": "L", "position": [0.0, 1.0, 0.5], "heading_rad": 0.0}
        outline = np.array(footprint_draw.footprint_outline(step, sole))
        assert outline.shape == (8, 3)  # Four sides, as line pairs.
        assert outline[:, 1].min() == pytest.approx(1.0 - 0.06) and outline[:, 1].max() == pytest.approx(1.25)
        assert outline[:, 0].min() == pytest.approx(-0.04) and outline[:, 0].max() == pytest.approx(0.04)
        assert np.allclose(outline[:, 2], 0.5 + footprint_draw._LIFT_M)
        turned = dict(step, position=[0.0, 0.0, 0.0], heading_rad=math.pi / 2)
        xs = [p[0] for p in footprint_draw.footprint_outline(turned, sole)]
        assert min(xs) == pytest.approx(-0.25) and max(xs) == pytest.approx(0.06)
        # On a slope, toes up: the front of the sole on the ground ahead, the heel below the ankle's.
        pitched = np.array(footprint_draw.footprint_outline(dict(step, pitch_rad=math.radians(10.0)), sole))
        z = {round(y, 6): h for _, y, h in pitched}
        assert z[1.25] == pytest.approx(0.5 + 0.25 * math.tan(math.radians(10.0)) + footprint_draw._LIFT_M)
        assert z[0.94] == pytest.approx(0.5 - 0.06 * math.tan(math.radians(10.0)) + footprint_draw._LIFT_M)

    def test_plan_stores_footprints_drawn_through_the_rig_and_paler_when_stale():
        rig, path = build_scene()
        assert bpy.ops.walktune.walk_plan() == {'FINISHED'}
        plan = walk_props.stored_plan(path)
        assert plan["rig"] == rig.name and walk_props.plan_is_current(path, plan)
        # Standing ends (the default): 2.04 m = 0.5 + 0.75 + 1 steps + half a step -> 2.75 of 0.742 m (4
        # footprints with the standing one); 1.6 m = half a step + 0.75 + 0.5 -> 1.75 of 0.914 m.
        assert [s["step_count"] for s in plan["segments"]] == [4, 3]
        lines = footprint_draw._lines_for(bpy.context.scene)
        assert set(lines) == {footprint_draw._COLORS["L"], footprint_draw._COLORS["R"]}
        assert sum(len(v) for v in lines.values()) == 8 * len(plan["footsteps"])
        first = np.array(plan["footsteps"][1]["position"]) + np.array(rig.matrix_world.translation)
        left = np.array(lines[footprint_draw._COLORS[plan["footsteps"][1]["foot"]]])
        assert np.linalg.norm(left[:, :2] - first[:2], axis=1).min() < 0.1
        # Each outline is its foot's sole as the planner laid it (walking along +Y here).
        sole = plan["sole_m"][plan["footsteps"][1]["foot"]]
        outline = left[:8] - first
        assert outline[:, 1].min() == pytest.approx(-sole["heel_m"], abs=1e-5)
        assert outline[:, 1].max() == pytest.approx(sole["front_m"], abs=1e-5)
        assert np.ptp(outline[:, 0]) == pytest.approx(2 * sole["half_width_m"], abs=1e-5)
        path.walktune_segments[1].step_height_m = 0.25
        assert set(footprint_draw._lines_for(bpy.context.scene)) == set(footprint_draw._STALE_COLORS.values())
        # An old plan stays plain on the ground: each foot its own colour, as opaque as a current one.
        stale = footprint_draw._STALE_COLORS
        assert stale["L"] != stale["R"] and all(c[3] >= footprint_draw._COLORS["L"][3] for c in stale.values())
        bpy.context.scene.walktune_path_walk.show_footprints = False
        assert footprint_draw._lines_for(bpy.context.scene) == {}
        footprint_draw.add_handlers()  # No window here: adds nothing.
        assert footprint_draw._handle is None

    def test_bake_records_the_action_and_remove_takes_it_off():
        rig, path = build_scene()
        own = rig.animation_data.action
        scene = bpy.context.scene
        scene.frame_end = 10
        assert bpy.ops.walktune.walk_bake() == {'FINISHED'}
        bake = walk_props.stored_bake(rig)
        assert rig.animation_data.action.name == bake["action"] != own.name
        assert bake["path"] == "path" and bake["library"] == "default library"
        assert scene.frame_end == bake["frame_start"] + bake["frame_count"] - 1 > 10
        assert len(walk_props.stored_plan(path)["swings"]) > 0
        assert bake["smoothing_s"] == pytest.approx(scene.walktune_path_walk.smoothing_s)
        assert bpy.ops.walktune.walk_remove_bake() == {'FINISHED'}
        assert walk_props.stored_bake(rig) is None and rig.animation_data.action == own
        assert bake["action"] not in bpy.data.actions

    @pytest.mark.parametrize("change, message", [
        (lambda rig, path: path.walktune_segments.clear(), "has no segments"),
        (lambda rig, path: setattr(path.walktune_segments[1], "start_m", 5.0), "is not before the end of the path"),
        (lambda rig, path: setattr(rig, "scale", (1, 2, 1)), "non-uniform scale"),
        (lambda rig, path: setattr(bpy.context.scene.walktune_path_walk, "path", None), "Pick the path curve"),
    ])
    def test_bad_inputs_cancel_the_bake_with_a_message(change, message):
        rig, path = build_scene()
        change(rig, path)
        with pytest.raises(RuntimeError, match=message):
            bpy.ops.walktune.walk_bake()
        assert walk_props.stored_bake(rig) is None

    class RecordingLayout:
        """Stands in for the panel's bpy.types.UILayout (panels do not draw in -b): keeps, in drawing
        order, every label (text, icon, drawn as an alert), property and operator put into it."""

        def __init__(self, items=None, parent=None):
            self.items = [] if items is None else items
            self.parent = parent
            self.alert, self.enabled, self.alignment = False, True, 'EXPAND'

        def _alerted(self):
            return self.alert or (self.parent is not None and self.parent._alerted())

        def _child(self, *_args, **_kwargs):
            return RecordingLayout(self.items, self)

        row = column = box = split = _child

        def label(self, text="", icon='NONE'):
            self.items.append(("label", text, icon, self._alerted()))

        def prop(self, data, name, **_kwargs):
            self.items.append(("prop", name))

        def operator(self, idname, **_kwargs):
            self.items.append(("operator", idname))

        def template_list(self, *_args, **_kwargs):
            self.items.append(("list",))

    def _panel():
        from walktune.blender import walk_panel

        layout = RecordingLayout()
        walk_panel.draw_path_walk(layout, bpy.context)
        return layout.items

    def _labels(items):
        return [item[1] for item in items if item[0] == "label"]

    def _plan_failing(path, index=1, length=1.5):
        path.walktune_segments[index].step_length_m = length
        with pytest.raises(RuntimeError, match="above what the walk allows"):
            bpy.ops.walktune.walk_plan()

    def test_a_failed_plan_stays_in_the_panel_over_the_old_plan_until_an_edit_or_a_new_plan(tmp_path):
        rig, path = build_scene()
        assert bpy.ops.walktune.walk_plan() == {'FINISHED'}
        old_plan = walk_props.stored_plan(path)
        _plan_failing(path)
        error = walk_props.current_error(path, rig)
        assert error["operation"] == "Plan" and error["rig"] == rig.name
        assert walk_props.stored_plan(path) == old_plan and not walk_props.plan_is_current(path, old_plan)
        items = _panel()
        labels = _labels(items)
        assert ("label", "Plan failed:", 'ERROR', True) in items
        # Wrapped into lines that fit the sidebar, all of it shown, in the alert colour.
        shown = [item for item in items if item[0] == "label"][labels.index("Plan failed:") + 1:]
        shown = shown[:[item[3] for item in shown].index(False)]
        # (Wrapped at spaces, and inside a word too long for a line.)
        assert "".join(item[1] for item in shown).replace(" ", "") == error["message"].replace(" ", "")
        assert len(shown) > 1 and max(len(line) for line in labels) < 30
        assert "Old plan: Plan failed" in labels
        assert "%d footprints" % len(old_plan["footsteps"]) in labels
        assert set(footprint_draw._lines_for(bpy.context.scene)) == set(footprint_draw._STALE_COLORS.values())

        # Kept in the file.
        out = str(tmp_path / "failed.blend")
        bpy.ops.wm.save_as_mainfile(filepath=out)
        bpy.ops.wm.open_mainfile(filepath=out)
        rig, path = bpy.data.objects["cmu_like"], bpy.data.objects["path"]
        assert walk_props.current_error(path, rig)["message"] == error["message"]
        assert "Plan failed:" in _labels(_panel())

        # An edit of the segments may be the fix: the failure is no longer shown.
        path.walktune_segments[1].step_length_m = 1.4
        assert walk_props.current_error(path, rig) is None and "Plan failed:" not in _labels(_panel())
        path.walktune_segments[1].step_length_m = 1.5
        assert walk_props.current_error(path, rig) is not None
        # A successful plan clears it.
        path.walktune_segments[1].step_length_m = SEGMENTS[1]["step_length_m"]
        assert bpy.ops.walktune.walk_plan() == {'FINISHED'}
        assert walk_props.ERROR_PROPERTY not in path
        labels = _labels(_panel())
        assert "Plan failed:" not in labels and not any(line.startswith("Old plan") for line in labels)

    @pytest.mark.parametrize("prop, value, name", [
        ("start_mode", 'MID_STRIDE', "Start"), ("end_mode", 'MID_STRIDE', "End"), ("hold_start", 12, "Hold Start"),
        ("hold_end", 8, "Hold End"), ("max_turn_deg", 30.0, "Max Turn per Step"), ("clamp", True, "Clamp"),
        ("library", 'SCENE', "Library"), ("ground_collection", "floor", "Ground"),
    ])
    def test_a_plan_is_old_once_a_setting_it_was_made_with_changes(prop, value, name):
        _, path = build_scene()
        settings = bpy.context.scene.walktune_path_walk
        assert bpy.ops.walktune.walk_plan() == {'FINISHED'}
        plan = walk_props.stored_plan(path)
        assert walk_props.plan_is_current(path, plan) and walk_props.plan_changes(path, plan) == []
        was = getattr(settings, prop)
        setattr(settings, prop, bpy.data.collections.new(value) if prop == "ground_collection" else value)
        label = settings.bl_rna.properties[prop].name
        assert label.startswith(name) and walk_props.plan_changes(path, plan) == [label]
        assert not walk_props.plan_is_current(path, plan)
        assert "%s changed: plan again" % label in " ".join(_labels(_panel()))
        assert set(footprint_draw._lines_for(bpy.context.scene)) == set(footprint_draw._STALE_COLORS.values())
        path.walktune_segments[0].step_height_m = 0.2
        assert walk_props.plan_changes(path, plan) == ["Segments", label]
        path.walktune_segments[0].step_height_m = SEGMENTS[0]["step_height_m"]
        setattr(settings, prop, was)
        assert walk_props.plan_is_current(path, plan)

    def test_the_panels_holds_go_as_far_as_the_walks():
        from walktune import path_walk

        props = bpy.context.scene.walktune_path_walk.bl_rna.properties
        assert props["hold_start"].hard_max == props["hold_end"].hard_max == path_walk.MAX_HOLD_FRAMES

    def test_the_panels_smoothing_is_the_walks():
        from walktune.native import _native

        prop = bpy.context.scene.walktune_path_walk.bl_rna.properties["smoothing_s"]
        assert prop.default == pytest.approx(_native.DEFAULT_SMOOTHING_S)
        assert prop.hard_min == 0.0 and prop.hard_max == pytest.approx(_native.MAX_SMOOTHING_S)

    def test_a_hold_at_a_mid_stride_end_is_not_a_change_and_a_setting_may_fix_a_failure():
        rig, path = build_scene()
        settings = bpy.context.scene.walktune_path_walk
        settings.end_mode = 'MID_STRIDE'
        assert bpy.ops.walktune.walk_plan() == {'FINISHED'}
        settings.hold_end = 20  # Holds only count at a standing end.
        assert walk_props.plan_is_current(path, walk_props.stored_plan(path))
        _plan_failing(path)
        assert walk_props.current_error(path, rig) is not None
        settings.clamp = True  # What the message asks for: the failure is no longer shown.
        assert walk_props.current_error(path, rig) is None and "Plan failed:" not in _labels(_panel())
        settings.clamp = False
        assert walk_props.current_error(path, rig) is not None

    def _no_rig(settings):
        settings.rig = None
        return "rig"

    def _no_path(settings):
        settings.path = None
        return "path"

    def _no_library_file(settings):
        settings.library = 'FILE'
        return "library"

    def _no_scene_library(settings):
        settings.library = 'SCENE'
        return "library"

    @pytest.mark.parametrize("take_away, message", [
        (_no_rig, "Pick the rig (an armature) that walks."),
        (_no_path, "Pick the path curve to walk along."),
        (_no_library_file, "Library is File but no library file is chosen: choose one."),
        (_no_scene_library, "The scene has no library yet: build one in the Library panel, or pick Default."),
    ])
    def test_bake_without_a_rig_path_or_library_says_so_in_the_panel_beside_that_field(take_away, message):
        rig, path = build_scene()
        settings = bpy.context.scene.walktune_path_walk
        field = take_away(settings)
        # As F3 would run it: the panel's buttons are greyed out without a rig or a path.
        with pytest.raises(RuntimeError, match=re.escape(message)):
            bpy.ops.walktune.walk_bake()
        error = walk_props.current_input_error(bpy.context.scene)
        assert error["operation"] == "Bake" and error["field"] == field and error["message"] == message
        items = _panel()
        labels = _labels(items)
        # Beside the field that fixes it (the library's file field is part of it), in the alert
        # colour, all of it, said once.
        field_at = items.index(("prop", field))
        fails_at = items.index(("label", "Bake failed:", 'ERROR', True))
        assert field_at < fails_at
        assert [item for item in items[field_at + 1:fails_at] if item != ("prop", "library_file")] == []
        shown = [item for item in items[fails_at + 1:] if item[0] == "label"]
        shown = shown[:([item[3] for item in shown] + [False]).index(False)]
        assert " ".join(item[1] for item in shown) == message
        assert labels.count("Bake failed:") == 1
        assert "Pick the rig that walks" not in labels and "Pick a curve to walk on" not in labels
        # Picking again (the fix) takes the message away; a bake then works.
        settings.rig, settings.path, settings.library = rig, path, 'DEFAULT'
        assert walk_props.current_input_error(bpy.context.scene) is None
        assert "Bake failed:" not in _labels(_panel())
        assert bpy.ops.walktune.walk_bake() == {'FINISHED'}
        assert walk_props.INPUT_ERROR_PROPERTY not in bpy.context.scene

    def test_a_missing_rig_or_path_is_asked_for_beside_its_field_and_the_buttons_stay():
        rig, path = build_scene()
        settings = bpy.context.scene.walktune_path_walk
        settings.rig = settings.path = None
        items = _panel()
        assert items.index(("prop", "rig")) < items.index(("label", "Pick the rig that walks", 'INFO', False)) \
            < items.index(("prop", "path")) < items.index(("label", "Pick a curve to walk on", 'INFO', False))
        assert ("operator", "walktune.walk_plan") in items and ("operator", "walktune.walk_bake") in items

    def test_rig_and_bake_errors_are_the_users_and_bugs_are_said_to_be_bugs(monkeypatch):
        from walktune import path_walk
        from walktune.blender import walk_bake

        rig, path = build_scene()
        unmapped = support.armature("unmapped", [("bone", (0, 0, 0), (0, 0, 1), None)])
        bpy.context.scene.walktune_path_walk.rig = unmapped
        for operator in (bpy.ops.walktune.walk_plan, bpy.ops.walktune.walk_bake):
            with pytest.raises(RuntimeError, match="armature 'unmapped': the walk needs a pelvis") as raised:
                operator()
            assert "unexpectedly" not in str(raised.value)
        assert "no role preset maps them all" in walk_props.current_error(path, unmapped)["message"]

        bpy.context.scene.walktune_path_walk.rig = rig

        def refuse(*_args, **_kwargs):
            raise walk_bake.BakeError("armature 'cmu_like': refused for the test")

        monkeypatch.setattr(walk_bake, "bake_walk", refuse)
        with pytest.raises(RuntimeError, match="refused for the test") as raised:
            bpy.ops.walktune.walk_bake()
        assert "unexpectedly" not in str(raised.value)
        assert walk_props.current_error(path, rig)["message"] == "armature 'cmu_like': refused for the test"

        def broken(*_args, **_kwargs):
            raise KeyError("footsteps")

        monkeypatch.setattr(path_walk, "plan", broken)
        with pytest.raises(RuntimeError, match="plan failed unexpectedly \\(KeyError: 'footsteps'\\)"):
            bpy.ops.walktune.walk_plan()
        assert "unexpectedly" in walk_props.current_error(path, rig)["message"]

    def test_the_panel_says_when_the_rigs_scale_differs_between_axes_before_plan():
        rig, _ = build_scene()
        assert not any(item[3] for item in _panel() if item[0] == "label")
        rig.scale = (1.0, 2.0, 1.0)
        bpy.context.view_layer.update()
        items = _panel()
        rig_at = items.index(("prop", "rig"))
        said = [item for item in items[rig_at:items.index(("prop", "path"))] if item[0] == "label"]
        assert said[0][2] == 'ERROR' and all(item[3] for item in said)
        assert "non-uniform scale (1, 2, 1)" in " ".join(item[1] for item in said)
        assert "Apply > Scale" in " ".join(item[1] for item in said)

    def test_a_planner_warning_is_said_once_with_the_plan_not_again_with_the_bake():
        rig, path = build_scene()
        assert bpy.ops.walktune.walk_bake() == {'FINISHED'}
        planner = "2 of 5 steps are longer or higher than the gait library's walks; they use its closest walk"
        own = "your action 'x' is kept unchanged (with a fake user); Remove Walk restores it"
        plan = walk_props.stored_plan(path)
        path[walk_props.PLAN_PROPERTY] = json.dumps(dict(plan, warnings=[planner]))
        walk_props.store_bake(rig, dict(walk_props.stored_bake(rig), warnings=[planner, own]))
        text = " ".join(_labels(_panel()))
        assert text.count(planner) == 1 and text.count(own) == 1

    def test_show_footprints_is_with_the_plan_results():
        _, path = build_scene()
        assert ("prop", "show_footprints") not in _panel()  # Nothing to show yet.
        assert bpy.ops.walktune.walk_plan() == {'FINISHED'}
        items = _panel()
        at = items.index(("prop", "show_footprints"))
        assert items.index(("operator", "walktune.walk_bake")) < at
        assert items[at - 1][0] == "label" and items[at - 1][1].endswith(" footprints")
        assert items[at + 1][0] == "label" and items[at + 1][1].startswith("0: 4 steps, 0.742 m")

    def test_the_turn_limit_is_set_in_the_panel_and_its_turning_steps_shown():
        _, path = build_scene()
        settings = bpy.context.scene.walktune_path_walk
        items = _panel()
        assert items.index(("prop", "max_turn_deg")) < items.index(("operator", "walktune.walk_plan"))
        # A U-turn 0.6 m wide, planned with 30 degrees a step at most.
        spline = path.data.splines[0]
        spline.points.add(2)
        for point, (x, y) in zip(spline.points, [(0.0, 0.0), (0.0, 3.0), (0.6, 3.0), (0.6, 0.0)]):
            point.co = (x, y, -1.03, 1.0)
        settings.max_turn_deg = 30.0
        assert bpy.ops.walktune.walk_plan() == {'FINISHED'}
        plan = walk_props.stored_plan(path)
        assert plan["max_turn_deg"] == 30.0 and plan["turning_steps"] > 0
        assert "%d turning steps" % plan["turning_steps"] in _labels(_panel())
        turns = walk_checks.measure_footprints(plan)
        assert turns["max_turn_deg"] <= 30.0 + 1e-6 and walk_checks.footprint_failures(turns) == []

    def _batch_error(argv, capsys):
        status = batch_commands.run(argv)
        err = capsys.readouterr().err.strip().splitlines()
        return status, err[-1] if err else ""

    def test_batch_bake_arguments_are_checked_before_anything_runs(tmp_path, capsys):
        bad = tmp_path / "bad.json"
        bad.write_text(json.dumps({"segments": [{"start_m": 0.0, "step_length_m": 0.7, "step_hieght_m": 0.1}]}))
        cases = [
            (["bake", "--path", "path"], "the following arguments are required: --rig"),
            (["bake", "--rig", "r", "--path", "p", "--segments", str(tmp_path / "none.json")], "is not a file"),
            (["bake", "--rig", "r", "--path", "p", "--segments", str(bad)], "unknown field 'step_hieght_m'"),
            (["bake", "--rig", "r", "--path", "p", "--library", str(bad)], "--library"),
            (["bake", "--rig", "r", "--path", "p", "--save", str(tmp_path / "out.txt")], "must end in .blend"),
            (["bake", "--rig", "r", "--path", "p", "--max-turn-deg", "5"],
             "--max-turn-deg: must be a number of degrees in [10, 90] (got 5.0)"),
            (["bake", "--rig", "r", "--path", "p", "--max-turn-deg", "nan"], "--max-turn-deg: must be"),
        ]
        for argv, message in cases:
            status, line = _batch_error(argv, capsys)
            assert status == 2 and message in line and line.startswith("walktune batch"), (argv, line)

    def test_batch_bake_names_missing_objects_and_stores_given_segments(tmp_path, capsys):
        build_scene()
        status, line = _batch_error(["bake", "--rig", "nobody", "--path", "path"], capsys)
        assert status == 1 and "--rig 'nobody': no such object" in line and "cmu_like" in line
        status, line = _batch_error(["bake", "--rig", "cmu_like", "--path", "cmu_like"], capsys)
        assert status == 1 and "--path 'cmu_like' is not a curve (it is an armature)" in line
        seg = tmp_path / "seg.json"
        seg.write_text(json.dumps({"segments": SEGMENTS[:1]}))
        out = tmp_path / "baked.blend"
        status = batch_commands.run(["bake", "--rig", "cmu_like", "--path", "path", "--segments", str(seg),
                                     "--save", str(out)])
        printed = capsys.readouterr().out
        assert status == 0 and "1 segments from" in printed and "walktune bake: 100%" in printed
        bpy.ops.wm.open_mainfile(filepath=str(out))
        assert walk_props.segments_of(bpy.data.objects["path"]) == SEGMENTS[:1]
        assert walk_props.stored_bake(bpy.data.objects["cmu_like"])["frame_count"] > 30

    @support.needs_window
    @pytest.mark.skipif(shutil.which("xvfb-run") is None, reason="xvfb-run is not installed (apt install xvfb xauth)")
    def test_path_walk_panel_and_footprints_draw_in_a_window(tmp_path):
        result_path = str(tmp_path / "ui.json")
        command = ["xvfb-run", "-a", "-s", "-screen 0 1600x1000x24", bpy.app.binary_path, "--factory-startup",
                   "--enable-event-simulate", "-p", "0", "0", "1600", "1000", "--python-exit-code", "1",
                   "--python", os.path.abspath(__file__), "--", result_path]
        run = subprocess.run(command, capture_output=True, text=True, timeout=240, cwd=support.REPO_ROOT)
        assert os.path.isfile(result_path), "the windowed Blender wrote no result:\n%s\n%s" % (run.stdout, run.stderr)
        with open(result_path) as f:
            report = json.load(f)
        assert report["ok"], report["message"]
        assert report["errors"] == []
        for step in ("tab", "unpicked", "repicked", "segments", "plan", "planned", "failed", "scaled", "baked",
                     "removed"):
            assert report["draws"].get(step, 0) >= 1, "the panel did not draw after %s: %s" % (step, report["draws"])
        assert report["segments_after_edit"] == SEGMENTS
        assert "above what the walk allows" in report["failure"]["message"]
        assert report["overlay_before_plan"]["with_lines"] == 0
        assert report["overlay"]["with_lines"] >= 1, report["overlay"]
        assert report["baked_action"] and report["bake_after_remove"] is None
        assert report["unpicked_error"]["field"] == "rig"
        assert report["draws"].get("list_rows", 0) >= 1, "the segment list drew no row"
        # At the sidebar's default width (nothing widened it) every text fits, in every state.
        assert report["widths"] and all(abs(width - label_fit.DEFAULT_SIDEBAR_PX * scale) <= 2 * scale
                                        for width, scale in report["widths"]), report["widths"]
        assert report["cut"] == [], "cut at the default width (step, where, texts, needed px, given px): %s" % (
            report["cut"],)
