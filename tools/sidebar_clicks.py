"""Simulated clicks on the 3D Viewport's sidebar, for the screenshot tools and the windowed UI tests.

Blender 3.4 has no API to choose a sidebar tab or to set the sidebar's width, so both are done as a
user would, with window.event_simulate (Blender started with --enable-event-simulate, in a window:
under Xvfb when there is no display). Each function does one step; the caller runs them from a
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
# The sidebar's resize handle is this far inside the region's left edge (the panels overlap the
# viewport with a margin); a press 2 px inside misses it.
SIDEBAR_HANDLE_PX = 8
# A drag that left the sidebar narrower than asked by more than this was not taken.
WIDTH_SLACK_PX = 10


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


class SidebarWidening:
    """Drags the sidebar's left edge `widen_px` to the left, over several timer steps: the pointer
    rests on the handle first so Blender sees the handle under it when the button goes down; the
    drag ends at one place whatever the edge's, so a retry after a late first drag cannot widen it
    twice; a drag that was not taken (often the first one after a file was opened) is retried."""

    def __init__(self, widen_px, tries=5):
        self.widen_px = widen_px
        self.tries = tries
        self.tried = 0
        self.phase = "hover"
        self.target = None  # (x where the drag ends, width the sidebar should then have)

    def _handle(self, ui):
        return ui.x + SIDEBAR_HANDLE_PX, ui.y + ui.height // 2

    def step(self, window, ui):
        """Does the next part of the drag; returns the seconds to wait before calling again, or None
        once the sidebar is as wide as asked. RuntimeError after `tries` drags that were not taken."""
        if self.target is None:
            self.target = (ui.x + SIDEBAR_HANDLE_PX - self.widen_px, ui.width + self.widen_px)
        x0, y = self._handle(ui)
        if self.phase == "hover":
            window.event_simulate(type='MOUSEMOVE', value='NOTHING', x=x0, y=y)
            self.phase = "press"
            return 0.3
        if self.phase == "press":
            window.event_simulate(type='LEFTMOUSE', value='PRESS', x=x0, y=y)
            self.phase = "drag"
            return 0.3
        if self.phase == "drag":
            x1 = self.target[0]
            for k in range(1, 11):
                window.event_simulate(type='MOUSEMOVE', value='NOTHING', x=x0 + (x1 - x0) * k // 10, y=y)
            window.event_simulate(type='LEFTMOUSE', value='RELEASE', x=x1, y=y)
            self.phase = "check"
            return 0.5
        if ui.width >= self.target[1] - WIDTH_SLACK_PX:
            return None
        self.tried += 1
        if self.tried >= self.tries:
            raise RuntimeError("dragging the sidebar's edge did not widen it (%d px wide, %d asked, after %d drags)"
                               % (ui.width, self.target[1], self.tried))
        self.phase = "hover"
        return 0.3
