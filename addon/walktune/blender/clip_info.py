"""What walktune remembers about an imported clip, stored on the armature object.

One JSON string in the custom property ``obj["walktune_clip"]``: custom properties are saved in the
.blend file and survive undo, so the panel can show the gait analysis after the file is reopened
without the BVH at hand. JSON (not nested ID properties) keeps lists of steps compact and lets the
batch entry point print exactly what is stored.
"""

import json
import math

PROPERTY = "walktune_clip"
FORMAT = "walktune.clip_info"
VERSION = 1


def store(obj, info):
    """Writes `info` (a JSON-serialisable dict) on `obj`, tagged with format and version."""
    payload = dict(info)
    payload["format"] = FORMAT
    payload["version"] = VERSION
    obj[PROPERTY] = json.dumps(payload, separators=(",", ":"))


def load(obj):
    """The stored info of `obj`, or None when it has none or it is not walktune's (never raises)."""
    if obj is None:
        return None
    text = obj.get(PROPERTY)
    if not isinstance(text, str):
        return None
    try:
        info = json.loads(text)
    except ValueError:
        return None
    if not isinstance(info, dict) or info.get("format") != FORMAT:
        return None
    return info


def standing_offsets(info, bone_names):
    """The stored standing pose of the bones `bone_names`: a list of (w, x, y, z) per bone, world
    rotations from each bone's rest frame to its frame in the clip's standing pose (armature space;
    see `_native.standing_offsets`). None when the info has none or lacks one of these bones (a rig
    made otherwise then gets its standing pose from its rest). Raises ValueError naming the bone
    when a stored value is not a unit quaternion."""
    table = (info or {}).get("standing")
    if not isinstance(table, dict) or any(name not in table for name in bone_names):
        return None
    out = []
    for name in bone_names:
        q = table[name]
        if (not isinstance(q, list) or len(q) != 4
                or not all(isinstance(v, (int, float)) and math.isfinite(v) for v in q)
                or abs(math.sqrt(sum(v * v for v in q)) - 1.0) > 1e-6):
            raise ValueError("the stored standing pose of bone '%s' is not a unit quaternion (w, x, y, z): %r"
                             % (name, q))
        out.append([float(v) for v in q])
    return out


def scene_frame(info, clip_frame):
    """Scene frame on which clip frame `clip_frame` was keyed."""
    return info.get("frame_start", 1) + clip_frame * info.get("time_scale", 1.0)


_UNIT_RULES = {"leg": "from the leg bones", "pelvis": "from the pelvis height", "span": "from the bone paths"}


def units_summary(info):
    """How the clip was read, e.g. "0.01 m per unit (from the leg bones), up Z (detected)"; clips
    imported before the detection was stored say "(detected)" or nothing, as they did."""
    rule = info.get("unit_rule")
    if info.get("unit_detected"):
        how = " (%s)" % _UNIT_RULES.get(rule, "detected")
    else:
        how = ""
    text = "%.6g m per unit%s" % (info.get("unit_scale", 0.0), how)
    if info.get("axis_up"):
        text += ", up %s%s" % (info["axis_up"], " (detected)" if info.get("axis_up_detected") else "")
    return text


def step_summary(info):
    """(count, mean step length m, mean step height m) of the stored analysis; zeros when none."""
    gait = info.get("gait") or {}
    steps = gait.get("steps") or []
    if not steps:
        return 0, 0.0, 0.0
    lengths = [s["step_length_m"] for s in steps]
    heights = [s["step_height_m"] for s in steps]
    return len(steps), sum(lengths) / len(lengths), sum(heights) / len(heights)
