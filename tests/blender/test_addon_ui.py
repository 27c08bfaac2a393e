"""The Walk tab draws without errors in a real Blender window, and a modal tune can be cancelled.

Run by pytest (inside blender -b) as a test that starts a second Blender WITH a window under Xvfb,
running this same file as its script (``__main__`` below). That Blender, driven by a timer state
machine so its event loop runs between steps:
1. imports a synthetic walk, opens the sidebar and switches it to the Walk tab (clicks on the tab strip,
   by event simulation, until walktune's panels are the ones drawn);
2. invokes walktune.tune modally with a huge budget, waits for progress in the panel, presses Esc
   over the viewport, and checks that the best set so far was stored as "cancelled";
3. tunes, previews and builds a library, redraws, and checks that every panel drew, in every state,
   without raising;
and, on every draw, measures each text the panels put in the sidebar against the width it gets
(label_fit: the steps and cycles lists are open), so a text Blender would cut fails the test. It then
writes what it saw as JSON for the pytest side to check.
"""

import json
import os
import shutil
import subprocess
import sys
import traceback

HERE = os.path.dirname(os.path.abspath(__file__))
REPO_ROOT = os.path.dirname(os.path.dirname(HERE))


def _run_in_window(result_path, clip_path):
    import bpy

    sys.path.insert(0, os.path.join(REPO_ROOT, "addon"))
    sys.path.insert(0, HERE)
    import support  # noqa: F401  (puts tools/ on sys.path)
    import label_fit
    import sidebar_clicks
    from walktune.blender import library_panel, panels, tune_panel, tune_ops, tuned_sets

    draws = {}
    errors = []
    running_draws = []
    # Every text drawn cut at the sidebar's width, with the step it was drawn in.
    cut = []
    widths = set()

    def recording(cls, content):
        def draw(self, context):
            try:
                for item in label_fit.check_panel(content, context, real_layout=self.layout, where=cls.__name__):
                    if [state["step"]] + list(item) not in cut:
                        cut.append([state["step"]] + list(item))
            except Exception:
                errors.append("%s: %s" % (cls.__name__, traceback.format_exc()))
                raise
            widths.add((context.region.width, context.preferences.system.ui_scale))
            draws[cls.__name__] = draws.get(cls.__name__, 0) + 1
            if cls is tune_panel.WALKTUNE_PT_tune and tune_ops.RUNNING:
                running_draws.append(dict(tune_ops.RUNNING.get("progress") or {}))
        cls.draw = draw

    for cls, content in ((panels.WALKTUNE_PT_mocap, panels.draw_mocap),
                         (tune_panel.WALKTUNE_PT_tune, tune_panel.draw_tune),
                         (library_panel.WALKTUNE_PT_library, library_panel.draw_library)):
        recording(cls, content)
    import walktune

    walktune.register()
    report = {"errors": errors, "steps": [], "cut": cut}

    def finish(ok, message=""):
        report["ok"] = ok
        report["message"] = message
        report["draws"] = draws
        report["running_draws"] = len(running_draws)
        report["widths"] = sorted(widths)
        with open(result_path, "w") as f:
            json.dump(report, f, indent=1)
        bpy.ops.wm.quit_blender()

    def redraw():
        # Asks for a sidebar redraw, which the event loop does before the next timer step.
        # (wm.redraw_timer right after a simulated tab click crashes Blender 3.4.)
        sidebar_clicks.main_view3d()[3].tag_redraw()

    state = {"step": "import", "tabs": 0, "wait": 0}

    def step():
        try:
            return advance()
        except Exception:
            finish(False, traceback.format_exc())
            return None

    def advance():
        window, area, region, ui = sidebar_clicks.main_view3d()
        s = state["step"]
        report["steps"].append(s)
        if s == "import":
            for obj in list(bpy.data.objects):
                bpy.data.objects.remove(obj)
            with bpy.context.temp_override(window=window, area=area, region=region):
                assert bpy.ops.walktune.import_bvh(filepath=clip_path) == {'FINISHED'}
            area.spaces.active.show_region_ui = True
            settings = bpy.context.scene.walktune_mocap_panel
            settings.show_steps = settings.show_cycles = True
            sidebar_clicks.close_splash(window)
            state["step"] = "tab"
            return 0.2
        if s == "tab":
            if draws.get("WALKTUNE_PT_mocap"):
                state["step"] = "modal"
                return 0.1
            draws.clear()
            redraw()
            # Until the Walk tab (the last one) is hit.
            sidebar_clicks.click_tab(window, ui, state["tabs"])
            state["tabs"] += 1
            return 0.1
        if s == "modal":
            with bpy.context.temp_override(window=window, area=area, region=region):
                result = bpy.ops.walktune.tune('INVOKE_DEFAULT', budget=10_000_000, threads=2)
            assert result == {'RUNNING_MODAL'}, result
            state["step"] = "progress"
            return 0.3
        if s == "progress":
            redraw()
            progress = (tune_ops.RUNNING.get("progress") or {}) if tune_ops.RUNNING else {}
            if progress.get("evaluations", 0) > 0 and running_draws:
                # Esc over the viewport, as a user would stop it.
                x, y = region.x + region.width // 2, region.y + region.height // 2
                window.event_simulate(type='MOUSEMOVE', value='NOTHING', x=x, y=y)
                window.event_simulate(type='ESC', value='PRESS', x=x, y=y)
                window.event_simulate(type='ESC', value='RELEASE', x=x, y=y)
                report["evaluations_at_cancel"] = progress["evaluations"]
                state["step"] = "cancelled"
            state["wait"] += 1
            if state["wait"] > 200:
                raise AssertionError("no progress from the modal tune in 60 s")
            return 0.3
        if s == "cancelled":
            if tune_ops.RUNNING:
                state["wait"] += 1
                if state["wait"] > 400:
                    raise AssertionError("the cancelled tune did not finish")
                return 0.2
            obj = bpy.context.view_layer.objects.active
            entry = tuned_sets.find(obj, -1)
            assert entry is not None, "the cancelled tune stored no set"
            report["cancelled_stop"] = entry["stop"]
            report["cancelled_evaluations"] = entry["params"]["fit"]["evaluations"]
            with bpy.context.temp_override(window=window, area=area, region=region):
                assert bpy.ops.walktune.tune(cycle=0, budget=300, threads=2) == {'FINISHED'}
                assert bpy.ops.walktune.preview(cycles=2) == {'FINISHED'}
                assert bpy.ops.walktune.build_library() == {'FINISHED'}
            draws.clear()
            redraw()
            state["step"] = "final"
            return 0.5
        if s == "final":
            finish(True)
            return None
        raise AssertionError("unknown step %r" % s)

    bpy.app.timers.register(step, first_interval=0.5)


if __name__ == "__main__":
    argv = sys.argv[sys.argv.index("--") + 1:]
    _run_in_window(argv[0], argv[1])

else:
    import pytest

    import label_fit
    import support

    @support.needs_window
    @pytest.mark.skipif(shutil.which("xvfb-run") is None, reason="xvfb-run is not installed (apt install xvfb xauth)")
    def test_walk_tab_draws_and_a_modal_tune_cancels(tmp_path):
        import bpy

        from test_addon_operators import write_walks

        clip = write_walks(tmp_path, ((0.6, 0.1),), cycles=4)[0]
        result_path = str(tmp_path / "ui.json")
        command = ["xvfb-run", "-a", "-s", "-screen 0 1600x1000x24", bpy.app.binary_path, "--factory-startup",
                   "--enable-event-simulate", "-p", "0", "0", "1600", "1000", "--python-exit-code", "1",
                   "--python", os.path.abspath(__file__), "--", result_path, clip]
        run = subprocess.run(command, capture_output=True, text=True, timeout=240, cwd=support.REPO_ROOT)
        assert os.path.isfile(result_path), "the windowed Blender wrote no result:\n%s\n%s" % (run.stdout, run.stderr)
        with open(result_path) as f:
            report = json.load(f)
        assert report["ok"], report["message"]
        assert report["errors"] == []
        assert "Error in" not in run.stderr or "WALKTUNE" not in run.stderr, run.stderr
        for panel in ("WALKTUNE_PT_mocap", "WALKTUNE_PT_tune", "WALKTUNE_PT_library"):
            assert report["draws"].get(panel, 0) >= 1, "%s never drew: %s" % (panel, report["draws"])
        assert report["running_draws"] >= 1, "the Tune panel never drew a running tune's progress"
        assert report["cancelled_stop"] == "cancelled"
        # At the sidebar's default width (nothing widened it) every text fits, in every state.
        assert report["widths"] and all(abs(width - label_fit.DEFAULT_SIDEBAR_PX * scale) <= 2 * scale
                                        for width, scale in report["widths"]), report["widths"]
        assert report["cut"] == [], "cut at the default width (step, panel, texts, needed px, given px): %s" % (
            report["cut"],)
        assert 0 < report["cancelled_evaluations"] < 10_000_000
