"""walktune.walk_checks: the path-walk acceptance metrics, on hand-made joint tracks with known errors."""

import numpy as np
import pytest

from walktune import walk_checks
from walktune.walk_checks import WalkCheckError, failures, measure

ANKLE_H, TOE_H, STEP, HEIGHT = 0.08, 0.02, 0.6, 0.1
FRAMES_PER_STEP = 20


def flat_ground(_result, _xyz):
    return 0.0


def synthetic_walk(steps=4, rise=0.0):
    """A walk result and the ankle/toe tracks that follow it exactly.

    Footstep k (feet alternating, L first) lands at y = k * STEP on ground z = k * rise; each foot is
    planted for one and a half steps and swings in a sine arc HEIGHT above the higher footprint.
    """
    frame_count = (steps + 1) * FRAMES_PER_STEP
    footsteps, swings = [], []
    tracks = {foot: {joint: np.zeros((frame_count, 3)) for joint in ("ankle", "toe")} for foot in "LR"}
    for k in range(steps):
        foot = "LR"[k % 2]
        side = -0.1 if foot == "L" else 0.1
        ground = k * rise
        first = k * FRAMES_PER_STEP
        # Planted for 1.5 steps: half a step of double support, then a half-step swing.
        last = first + 3 * FRAMES_PER_STEP // 2 - 1 if k < steps - 2 else frame_count - 1
        footsteps.append({"foot": foot, "position": [side, k * STEP, ground],
                          "toe_position": [side, k * STEP + 0.15, ground], "heading_rad": 0.0,
                          "segment": 0, "contact_frame": first, "ankle_planted": [first, last],
                          "toe_planted": [first, last], "ground_z": ground})
    for k, step in enumerate(footsteps):
        foot = step["foot"]
        first, last = step["ankle_planted"]
        for joint, height, key in (("ankle", ANKLE_H, "position"), ("toe", TOE_H, "toe_position")):
            tracks[foot][joint][first:last + 1] = np.add(step[key], (0.0, 0.0, height))
        if k + 2 < len(footsteps):
            nxt = footsteps[k + 2]
            start, end = last + 1, nxt["ankle_planted"][0] - 1
            if end < start:
                continue
            top = max(step["ground_z"], nxt["ground_z"])
            for frame in range(start, end + 1):
                u = (frame - start + 1) / (end - start + 2)
                for joint, height, key in (("ankle", ANKLE_H, "position"), ("toe", TOE_H, "toe_position")):
                    a, b = np.array(step[key]), np.array(nxt[key])
                    p = a + (b - a) * u
                    base = a[2] + (b[2] - a[2]) * u
                    lift = (top - base + HEIGHT) * np.sin(np.pi * u) ** 0.25
                    p[2] = base + height + lift
                    tracks[foot][joint][frame] = p
            swings.append({"foot": foot, "from_step": k, "to_step": k + 2, "start_frame": start,
                           "end_frame": end, "clearance_m": HEIGHT, "segment": 0})
    # Before a foot's first footprint it stands where that footprint is.
    for foot in "LR":
        step = next(s for s in footsteps if s["foot"] == foot)
        for joint, height, key in (("ankle", ANKLE_H, "position"), ("toe", TOE_H, "toe_position")):
            tracks[foot][joint][:step["ankle_planted"][0]] = np.add(step[key], (0.0, 0.0, height))
    result = {"footsteps": footsteps, "swings": swings, "frame_count": frame_count, "fps": 30.0}
    return result, tracks


def step_ground(result, xyz):
    # The ground of synthetic_walk(rise=...): each footprint's height from halfway to the previous one.
    heights = [s["ground_z"] for s in result["footsteps"]]
    index = int(np.clip(np.floor(xyz[1] / STEP + 0.5), 0, len(heights) - 1))
    return heights[index]


def test_an_exact_walk_passes_with_the_planted_heights_recovered():
    result, tracks = synthetic_walk()
    metrics = measure(tracks, result, ground_height=flat_ground)
    assert metrics["planted_heights_source"] == "estimated"
    for foot in "LR":
        assert metrics["planted_heights_m"][foot] == pytest.approx({"ankle": ANKLE_H, "toe": TOE_H})
    assert metrics["planted_distance_m"] == pytest.approx(0.0, abs=1e-12)
    assert metrics["stance_slide_m"] == pytest.approx(0.0, abs=1e-12)
    assert metrics["swings"] and all(s["achieved_m"] == pytest.approx(HEIGHT, abs=2e-3) for s in metrics["swings"])
    assert metrics["ground_penetration_m"] == pytest.approx(0.0, abs=1e-12)
    assert failures(metrics) == []


def test_a_sliding_stance_foot_is_measured_and_named():
    result, tracks = synthetic_walk()
    step = result["footsteps"][1]
    first, last = step["toe_planted"]
    drift = np.linspace(0.0, 0.007, last - first + 1)
    tracks["R"]["toe"][first:last + 1, 0] += drift
    metrics = measure(tracks, result, ground_height=flat_ground)
    assert metrics["stance_slide_m"] == pytest.approx(0.007)
    assert metrics["slide_worst"] == {"value": pytest.approx(0.007), "footstep": 1, "foot": "R",
                                      "joint": "toe", "frame": last}
    assert metrics["planted_distance_m"] == pytest.approx(0.007)
    (line,) = failures(metrics)
    assert "stance slide 0.0070 m" in line and "footstep 1" in line and "joint toe" in line


def test_foot_and_terrain_failures_say_where_in_one_way():
    worst = {"value": 0.02, "frame": 41, "joint": "toe", "footstep": 3, "foot": "L"}
    assert walk_checks.worst_place(worst) == "footstep 3, foot L, joint toe, frame 41"
    assert walk_checks.worst_place({"value": 0.02, "frame": 7}) == "frame 7"
    metrics = {"sole_worst": worst, "sole_gap_m": -0.02, "penetration_m": 0.03, "penetration_worst": worst,
               "margin_m": 0.05, "swings": []}
    lines = walk_checks.terrain_failures(metrics)
    assert len(lines) == 2 and all(line.endswith("; footstep 3, foot L, joint toe, frame 41)") for line in lines)


def test_a_footprint_off_by_more_than_a_centimetre_fails_even_without_sliding():
    result, tracks = synthetic_walk()
    first, last = result["footsteps"][2]["ankle_planted"]
    tracks["L"]["ankle"][first:last + 1, 1] += 0.015
    metrics = measure(tracks, result, ground_height=flat_ground)
    assert metrics["stance_slide_m"] == pytest.approx(0.0, abs=1e-12)
    assert metrics["planted_distance_m"] == pytest.approx(0.015)
    assert metrics["planted_worst"]["footstep"] == 2
    assert any("from its footprint" in line for line in failures(metrics))


def test_a_low_swing_is_a_clearance_shortfall():
    result, tracks = synthetic_walk()
    swing = result["swings"][0]
    start, end = swing["start_frame"], swing["end_frame"]
    ankle = tracks[swing["foot"]]["ankle"]
    ankle[start:end + 1, 2] = ANKLE_H + 0.5 * (ankle[start:end + 1, 2] - ANKLE_H)
    metrics = measure(tracks, result, ground_height=flat_ground)
    low = metrics["swings"][0]
    assert low["achieved_m"] == pytest.approx(HEIGHT / 2, abs=1e-3)
    assert metrics["swing_clearance_shortfall_m"] == pytest.approx(HEIGHT / 2, abs=1e-3)
    assert metrics["swing_clearance_error_m"] == pytest.approx(HEIGHT / 2, abs=1e-3)
    (line,) = failures(metrics)
    assert line.startswith("swing 0 (%s, segment 0)" % swing["foot"])
    # Within the tolerance given, it passes.
    assert failures(metrics, {"clearance_m": 0.06}) == []


def test_clearance_counts_from_the_higher_footprint_on_stairs():
    result, tracks = synthetic_walk(steps=6, rise=0.17)
    metrics = measure(tracks, result, ground_height=step_ground)
    assert all(s["achieved_m"] == pytest.approx(HEIGHT, abs=2e-3) for s in metrics["swings"])
    assert failures(metrics) == []


def test_a_toe_through_a_stair_tread_is_penetration():
    result, tracks = synthetic_walk(steps=6, rise=0.17)
    swing = result["swings"][2]
    frame = (swing["start_frame"] + swing["end_frame"]) // 2
    toe = tracks[swing["foot"]]["toe"]
    ground = step_ground(result, toe[frame])
    toe[frame, 2] = ground + TOE_H - 0.03
    metrics = measure(tracks, result, ground_height=step_ground)
    assert metrics["ground_penetration_m"] == pytest.approx(0.03)
    assert metrics["penetration_worst"] == {"value": pytest.approx(0.03), "foot": swing["foot"],
                                            "joint": "toe", "frame": frame}
    assert any("through the ground" in line for line in failures(metrics))


def test_given_planted_heights_expose_a_common_offset():
    result, tracks = synthetic_walk()
    for foot in "LR":
        tracks[foot]["ankle"][:, 2] += 0.02
    estimated = measure(tracks, result, ground_height=flat_ground)
    assert estimated["planted_distance_m"] == pytest.approx(0.0, abs=1e-12)
    given = measure(tracks, result, planted_heights={"ankle": ANKLE_H, "toe": TOE_H}, ground_height=flat_ground)
    assert given["planted_heights_source"] == "given"
    assert given["planted_distance_m"] == pytest.approx(0.02)
    # The walk result's own per-side heights are used when it has them.
    result["ankle_height_m"], result["toe_height_m"] = [ANKLE_H, ANKLE_H + 0.02], [TOE_H, TOE_H]
    from_result = measure(tracks, result, ground_height=flat_ground)
    assert from_result["planted_heights_source"] == "result"
    assert from_result["planted_distance_m"] == pytest.approx(0.02)
    assert from_result["planted_worst"]["foot"] == "L"
    assert from_result["planted_heights_m"]["R"]["ankle"] == pytest.approx(ANKLE_H + 0.02)


def test_empty_planted_ranges_are_not_measured():
    result, tracks = synthetic_walk()
    step = result["footsteps"][0]
    first, last = step["toe_planted"]
    tracks["L"]["toe"][first:last + 1, 2] += 0.05
    assert failures(measure(tracks, result, ground_height=flat_ground))
    step["toe_planted"] = []
    metrics = measure(tracks, result, ground_height=flat_ground)
    assert metrics["planted_distance_m"] == pytest.approx(0.0, abs=1e-12)
    assert metrics["stance_slide_m"] == pytest.approx(0.0, abs=1e-12)


def test_scale_turns_armature_units_into_metres():
    result, tracks = synthetic_walk()
    first, last = result["footsteps"][0]["ankle_planted"]
    tracks["L"]["ankle"][last, 0] += 0.004
    metrics = measure(tracks, result, scale=2.0, ground_height=flat_ground)
    assert metrics["stance_slide_m"] == pytest.approx(0.008)
    assert metrics["planted_heights_m"]["R"]["ankle"] == pytest.approx(2 * ANKLE_H)


@pytest.mark.parametrize("mutate, message", [
    (lambda r, t: t["L"].pop("toe"), r"joints\['L'\]\['toe'\]: missing"),
    (lambda r, t: t["R"].__setitem__("ankle", np.zeros((5, 3))), r"joints\['R'\]\['ankle'\]: 5 frames"),
    (lambda r, t: t["R"].__setitem__("ankle", np.zeros((r["frame_count"], 2))), r"expected shape \(frames, 3\)"),
    (lambda r, t: t["L"]["ankle"].__setitem__((3, 0), np.nan), r"NaN"),
    (lambda r, t: r["footsteps"][1].__setitem__("ankle_planted", [0, 10 ** 6]), r"\['ankle_planted'\].*outside"),
    (lambda r, t: r["footsteps"][1].__setitem__("ankle_planted", [3]), r"expected \[first, last\] frames or \[\]"),
    (lambda r, t: r.update(ankle_height_m=[0.1], toe_height_m=[0.0, 0.0]), r"result\['ankle_height_m'\]: expected a height"),
    (lambda r, t: r["footsteps"][0].__setitem__("toe_position", [0, 1]), r"\['toe_position'\]: expected"),
    (lambda r, t: r["footsteps"][0].__setitem__("foot", "X"), r"\['foot'\]: expected 'L' or 'R'"),
    (lambda r, t: r["swings"][0].__setitem__("to_step", 99), r"\['to_step'\]: 99 is not a footstep"),
    (lambda r, t: r.__setitem__("frame_count", 0), r"frame_count"),
    (lambda r, t: r.__setitem__("footsteps", []), r"footsteps'\]: missing or empty"),
])
def test_bad_inputs_name_the_field(mutate, message):
    result, tracks = synthetic_walk()
    mutate(result, tracks)
    with pytest.raises(WalkCheckError, match=message):
        measure(tracks, result, ground_height=flat_ground)


def test_tolerances_are_the_acceptance_limits():
    assert walk_checks.TOLERANCES == {"planted_m": 0.01, "slide_m": 0.005, "clearance_m": 0.01,
                                      "penetration_m": 0.01}


# --- measure_footprints: heading change per step, sole overlap and crossing on the sole rectangles ---

SOLE = {"heel_m": 0.05, "front_m": 0.2, "half_width_m": 0.045}


def footprint_plan(headings_deg, lateral=0.1, step=0.6, limit=40.0):
    """Footprints alternating L, R along +Y, `lateral` to either side of the path, with the given headings."""
    steps = []
    for k, heading in enumerate(headings_deg):
        foot = "LR"[k % 2]
        x = -lateral if foot == "L" else lateral
        steps.append({"foot": foot, "position": [x, k * step, 0.0], "heading_rad": float(np.radians(heading))})
    return {"footsteps": steps, "sole_m": {"L": dict(SOLE), "R": dict(SOLE)}, "max_turn_deg": limit,
            "turning_steps": 0}


def test_a_straight_walk_has_no_turn_overlap_or_crossing():
    metrics = walk_checks.measure_footprints(footprint_plan([0.0] * 6))
    assert metrics["max_turn_deg"] == 0.0 and metrics["max_turn_same_foot_deg"] == 0.0
    assert metrics["sole_overlap_m"] == 0.0 and metrics["crossing_m"] == 0.0
    assert metrics["limit_deg"] == 40.0
    assert walk_checks.footprint_failures(metrics) == []


def test_a_corner_taken_in_one_step_exceeds_the_limit():
    # Successive footprints 0, 0, 90: the limit applies from one footprint to the next.
    metrics = walk_checks.measure_footprints(footprint_plan([0.0, 0.0, 0.0, 90.0, 90.0]))
    assert metrics["max_turn_deg"] == pytest.approx(90.0)
    assert metrics["turn_worst"] == {"footstep": 3}
    assert metrics["max_turn_same_foot_deg"] == pytest.approx(90.0)
    (line, *rest) = walk_checks.footprint_failures(metrics)
    assert "heading changes by 90.00 degrees from footprint 2 to 3 (limit 40)" in line
    # Headings wrap: 170 to -170 degrees is a 20-degree turn.
    assert walk_checks.measure_footprints(footprint_plan([170.0, -170.0]))["max_turn_deg"] == pytest.approx(20.0)


def test_soles_too_close_overlap_and_then_cross():
    # Rectangles 0.09 wide with ankles 0.06 apart: 0.03 of overlap across, each foot on its side of
    # the other's line.
    metrics = walk_checks.measure_footprints(footprint_plan([0.0, 0.0, 0.0], lateral=0.03, step=0.1))
    assert metrics["sole_overlap_m"] == pytest.approx(0.03)
    assert metrics["crossing_m"] == 0.0
    assert len(walk_checks.footprint_failures(metrics)) == 1
    # Ankles 0.02 apart: the left sole reaches 0.035 - 0.01 past the right ankle's line.
    metrics = walk_checks.measure_footprints(footprint_plan([0.0, 0.0, 0.0], lateral=0.01, step=0.1))
    assert metrics["crossing_m"] == pytest.approx(0.025)
    assert len(walk_checks.footprint_failures(metrics)) == 2


def test_the_inner_foot_past_the_outer_line_is_crossing():
    # Turning left by 30 degrees on the spot, feet 0.1 m apart: the right (outer) foot turned ahead
    # points its line across the left (inner) foot's toes.
    metrics = walk_checks.measure_footprints(footprint_plan([0.0, 30.0], lateral=0.05, step=0.0))
    # The left toe's outer corner, 0.2 ahead and 0.1 - 0.045 across from the right ankle.
    a = np.radians(30.0)
    assert metrics["crossing_m"] == pytest.approx(0.2 * np.sin(a) - (0.1 - 0.045) * np.cos(a), abs=1e-12)
    assert metrics["crossing_worst"] == {"footstep": 1}
    # Set wider, or with the inner foot turning first (away from the other), it does not.
    assert walk_checks.measure_footprints(footprint_plan([0.0, 30.0], lateral=0.2, step=0.0))["crossing_m"] == 0.0
    plan = footprint_plan([0.0, 30.0], lateral=0.05, step=0.0)
    for step in plan["footsteps"]:
        step["foot"] = "R" if step["foot"] == "L" else "L"
        step["position"][0] *= -1
    assert walk_checks.measure_footprints(plan)["crossing_m"] == 0.0


@pytest.mark.parametrize("mutate, message", [
    (lambda r: r.pop("sole_m"), r"result\['sole_m'\]: expected"),
    (lambda r: r["sole_m"]["R"].__setitem__("front_m", -1), r"result\['sole_m'\]\['R'\]\['front_m'\]"),
    (lambda r: r["footsteps"][1].__setitem__("heading_rad", "north"), r"\[1\]\['heading_rad'\]: expected a number"),
    (lambda r: r["footsteps"][0].__setitem__("position", [0, 1]), r"\[0\]\['position'\]: expected"),
    (lambda r: r.__setitem__("footsteps", r["footsteps"][:1]), r"at least two footprints"),
])
def test_bad_footprints_name_the_field(mutate, message):
    plan = footprint_plan([0.0, 0.0, 0.0])
    mutate(plan)
    with pytest.raises(WalkCheckError, match=message):
        walk_checks.measure_footprints(plan)
