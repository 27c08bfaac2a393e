"""Takes docs/path_walk_panel.png: the stepping-stone sample scene planned, its footprints drawn in the
3D Viewport, and the sidebar's Walk tab open on the Path Walk panel.

Needs a window, so run it under Xvfb from the repository root:

    xvfb-run -a -s "-screen 0 1600x1000x24" blender --factory-startup --enable-event-simulate \
        -p 0 0 1600 1000 --python tools/screenshot_path_walk.py -- [-o docs/path_walk_panel.png]

The script generates the scene with sample_scenes/generate.py (a background Blender, into a temporary
folder), opens it, plans the footprints (walktune.walk_plan), frames the path from above at an angle,
opens the sidebar on the Walk tab (by clicking its tab: Blender 3.4 has no API to choose a sidebar
tab) with the other walktune panels collapsed, and saves the area screenshot. Exit code 0 on
success, 1 on failure.
"""

import argparse
import math
import os
import shutil
import subprocess
import sys
import tempfile
import traceback

import bpy
from mathutils import Euler, Vector

REPO_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sidebar_clicks  # noqa: E402  (tools/, on the path above)
GENERATE = os.path.join(REPO_ROOT, "sample_scenes", "generate.py")
SCENE = "stepping_stones"
# Where the view looks from, relative to the middle of the path: from the right of the walk and
# above, so the path runs left to right across the viewport with the stones in front.
VIEW_PITCH_DEG = 56.0
VIEW_YAW_DEG = 84.0
# Room left beyond each end of the path, so the walker at the start is not cut.
FRAME_MARGIN_M = 0.3
FRAME_MARGIN_PX = 30
VIEW_LENS_MM = 35.0


_scratch = []


def _clean():
    for folder in _scratch:
        shutil.rmtree(folder, ignore_errors=True)


def _fail(message):
    _clean()
    print("screenshot_path_walk: %s" % message, file=sys.stderr, flush=True)
    os._exit(1)


def _arguments():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="screenshot_path_walk.py")
    parser.add_argument("-o", "--output", default=os.path.join(REPO_ROOT, "docs", "path_walk_panel.png"),
                        help="PNG to write (default docs/path_walk_panel.png)")
    return parser.parse_args(argv)


def _generate_scene(outdir):
    command = [bpy.app.binary_path, "-b", "--factory-startup", "--python-exit-code", "1",
               "--python", GENERATE, "--", outdir, SCENE]
    run = subprocess.run(command, capture_output=True, text=True, timeout=300)
    blend = os.path.join(outdir, SCENE + ".blend")
    if run.returncode != 0 or not os.path.isfile(blend):
        raise RuntimeError("generating the %s scene failed (exit code %d):\n%s\n%s"
                           % (SCENE, run.returncode, run.stdout[-2000:], run.stderr[-2000:]))
    return blend


def _key_points(path, rig):
    """World points the picture must hold: the path's ends, FRAME_MARGIN_M beyond, and the walker's meshes."""
    points = [path.matrix_world @ Vector(p.co[:3]) for spline in path.data.splines for p in spline.points]
    along = (points[-1] - points[0]).normalized()
    keys = [points[0] - along * FRAME_MARGIN_M, points[-1] + along * FRAME_MARGIN_M]
    for child in rig.children:
        keys += [child.matrix_world @ Vector(corner) for corner in child.bound_box]
    return keys


def _frame_path(space, region, left, right, path, rig):
    """Looks at the path from VIEW_YAW_DEG around and VIEW_PITCH_DEG down, from as close as keeps the
    key points inside the columns [left, right] of the region (what the toolbar and the sidebar,
    which overlap the viewport, leave uncovered), centred there."""
    from bpy_extras import view3d_utils

    keys = _key_points(path, rig)
    r3d = space.region_3d
    r3d.view_perspective = 'PERSP'
    # A view rotation of Euler (90 - pitch, 0, yaw) looks down by `pitch` along heading yaw + 90 degrees.
    r3d.view_rotation = Euler((math.radians(90.0 - VIEW_PITCH_DEG), 0.0, math.radians(VIEW_YAW_DEG))).to_quaternion()
    space.lens = VIEW_LENS_MM
    target = (0.5 * (left + right), 0.5 * region.height)
    for tenth in range(20, 400):
        r3d.view_location = sum(keys, Vector()) / len(keys)
        r3d.view_distance = tenth / 10.0
        for _ in range(4):
            r3d.update()
            projected = [view3d_utils.location_3d_to_region_2d(region, r3d, p) for p in keys]
            if any(p is None for p in projected):
                break
            xs, ys = [p[0] for p in projected], [p[1] for p in projected]
            centre = (0.5 * (min(xs) + max(xs)), 0.5 * (min(ys) + max(ys)))
            # Move the view by what lies between the key points' centre and the target, at its depth.
            at = view3d_utils.region_2d_to_location_3d(region, r3d, centre, r3d.view_location)
            to = view3d_utils.region_2d_to_location_3d(region, r3d, target, r3d.view_location)
            r3d.view_location = r3d.view_location + (at - to)
        r3d.update()
        projected = [view3d_utils.location_3d_to_region_2d(region, r3d, p) for p in keys]
        # Three margins at the top: the view's name and the object's are written there.
        bottom, top = FRAME_MARGIN_PX, region.height - 3 * FRAME_MARGIN_PX
        if all(p is not None and left <= p[0] <= right and bottom <= p[1] <= top for p in projected):
            return
    raise RuntimeError("the path does not fit the viewport beside the sidebar")


def main():
    args = _arguments()
    out = os.path.abspath(args.output)
    if not os.path.isdir(os.path.dirname(out)):
        _fail("no folder %s for the output" % os.path.dirname(out))
    sys.path.insert(0, os.path.join(REPO_ROOT, "addon"))
    import walktune
    from walktune.blender import footprint_draw, library_panel, panels, tune_panel, walk_panel

    # Collapsed at first sight, so the Path Walk panel has the tab's height to itself; and whether the
    # Path Walk panel drew tells whether the Walk tab is open. Both set before registration.
    for panel in (panels.WALKTUNE_PT_mocap, tune_panel.WALKTUNE_PT_tune, library_panel.WALKTUNE_PT_library):
        panel.bl_options = set(getattr(panel, "bl_options", set())) | {'DEFAULT_CLOSED'}
    drawn = []
    original_draw = walk_panel.WALKTUNE_PT_path_walk.draw

    def draw(self, context):
        drawn.append(True)
        original_draw(self, context)

    walk_panel.WALKTUNE_PT_path_walk.draw = draw
    walktune.register()

    try:
        _scratch.append(tempfile.mkdtemp(prefix="walktune_path_walk_shot_"))
        blend = _generate_scene(_scratch[0])
        # Keep this window's layout (load_ui=False): the file was saved by a background Blender.
        bpy.ops.wm.open_mainfile(filepath=blend, load_ui=False)
    except Exception:
        traceback.print_exc()
        _fail("failed")
    state = {"step": "setup", "tabs": 0}

    def walk_tab_drawn(ui):
        # Whether the Path Walk panel drew since the last call; the region is redrawn by the event
        # loop before the next timer step.
        seen = bool(drawn)
        drawn.clear()
        ui.tag_redraw()
        return seen

    def step():
        try:
            return advance()
        except Exception:
            traceback.print_exc()
            _fail("failed")

    def advance():
        window, area, region, ui = sidebar_clicks.main_view3d()
        if state["step"] == "setup":
            scene = bpy.context.scene
            settings = scene.walktune_path_walk
            if settings.rig is None or settings.path is None:
                raise RuntimeError("the %s scene has no rig or path set in the Path Walk panel" % SCENE)
            with bpy.context.temp_override(window=window, area=area, region=region):
                result = bpy.ops.walktune.walk_plan()
            if result != {'FINISHED'}:
                raise RuntimeError("walktune.walk_plan returned %s" % result)
            if not footprint_draw._lines_for(scene):
                raise RuntimeError("the plan left no footprints for the viewport to draw")
            # Drawn over the ground it lies on, the path is one line rather than dashes.
            settings.path.show_in_front = True
            # The stones' segment in the editor below the list (the first one's start is fixed at 0).
            settings.path.walktune_segment_index = 1
            bpy.ops.object.select_all(action='DESELECT')
            space = area.spaces.active
            space.show_region_ui = True
            space.shading.type = 'SOLID'
            space.shading.color_type = 'MATERIAL'
            space.overlay.show_floor = False
            space.overlay.show_axis_x = space.overlay.show_axis_y = False
            space.overlay.show_cursor = False
            sidebar_clicks.close_splash(window)
            state["step"] = "full"
            return 0.3
        if state["step"] == "full":
            # The viewport takes the whole window; the sidebar keeps its default width, as an artist
            # first sees it.
            with bpy.context.temp_override(window=window, area=area, region=region):
                bpy.ops.screen.screen_full_area()
            state["step"] = "frame"
            return 0.3
        if state["step"] == "frame":
            settings = bpy.context.scene.walktune_path_walk
            tools = next(r for r in area.regions if r.type == 'TOOLS')
            _frame_path(area.spaces.active, region, tools.width + FRAME_MARGIN_PX,
                        region.width - ui.width - FRAME_MARGIN_PX, settings.path, settings.rig)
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
            tmp = out + ".tmp.png"
            with bpy.context.temp_override(window=window, area=area, region=region):
                bpy.ops.screen.screenshot_area(filepath=tmp)
            os.replace(tmp, out)
            print("screenshot_path_walk: wrote %s (%d KB)" % (out, os.path.getsize(out) // 1024), flush=True)
            _clean()
            bpy.ops.wm.quit_blender()
            return None
        raise RuntimeError("unknown step %r" % state["step"])

    # Persistent: the timer is registered after the file is opened, but stays on if anything reloads it.
    bpy.app.timers.register(step, first_interval=0.5, persistent=True)


main()
