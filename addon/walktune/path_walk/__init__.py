"""The walk along a path (docs/walk.md), without Blender.

    from walktune import path_walk
    segments = path_walk.segments_from_json(doc, "SEG.json")
    result = path_walk.walk(clip, points, segments)          # default library
    result["clip"]            # the walk, a Clip on the same skeleton
    result["footsteps"]       # footprints with their contact frames and planted frame ranges

``points`` is an (N, 3) polyline in metres, Z up, in the clip's space (for a Blender rig, its armature
space). The path's own height is the ground; a segment's ``rise_m`` raises the ground over its span.
``walk(..., ground=doc)`` walks on a ground from the scene instead (``ground_json``: a triangle mesh or
a height field): footprints are cast onto it and swings clear it by the margin.
"""

from .errors import PathWalkError
from .ground import ground_height, reach
from .ground_json import ground_from_json, ground_surface
from .ground_segments import segments_from_ground
from .segments import ground_of_path_json, path_from_json, segments_from_json, segments_to_json
from .synthesis import (MAX_HOLD_FRAMES, MAX_TURN_RANGE_DEG, WALK_ENDS, hold_problem, plan, resolve_library,
                        smoothing_problem, walk)

__all__ = [
    "MAX_HOLD_FRAMES",
    "MAX_TURN_RANGE_DEG",
    "PathWalkError",
    "ground_from_json",
    "ground_height",
    "hold_problem",
    "ground_of_path_json",
    "ground_surface",
    "path_from_json",
    "plan",
    "reach",
    "resolve_library",
    "segments_from_ground",
    "segments_from_json",
    "segments_to_json",
    "smoothing_problem",
    "walk",
    "WALK_ENDS",
]
