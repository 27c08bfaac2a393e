"""The parameter table through the bindings and `walktune params`, and the walktune.params file module."""

import json
import math
import os

import pytest

from conftest import run_cli


def test_table_has_26_keyframe_and_168_timing_parameters(native):
    table = native.param_table()
    assert len(table) == native.PARAM_COUNT == 194
    kinds = [row["kind"] for row in table]
    assert kinds.count("keyframe") == 26 and kinds.count("timing") == 168
    names = [row["name"] for row in table]
    assert len(set(names)) == 194
    assert names[:2] == ["step_length", "step_height"]
    defaults = native.default_params()
    assert defaults.shape == (194,)
    for row, value in zip(table, defaults):
        assert row["lower"] < row["upper"], row["name"]
        assert row["lower"] <= row["default"] == value <= row["upper"], row["name"]
    assert native.check_params(defaults) == ""
    bad = defaults.copy()
    bad[1] = 5.0
    assert "step_height" in native.check_params(bad)
    with pytest.raises(native.Error, match="194"):
        native.check_params(defaults[:10])


def test_params_command_prints_the_table():
    result = run_cli("params")
    assert result.returncode == 0, result.stderr
    assert "step_length" in result.stdout and "arm_swing" in result.stdout
    assert "foot_lift_ease_in_left_passing" in result.stdout
    assert "194 parameters shown" in result.stdout


def test_params_command_json():
    result = run_cli("params", "--json")
    assert result.returncode == 0, result.stderr
    doc = json.loads(result.stdout)
    assert doc["parameter_count"] == 194
    assert doc["keyframe_parameter_count"] == 26 and doc["timing_parameter_count"] == 168
    assert len(doc["parameters"]) == 194 and len(doc["channels"]) == 21 and len(doc["keys"]) == 4
    timing = [p for p in doc["parameters"] if p["kind"] == "timing"]
    assert {p["ease"] for p in timing} == {"in", "out"}
    assert {p["channel"] for p in timing} == set(doc["channels"])
    keyframe = run_cli("params", "--json", "--kind", "keyframe")
    assert len(json.loads(keyframe.stdout)["parameters"]) == 26


# --- walktune.params files ----------------------------------------------------------------------------

def _doc(native, leg=0.9):
    from walktune.io import params_file

    return params_file.make_params_document(
        native.default_params(), leg,
        fit={"objective": 1.5, "mpjpe_m": 0.02, "max_joint_error_m": 0.08, "evaluations": 1000,
             "seconds": 2.5, "seed": 3, "threads": 2},
        provenance={"clip": "walk.bvh", "cycle_start_frame": 10, "cycle_end_frame": 130, "leg_length_m": leg})


def test_params_file_round_trip(native, tmp_path):
    from walktune.io import params_file

    doc = _doc(native)
    path = tmp_path / "walk.json"
    params_file.write_params(path, doc)
    back = params_file.read_params(path)
    assert back == doc
    assert back["format"] == "walktune.params" and back["version"] == 1
    assert back["coordinates"]["step_length_m"] == pytest.approx(0.8 * 0.9)
    assert list(params_file.params_vector(back)) == list(native.default_params())
    # Without the optional sections too.
    minimal = {k: doc[k] for k in ("format", "version", "parameters", "coordinates")}
    params_file.write_params(path, minimal)
    assert "fit" not in params_file.read_params(path)


def _write_raw(tmp_path, doc, name="bad.json"):
    path = tmp_path / name
    path.write_text(json.dumps(doc))
    return path


@pytest.mark.parametrize("mutate, field, words", [
    (lambda d: d.update(format="walktune.library"), "format", "walktune.params"),
    (lambda d: d.update(version=2), "version", "not supported"),
    (lambda d: d["parameters"].pop("arm_swing"), "parameters.arm_swing", "missing"),
    (lambda d: d["parameters"].update(arm_swinging=1.0), "parameters.arm_swinging", "unknown"),
    (lambda d: d["parameters"].update(step_height=float("nan")), "parameters.step_height", "finite"),
    (lambda d: d["parameters"].update(step_height="tall"), "parameters.step_height", "number"),
    (lambda d: d["parameters"].update(step_length=9.0), "parameters.step_length", "bounds"),
    (lambda d: d["parameters"].update(elbow_flex_ease_in_right_passing=-2.5),
     "parameters.elbow_flex_ease_in_right_passing", "bounds"),
    (lambda d: d.pop("coordinates"), "coordinates", "missing"),
    (lambda d: d["coordinates"].update(step_height_m=-0.1), "coordinates.step_height_m", "> 0"),
    (lambda d: d["fit"].pop("seed"), "fit.seed", "missing"),
    (lambda d: d["fit"].update(mpjpe_m="small"), "fit.mpjpe_m", "number"),
    (lambda d: d["provenance"].update(cycle_end_frame=5), "provenance.cycle_end_frame", "not after"),
    (lambda d: d["provenance"].update(leg_length_m=0), "provenance.leg_length_m", "> 0"),
    (lambda d: d.update(extra=1), "extra", "unknown field"),
])
def test_params_file_rejects_bad_fields_naming_file_and_field(native, tmp_path, mutate, field, words):
    from walktune.io import params_file

    doc = json.loads(json.dumps(_doc(native)))
    mutate(doc)
    text = json.dumps(doc)  # NaN is written as the bare NaN token, which json.loads accepts.
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(params_file.FormatError) as info:
        params_file.read_params(path)
    message = str(info.value)
    assert str(path) in message and field in message and words in message, message


def test_params_file_rejects_invalid_json_and_does_not_write_invalid_documents(native, tmp_path):
    from walktune.io import params_file

    path = tmp_path / "broken.json"
    path.write_text('{"format": "walktune.params", ')
    with pytest.raises(params_file.FormatError, match="broken.json"):
        params_file.read_params(path)
    doc = _doc(native)
    doc["parameters"]["step_length"] = -1.0
    target = tmp_path / "never.json"
    with pytest.raises(params_file.FormatError, match="parameters.step_length"):
        params_file.write_params(target, doc)
    assert not os.path.exists(target)
    assert os.listdir(tmp_path) == ["broken.json"]
