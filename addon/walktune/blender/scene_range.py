"""The scene's frame range, widened to cover what walktune keyed (a bake, a preview): a walk longer
than the range would stop short on playback."""

import math


def cover(scene, first, last):
    """Widens the scene's range to hold frames `first`..`last` (floats allowed); never narrows it."""
    first, last = int(math.floor(first + 1e-9)), int(math.ceil(last - 1e-9))
    if scene.frame_start > first or scene.frame_end < last:
        scene.frame_start, scene.frame_end = min(scene.frame_start, first), max(scene.frame_end, last)
