"""Simulated clicks on the 3D Viewport's sidebar, for the screenshot tools and the windowed UI tests.

Blender 3.4 has no API to choose a sidebar tab, so it is done as a user would, with
window.event_simulate (Blender started with --enable-event-simulate, in a window: under Xvfb when
there is no display). Each function does one step; the caller runs them from a
bpy.app.timers callback so Blender's event loop handles the events (and redraws) in between.

Lives in tools/ rather than in the add-on: nothing here is for users. The tests import it with
tools/ on sys.path (tests/blender/support.py puts it there).
"""

# The category tabs run down the sidebar region's right edge, this far in from it.
TAB_STRIP_INSET_PX = 9
# First click this far below the region's top, then one every TAB_PITCH_PX: less than a tab's
# height (its name written upwards), so no tab is skipped.
TAB_TOP_PX = 8
TAB_PITCH_PX = 12


def largest_view3d(window):
    """(area, WINDOW region, UI region) of the window's largest 3D Viewport."""
    area = max((a for a in window.screen.areas if a.type == 'VIEW_3D'), key=lambda a: a.width * a.height)
    region = next(r for r in area.regions if r.type == 'WINDOW')
    ui = next(r for r in area.regions if r.type == 'UI')
    return area, region, ui


def main_view3d():
    """(window, area, WINDOW region, UI region) of the first window's largest 3D Viewport."""
    import bpy

    window = bpy.context.window_manager.windows[0]
    return (window,) + largest_view3d(window)


def close_splash(window):
    """Esc, for the splash screen --factory-startup shows, which would swallow the clicks."""
    window.event_simulate(type='ESC', value='PRESS', x=10, y=10)
    window.event_simulate(type='ESC', value='RELEASE', x=10, y=10)


def click(window, x, y):
    """Moves the pointer to (x, y) (window pixels) and clicks the left button there."""
    window.event_simulate(type='MOUSEMOVE', value='NOTHING', x=x, y=y)
    window.event_simulate(type='LEFTMOUSE', value='PRESS', x=x, y=y)
    window.event_simulate(type='LEFTMOUSE', value='RELEASE', x=x, y=y)


def tab_point(ui, index):
    """Window pixel (x, y) of the index-th click down the tab strip of sidebar region `ui`, or None
    once the clicks have run past the strip's upper half (walktune's Walk tab, added last, comes
    after the few built-in ones)."""
    y = ui.y + ui.height - TAB_TOP_PX - TAB_PITCH_PX * index
    if y < ui.y + ui.height // 2:
        return None
    return ui.x + ui.width - TAB_STRIP_INSET_PX, y


def click_tab(window, ui, index):
    """Clicks the index-th place down the tab strip (0: the top). Call with index 0, 1, 2... (one a
    timer step) until the wanted tab's panels draw; clicking the other tabs on the way is harmless.
    RuntimeError when the strip is exhausted."""
    point = tab_point(ui, index)
    if point is None:
        raise RuntimeError("the tab did not open after %d clicks down the sidebar's tab strip" % index)
    click(window, *point)
