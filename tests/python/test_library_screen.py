"""Cycle screening and the per-clip subsampling of build-default, on hand-made gait analyses."""

import math

import pytest

from walktune.library_build.cycle_screen import screen_cycles
from walktune.library_build.default_build import even_subsample


def straight_gait(heading_deg=0.0, turn_at=None, turn_deg=0.0, rise_at=None, lift_at=None, n=8):
    """Alternating plants 0.7 m apart along a heading; optional turn, ground rise or high lift."""
    contacts, steps = [], []
    x = y = 0.0
    heading = math.radians(heading_deg)
    for k in range(n):
        if turn_at is not None and k >= turn_at:
            heading = math.radians(heading_deg + turn_deg)
        side = 0.1 if k % 2 else -0.1
        px, py = x - side * math.sin(heading), y + side * math.cos(heading)
        z = 0.2 if rise_at is not None and k >= rise_at else 0.0
        contacts.append({"foot": "L" if k % 2 == 0 else "R", "start_frame": 30 * k, "end_frame": 30 * k + 15,
                         "position": [px, py, z]})
        if k >= 2:
            steps.append({"foot": contacts[-1]["foot"], "contact_frame": 30 * k, "step_length_m": 0.7,
                          "step_height_m": 0.5 if lift_at == k else 0.15,
                          "rise_m": z - contacts[-3]["position"][2]})
        x += 0.7 * math.cos(heading)
        y += 0.7 * math.sin(heading)
    cycles = [{"foot": contacts[k]["foot"], "start_frame": 30 * k, "end_frame": 30 * (k + 2)}
              for k in range(n - 2)]
    return {"contacts": contacts, "steps": steps, "cycles": cycles}


def test_straight_walk_in_any_direction_is_usable():
    for heading in (0.0, 90.0, -135.0):
        records = screen_cycles(straight_gait(heading))
        assert [r["reasons"] for r in records] == [[]] * 6
        assert all(r["turn_deg"] < 1e-6 for r in records)


def test_turn_rise_and_step_over_are_named():
    turned = screen_cycles(straight_gait(turn_at=4, turn_deg=45.0))
    # The heading changes by 45 degrees at plant 4: every cycle with a stride or a neighbouring stride
    # across it is a turn (half of it for the strides that straddle plant 4 from one side).
    assert turned[0]["reasons"] == []
    assert [r["cycle"] for r in turned if r["reasons"]] == [1, 2, 3, 4, 5]
    assert turned[1]["turn_deg"] == pytest.approx(22.5)
    assert "turning 44 degrees" in turned[2]["reasons"][0]
    risen = screen_cycles(straight_gait(rise_at=5))
    flagged = [r["cycle"] for r in risen if any("ground rise 0.20 m" in t for t in r["reasons"])]
    # The plants at 5 and 6 are the first on the raised ground of their foot: steps 5 and 6 rise.
    assert flagged == [3, 4, 5]
    lifted = screen_cycles(straight_gait(lift_at=4))
    assert [r["cycle"] for r in lifted if r["reasons"]] == [2, 3]
    assert "step-over" in lifted[2]["reasons"][0]


def test_even_subsample_keeps_ends_and_spreads():
    assert even_subsample(list(range(5)), 8) == [0, 1, 2, 3, 4]
    assert even_subsample(list(range(51)), 5) == [0, 12, 25, 38, 50]
    assert even_subsample(list(range(10)), 1) == [5]
