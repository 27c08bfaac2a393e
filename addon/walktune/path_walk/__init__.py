"""The walk along a path (docs/walk.md), without Blender.

    from walktune import path_walk
    segments = path_walk.segments_from_json(doc, "SEG.json")
    result = path_walk.walk(clip, points, segments)          # default library
    result["clip"]            # the walk, a Clip on the same skeleton
    result["footsteps"]       # footprints with their contact frames and planted frame ranges

``points`` is an (N, 3) polyline in metres, Z up, in the clip's space (for a Blender rig, its armature
space). The path's own height is the ground; a segment's ``rise_m`` raises the ground over its span.
"""

from .errors import PathWalkError
from .ground import ground_height
from .segments import path_from_json, segments_from_json, segments_to_json
from .synthesis import MAX_HOLD_FRAMES, MAX_TURN_RANGE_DEG, WALK_ENDS, hold_problem, plan, resolve_library, walk

__all__ = [
    "MAX_HOLD_FRAMES",
    "MAX_TURN_RANGE_DEG",
    "PathWalkError",
    "ground_height",
    "hold_problem",
    "path_from_json",
    "plan",
    "resolve_library",
    "segments_from_json",
    "segments_to_json",
    "walk",
    "WALK_ENDS",
]
