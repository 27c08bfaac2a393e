"""``walktune inspect CLIP.bvh``: what is in a clip, and what the gait analysis finds in it.

Prints the skeleton (joints), the timing (frames, fps), the units (scale, the rule that chose it and
the lengths it measured), the axes (up detected or given), the subject's height in the standing pose,
the joint-role mapping, the steps and gait cycles, and the walking direction and speed; with --json
the same as one JSON object.
"""

from .common import CliError, add_clip_options, format_table, load_clip, print_json

LIMB_ROLES = ("hip", "knee", "ankle", "toe", "clavicle", "shoulder", "elbow", "wrist")


def register(subparsers):
    parser = subparsers.add_parser(
        "inspect",
        prog="walktune inspect",
        help="show a BVH clip's skeleton, units, role mapping, steps and gait cycles",
        description="Show a BVH clip's skeleton, units, subject height, joint roles, steps, gait cycles, "
                    "walking direction and speed.",
    )
    parser.add_argument("clip", metavar="CLIP.bvh", help="BVH file to inspect")
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of tables")
    parser.add_argument("--preset", default="auto",
                        help="joint-name preset for the role mapping (default: auto-detect)")
    add_clip_options(parser)
    parser.set_defaults(func=run)
    return parser


def standing_height_m(clip, preset="auto"):
    """The figure's height in its standing pose (metres): top to bottom of every joint and end site.

    The file's rest pose may be folded, lying or any studio's T- or A-pose, so its height says nothing
    of the figure; the standing pose is computed from the clip's frames (docs/foundation.md).
    """
    import numpy as np

    from ..native import _native

    if clip.joint_count == 0:
        return 0.0
    joints, end_sites = _native.standing_positions(clip, preset)
    z = np.concatenate([joints, end_sites])[:, 2]
    return float(z.max() - z.min())


def _role_names(roles, names):
    """The role dictionary with joint names instead of indices (None where unmapped)."""

    def name(i):
        return names[i] if 0 <= i < len(names) else None

    out = {
        "preset": roles["preset"],
        "complete": bool(roles["complete"]),
        "missing": list(roles["missing"]),
        "pelvis": name(roles["pelvis"]),
        "spine": [name(i) for i in roles["spine"]],
        "neck": [name(i) for i in roles["neck"]],
        "head": name(roles["head"]),
    }
    for side in ("left", "right"):
        out[side] = {role: name(roles[side][role]) for role in LIMB_ROLES}
    return out


def _unit_report(clip):
    """Which rule chose the unit and the lengths it measured, in file units and in metres."""
    e = clip.unit_evidence
    scale = clip.unit_scale
    out = {"rule": e["rule"]}
    for key in ("leg_length", "pelvis_height", "span"):
        units = e[key + "_units"]
        out[key + "_units"] = units if units > 0 else None
        out[key + "_m"] = units * scale if units > 0 else None
    return out


def inspect_clip(clip, preset="auto"):
    """The report of one clip as a dict (what --json prints)."""
    from ..native import _native

    names = list(clip.joint_names)
    roles = _native.map_roles(names, list(clip.parents), preset)
    report = {
        "source": clip.source,
        "joints": {"count": len(names), "names": names},
        "frames": clip.frame_count,
        "fps": clip.fps,
        "duration_s": clip.frame_count / clip.fps if clip.fps > 0 else 0.0,
        "unit_scale": clip.unit_scale,
        "unit_detected": bool(clip.unit_detected),
        "units": _unit_report(clip),
        "axis_up": clip.axis_up,
        "axis_forward": clip.axis_forward,
        "up": {key: clip.up_evidence[key] for key in ("rule", "agreement")},
        "warnings": list(clip.warnings),
        "height_m": standing_height_m(clip, preset),
        "roles": _role_names(roles, names),
        "gait_error": None,
        "first_frame": None,
        "steps": [],
        "cycles": [],
        "contacts": 0,
        "direction": None,
        "speed_mps": None,
        "leg_length_m": None,
    }
    try:
        gait = _native.analyze_gait(clip, preset)
    except _native.Error as exc:
        # A clip without a mapped pair of legs is still worth inspecting; say why there is no gait.
        report["gait_error"] = exc.message
        return report
    report["first_frame"] = gait["first_frame"]
    report["steps"] = [
        {key: s[key] for key in ("foot", "contact_frame", "step_length_m", "step_height_m", "rise_m")}
        for s in gait["steps"]
    ]
    report["cycles"] = [{key: c[key] for key in ("foot", "start_frame", "end_frame")} for c in gait["cycles"]]
    report["contacts"] = len(gait["contacts"])
    report["direction"] = list(gait["direction"])
    report["speed_mps"] = gait["speed_mps"]
    report["leg_length_m"] = gait["leg_length_m"]
    return report


def _mean(values):
    return sum(values) / len(values) if values else float("nan")


def format_report(r):
    """Readable text of a report: a summary block, then the roles, steps and cycles tables."""
    lines = []
    units = r["units"]
    rules = {"leg": "from the leg bones", "pelvis": "from the pelvis height over the motion",
             "span": "from the longest bone path", "given": "given"}
    unit = "%.6g m per file unit (%s)" % (r["unit_scale"], rules.get(units["rule"], units["rule"]))
    evidence = ["%s %.4g (%.3f m)" % (label, units[key + "_units"], units[key + "_m"])
                for label, key in (("leg", "leg_length"), ("pelvis height", "pelvis_height"),
                                   ("bone path", "span"))
                if units[key + "_units"] is not None]
    up_rules = {"motion": "detected from the motion, agreement %.2f" % r["up"]["agreement"], "given": "given",
                "default": "not detected, default"}
    summary = [
        ("clip", r["source"]),
        ("joints", "%d" % r["joints"]["count"]),
        ("frames", "%d at %.6g fps (%.2f s)" % (r["frames"], r["fps"], r["duration_s"])),
        ("unit scale", unit),
    ]
    if evidence:
        summary.append(("unit evidence", "file units: " + ", ".join(evidence)))
    summary += [
        ("axes", "up %s (%s), forward %s" % (r["axis_up"], up_rules.get(r["up"]["rule"], r["up"]["rule"]),
                                             r["axis_forward"])),
        ("height", "%.3f m (standing pose)" % r["height_m"]),
    ]
    if r["gait_error"] is None:
        d = r["direction"]
        summary += [
            ("leg length", "%.3f m" % r["leg_length_m"]),
            ("first frame", "%d" % r["first_frame"]),
            ("direction", "(%.3f, %.3f, %.3f)" % tuple(d)),
            ("speed", "%.3f m/s" % r["speed_mps"]),
            ("contacts", "%d" % r["contacts"]),
        ]
    width = max(len(k) for k, _ in summary)
    lines += ["%-*s  %s" % (width, k, v) for k, v in summary]
    lines += ["warning: " + w for w in r["warnings"]]

    lines += ["", "joint names: " + ", ".join(r["joints"]["names"])]

    roles = r["roles"]
    lines += ["", "roles (preset %s, %s)" % (roles["preset"] or "none",
                                             "complete" if roles["complete"] else "incomplete")]
    rows = [("pelvis", roles["pelvis"] or "-"), ("spine", ", ".join(n or "-" for n in roles["spine"]) or "-"),
            ("neck", ", ".join(n or "-" for n in roles["neck"]) or "-"), ("head", roles["head"] or "-")]
    lines.append(format_table(("role", "joint"), rows, align="<<"))
    side_rows = [(role, roles["left"][role] or "-", roles["right"][role] or "-") for role in LIMB_ROLES]
    lines += ["", format_table(("role", "left", "right"), side_rows, align="<<<")]
    if roles["missing"]:
        lines.append("missing roles: " + ", ".join(roles["missing"]))

    if r["gait_error"] is not None:
        lines += ["", "gait: not analysed: " + r["gait_error"]]
        return "\n".join(lines)

    steps = r["steps"]
    lines += ["", "steps (%d)" % len(steps)]
    if steps:
        lines.append(format_table(
            ("foot", "contact_frame", "step_length_m", "step_height_m", "rise_m"),
            [(s["foot"], s["contact_frame"], s["step_length_m"], s["step_height_m"], s["rise_m"])
             for s in steps],
            align="<>>>>"))
        lengths = [s["step_length_m"] for s in steps]
        heights = [s["step_height_m"] for s in steps]
        lines.append("mean step length %.3f m, mean step height %.3f m" % (_mean(lengths), _mean(heights)))
    cycles = r["cycles"]
    lines += ["", "gait cycles (%d)" % len(cycles)]
    if cycles:
        rows = [(c["foot"], c["start_frame"], c["end_frame"], c["end_frame"] - c["start_frame"])
                for c in cycles]
        lines.append(format_table(("foot", "start_frame", "end_frame", "frames"), rows, align="<>>>"))
    return "\n".join(lines)


def run(args):
    from ..native import _native

    presets = ["auto"] + list(_native.role_presets())
    if args.preset not in presets:
        raise CliError("--preset: unknown preset %r; use one of %s" % (args.preset, ", ".join(presets)))
    # The warnings are part of the report (text and JSON), so they are not printed twice.
    clip = load_clip(args.clip, args.unit_scale, args.axis_forward, args.axis_up, warn=lambda text: None)
    report = inspect_clip(clip, args.preset)
    if args.json:
        print_json(report)
    else:
        print(format_report(report))
    return 0
