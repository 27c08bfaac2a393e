"""`python3 -m walktune inspect` on a real CMU walk, plain and --json."""

import json

import pytest

from conftest import run_cli, shared_clip_path


@pytest.fixture(scope="module")
def clip_path():
    return shared_clip_path("cmu_02_01_walk.bvh")


@pytest.fixture(scope="module")
def report(clip_path):
    result = run_cli("inspect", clip_path, "--json")
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    return json.loads(result.stdout)


def test_json_report_keys(report):
    assert set(report) >= {"source", "joints", "frames", "fps", "unit_scale", "unit_detected", "height_m",
                           "roles", "steps", "cycles", "direction", "speed_mps", "leg_length_m",
                           "first_frame"}


def test_json_report_matches_the_core(native, report, clip_path):
    raw = native.read_bvh(clip_path)
    clip = native.import_clip(raw)
    gait = native.analyze_gait(clip)
    assert report["joints"]["count"] == 31 == len(report["joints"]["names"])
    assert report["joints"]["names"] == raw.joint_names
    assert report["frames"] == raw.frame_count
    assert report["fps"] == pytest.approx(raw.fps, rel=1e-9)
    assert report["unit_scale"] == pytest.approx(0.056444, rel=1e-6) and report["unit_detected"] is True
    assert 1.4 < report["height_m"] < 2.1
    assert report["roles"]["complete"] is True and report["roles"]["missing"] == []
    assert report["roles"]["left"]["knee"] in raw.joint_names
    assert report["first_frame"] == gait["first_frame"]
    assert len(report["steps"]) == len(gait["steps"]) > 0
    for mine, core in zip(report["steps"], gait["steps"]):
        assert mine["foot"] == core["foot"] and mine["contact_frame"] == core["contact_frame"]
        assert mine["step_length_m"] == pytest.approx(core["step_length_m"], rel=1e-8)
        assert mine["step_height_m"] == pytest.approx(core["step_height_m"], rel=1e-8, abs=1e-12)
    assert [(c["start_frame"], c["end_frame"]) for c in report["cycles"]] == \
        [(c["start_frame"], c["end_frame"]) for c in gait["cycles"]]
    assert report["speed_mps"] == pytest.approx(gait["speed_mps"], rel=1e-8)
    assert report["direction"] == pytest.approx(gait["direction"], abs=1e-9)


def test_json_is_stable(report, clip_path):
    again = run_cli("inspect", clip_path, "--json")
    assert json.loads(again.stdout) == report


def test_plain_output(report, clip_path):
    result = run_cli("inspect", clip_path)
    assert result.returncode == 0, result.stderr
    out = result.stdout
    for label in ("joints", "frames", "unit scale", "height", "direction", "speed", "roles (preset",
                  "steps (", "gait cycles (", "step_length_m", "start_frame"):
        assert label in out, label
    assert "%d" % report["joints"]["count"] in out
    assert "detected" in out
    # One table row per step, aligned: every row of the steps table has the same width.
    lines = out.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("steps ("))
    table = lines[start + 1:start + 3 + len(report["steps"])]
    assert table[0].split() == ["foot", "contact_frame", "step_length_m", "step_height_m", "rise_m"]
    assert set(table[1].replace(" ", "")) == {"-"}
    assert len({len(row) for row in table[2:]}) == 1


def test_explicit_preset(native, clip_path, report):
    preset = report["roles"]["preset"]
    result = run_cli("inspect", clip_path, "--json", "--preset", preset)
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout)["roles"] == report["roles"]


def test_a_non_cmu_layout_is_detected_from_its_bones_and_motion():
    # Centimetres, Z up, folded rest (tests/data/bvh/layouts/README.md): nothing of it is in the rest pose.
    import os

    from conftest import TEST_DATA_DIR

    path = os.path.join(TEST_DATA_DIR, "bvh", "layouts", "walk_cm_z_up_folded.bvh")
    result = run_cli("inspect", path, "--json")
    assert result.returncode == 0, result.stderr
    r = json.loads(result.stdout)
    assert (r["unit_scale"], r["units"]["rule"], r["axis_up"], r["axis_forward"]) == (0.01, "leg", "Z", "Y")
    assert r["up"]["rule"] == "motion" and r["up"]["agreement"] > 0.99 and r["warnings"] == []
    # The skeleton the walk was made on has 0.889 m legs; the walk's steps are 0.71 m.
    assert r["units"]["leg_length_m"] == pytest.approx(0.889, abs=0.001)
    assert len(r["steps"]) == 4
    assert all(s["step_length_m"] == pytest.approx(0.711, abs=0.002) for s in r["steps"])
    # An explicit choice wins over the detection, and is reported as given.
    given = json.loads(run_cli("inspect", path, "--json", "--axis-up", "Z", "--unit-scale", "cm").stdout)
    assert (given["units"]["rule"], given["up"]["rule"]) == ("given", "given")
    assert [s["contact_frame"] for s in given["steps"]] == [s["contact_frame"] for s in r["steps"]]
