"""Takes docs/sidebar.png: the 3D Viewport with walktune's Walk tab open after a short tune.

Needs a window, so run it under Xvfb from the repository root:

    xvfb-run -a -s "-screen 0 1600x1200x24" blender --factory-startup --enable-event-simulate \
        -p 0 0 1600 1200 --python tools/screenshot_sidebar.py -- [--clip CLIP.bvh] [-o docs/sidebar.png]

The clip defaults to ../shared/mocap/cmu_07_01_walk.bvh, or, when that folder is absent, a walk the
procedure synthesises on tests/data/bvh/skeletons/cmu_like.bvh. The script imports it, tunes every
gait cycle briefly, previews the middle cycle's set, builds the scene's library, opens the sidebar at
its default width (as an artist first sees it) and switches it to the Walk tab (by simulated clicks,
tools/sidebar_clicks.py: Blender 3.4 has no API to choose a sidebar tab) and saves the area
screenshot. Exit code 0 on
success, 1 on failure.
"""

import argparse
import os
import sys
import tempfile
import traceback

import bpy

REPO_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sidebar_clicks  # noqa: E402  (tools/, on the path above)
SHARED_CLIP = os.path.join(REPO_ROOT, "..", "shared", "mocap", "cmu_07_01_walk.bvh")
SKELETON = os.path.join(REPO_ROOT, "tests", "data", "bvh", "skeletons", "cmu_like.bvh")


def _arguments():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="screenshot_sidebar.py")
    parser.add_argument("--clip", help="BVH walk to import (default: %s)" % os.path.relpath(SHARED_CLIP, REPO_ROOT))
    parser.add_argument("-o", "--output", default=os.path.join(REPO_ROOT, "docs", "sidebar.png"),
                        help="PNG to write (default docs/sidebar.png)")
    parser.add_argument("--budget", type=int, default=1500, help="evaluations per tuned cycle (default 1500)")
    return parser.parse_args(argv)


def _fallback_clip():
    from walktune.cli.common import load_clip
    from walktune.native import _native

    clip = load_clip(SKELETON)
    walk = _native.synthesize(clip, _native.default_params(), 5, 33, 30.0)
    path = os.path.join(tempfile.mkdtemp(prefix="walktune_shot_"), "synthetic_walk.bvh")
    _native.write_bvh(walk.raw, path)
    return path


def main():
    args = _arguments()
    sys.path.insert(0, os.path.join(REPO_ROOT, "addon"))
    import walktune
    from walktune.blender import panels

    # Whether the MoCap panel drew tells whether the Walk tab is open; wrapped before registration.
    drawn = []
    original_draw = panels.WALKTUNE_PT_mocap.draw

    def draw(self, context):
        drawn.append(True)
        original_draw(self, context)

    panels.WALKTUNE_PT_mocap.draw = draw
    walktune.register()
    clip = args.clip or (SHARED_CLIP if os.path.isfile(SHARED_CLIP) else _fallback_clip())
    state = {"step": "setup", "tabs": 0}

    def walk_tab_drawn(ui):
        # Whether the MoCap panel drew since the last call; the region is redrawn by the event loop
        # before the next timer step (wm.redraw_timer here crashes Blender 3.4 after a tab click).
        seen = bool(drawn)
        drawn.clear()
        ui.tag_redraw()
        return seen

    def step():
        try:
            return advance()
        except Exception:
            traceback.print_exc()
            print("screenshot_sidebar: failed", file=sys.stderr, flush=True)
            os._exit(1)

    def advance():
        window, area, region, ui = sidebar_clicks.main_view3d()
        if state["step"] == "setup":
            for obj in list(bpy.data.objects):
                bpy.data.objects.remove(obj)
            with bpy.context.temp_override(window=window, area=area, region=region):
                assert bpy.ops.walktune.import_bvh(filepath=os.path.abspath(clip)) == {'FINISHED'}
                assert bpy.ops.walktune.tune(all_cycles=True, budget=args.budget) == {'FINISHED'}
                assert bpy.ops.walktune.tune(cycle=-1, budget=args.budget * 4) == {'FINISHED'}
                assert bpy.ops.walktune.build_library() == {'FINISHED'}
                assert bpy.ops.walktune.preview(cycles=3) == {'FINISHED'}
            space = area.spaces.active
            space.show_region_ui = True
            # Room for the Tune and Library panels: the step table is in the MoCap panel's box above.
            scene = bpy.context.scene
            scene.walktune_mocap_panel.show_steps = False
            scene.frame_set((scene.frame_start + scene.frame_end) // 2)
            sidebar_clicks.close_splash(window)
            state["step"] = "view"
            return 0.3
        if state["step"] == "view":
            with bpy.context.temp_override(window=window, area=area, region=region):
                bpy.ops.view3d.view_selected()
            state["step"] = "tab"
            return 0.3
        if state["step"] == "tab":
            if walk_tab_drawn(ui):
                state["step"] = "shoot"
                return 0.5
            sidebar_clicks.click_tab(window, ui, state["tabs"])
            state["tabs"] += 1
            return 0.1
        if state["step"] == "shoot":
            # Park the pointer in the viewport so no tab or button shows a hover highlight.
            window.event_simulate(type='MOUSEMOVE', value='NOTHING', x=area.x + 40, y=area.y + 40)
            state["step"] = "save"
            return 0.5
        if state["step"] == "save":
            with bpy.context.temp_override(window=window, area=area, region=region):
                out = os.path.abspath(args.output)
                tmp = out + ".tmp.png"
                bpy.ops.screen.screenshot_area(filepath=tmp)
            os.replace(tmp, out)
            print("screenshot_sidebar: wrote %s" % out, flush=True)
            bpy.ops.wm.quit_blender()
            return None
        raise RuntimeError("unknown step %r" % state["step"])

    bpy.app.timers.register(step, first_interval=0.5)


main()
