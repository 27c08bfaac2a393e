"""Unit and up-axis detection on every shared CMU clip and on copies of it stored in centimetres,
metres, millimetres and inches, with the rest pose folded (every bone along +X) and turned to Z up."""

import json
import os
import sys

import numpy as np
import pytest

from conftest import REPO_ROOT, SHARED_MOCAP_DIR, run_cli, shared_clip_path

sys.path.insert(0, os.path.join(REPO_ROOT, "tests", "support"))
from bvh_layouts import Y_UP_TO_Z_UP, folded, scaled, turned  # noqa: E402

CMU = 0.056444
UNITS = {"cmu": CMU, "cm": 0.01, "m": 1.0, "mm": 0.001, "inch": 0.0254}
CLIPS = sorted(name for name in os.listdir(SHARED_MOCAP_DIR) if name.endswith(".bvh")) \
    if os.path.isdir(SHARED_MOCAP_DIR) else []


def _reread(native, raw, path):
    native.write_bvh(raw, str(path))
    return native.read_bvh(str(path))


def test_all_shared_clips_are_here():
    shared_clip_path("cmu_07_01_walk.bvh")
    assert len(CLIPS) == 22


@pytest.mark.parametrize("name", CLIPS or ["(no shared clips)"])
def test_every_unit_and_rest_pose_is_detected(native, name, tmp_path):
    raw = native.read_bvh(shared_clip_path(name))
    for unit, metres in UNITS.items():
        copy = scaled(raw, CMU / metres)
        for fold in (False, True):
            layout = "%s in %s%s" % (name, unit, ", folded rest" if fold else "")
            clip = _reread(native, folded(copy) if fold else copy, tmp_path / "copy.bvh")
            units = native.detect_units(clip)
            assert units["metres_per_unit"] == metres, layout
            assert units["rule"] == "leg", layout
            assert units["warnings"] == [], layout
            # The same legs and pelvis, whatever the file's unit and rest pose.
            assert units["leg_length_units"] * metres == pytest.approx(
                native.detect_units(raw)["leg_length_units"] * CMU, rel=1e-6), layout
            up = native.detect_up_axis(clip)
            assert (up["axis"], up["rule"]) == ("Y", "motion"), layout


@pytest.mark.parametrize("name", CLIPS[::7] or ["(no shared clips)"])
def test_z_up_copies_import_as_the_original(native, name, tmp_path):
    raw = native.read_bvh(shared_clip_path(name))
    original = native.import_clip(raw)
    z_up = _reread(native, folded(turned(scaled(raw, CMU / 0.01), Y_UP_TO_Z_UP)), tmp_path / "z_up.bvh")
    clip = native.import_clip(z_up)
    assert (clip.axis_up, clip.axis_forward, clip.unit_scale) == ("Z", "Y", 0.01)
    assert clip.up_evidence["rule"] == "motion" and clip.warnings == []
    # The same world motion: a Y-up file's -Z forward and the Z-up file's Y forward are the same axis
    # of the turned copy, so the two imports agree (to the precision of the written BVH).
    assert np.abs(clip.model_positions() - original.model_positions()).max() < 1e-4


def test_inspect_reports_the_rule_and_the_leg(native, tmp_path):
    raw = native.read_bvh(shared_clip_path("cmu_07_01_walk.bvh"))
    path = tmp_path / "folded_cm.bvh"
    native.write_bvh(folded(scaled(raw, CMU / 0.01)), str(path))
    result = run_cli("inspect", str(path), "--json")
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    assert report["unit_scale"] == 0.01 and report["unit_detected"] is True
    assert report["units"]["rule"] == "leg"
    leg = native.detect_units(raw)["leg_length_units"] * CMU
    assert report["units"]["leg_length_m"] == pytest.approx(leg, rel=1e-6)
    assert report["units"]["leg_length_units"] == pytest.approx(leg / 0.01, rel=1e-6)
    assert report["axis_up"] == "Y" and report["up"]["rule"] == "motion" and report["warnings"] == []
    text = run_cli("inspect", str(path))
    assert text.returncode == 0, text.stderr
    assert "0.01 m per file unit (from the leg bones)" in text.stdout
    assert "leg %.4g (%.3f m)" % (leg / 0.01, leg) in text.stdout
    assert "up Y (detected from the motion" in text.stdout


def test_disagreeing_evidence_is_a_warning_on_stderr_and_in_inspect(native, tmp_path, capsys):
    # Legs shrunk to 45 %: thigh + shin fit no human in any unit, the pelvis height still fits CMU units.
    from walktune.cli.common import load_clip

    raw = native.read_bvh(shared_clip_path("cmu_07_01_walk.bvh"))
    offsets = np.array(raw.offsets)
    for name in ("LeftLeg", "LeftFoot", "RightLeg", "RightFoot"):
        offsets[raw.find_joint(name)] *= 0.45
    path = tmp_path / "short_legs.bvh"
    native.write_bvh(raw.replaced(offsets=offsets), str(path))
    clip = load_clip(str(path))
    assert clip.unit_scale == CMU and clip.unit_evidence["rule"] == "pelvis"
    err = capsys.readouterr().err
    assert "%s: warning: unit evidence disagrees: the pelvis" % path in err and "no human size" in err
    result = run_cli("inspect", str(path))
    assert result.returncode == 0 and result.stderr == ""
    assert "warning: unit evidence disagrees" in result.stdout
    assert "(from the pelvis height over the motion)" in result.stdout


@pytest.mark.parametrize("name, metres", [("cmu_like", CMU), ("mixamo_like", 0.01), ("rigify_metarig", 1.0)])
def test_the_fixture_skeletons_in_three_units_and_rest_poses(native, name, metres):
    # tests/data/bvh/skeletons: CMU units and a T-pose, Mixamo names in cm and an A-pose, Rigify names
    # in metres facing +X; one frame each, so the pelvis is measured on the rest itself.
    from conftest import TEST_DATA_DIR

    raw = native.read_bvh(os.path.join(TEST_DATA_DIR, "bvh", "skeletons", name + ".bvh"))
    units = native.detect_units(raw)
    assert (units["metres_per_unit"], units["rule"], units["warnings"]) == (metres, "leg", [])
    assert native.detect_up_axis(raw)["axis"] == "Y"
