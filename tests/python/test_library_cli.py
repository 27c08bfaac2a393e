"""`walktune library build|query|plot` end to end, as a user runs them (subprocess)."""

import json
import os

import pytest

from conftest import run_cli
from test_library_fixtures import SITES, affine_value, parameter_names, write_params_dir


@pytest.fixture
def built(tmp_path):
    paths = write_params_dir(tmp_path / "params")
    lib = tmp_path / "lib.json"
    r = run_cli("library", "build", str(tmp_path / "params"), "-o", str(lib))
    assert r.returncode == 0, r.stderr
    return lib, paths


def test_build_from_a_folder_and_from_files(built, tmp_path):
    lib, paths = built
    assert "7 samples from 4 clip(s), 7 sites, triangulated" in run_cli(
        "library", "build", *paths, "-o", str(tmp_path / "b.json")).stdout
    assert json.loads(lib.read_text()) == json.loads((tmp_path / "b.json").read_text())
    r = run_cli("library", "build", paths[0], paths[1], "-o", str(tmp_path / "c.json"), "--json")
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout)
    assert summary["samples"] == 2 and summary["shape"] == "two_sites"


def test_query_json_reports_samples_weights_and_hull(built):
    lib, _ = built
    length, height, leg, _ = SITES[4]
    r = run_cli("library", "query", str(lib), "--step-length", str(length), "--step-height", str(height),
                "--leg-length", str(leg), "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert [s["sample_id"] for s in out["samples"]] == [4]
    assert out["samples"][0]["weight"] == 1.0 and out["samples"][0]["clip"] == SITES[4][3]
    assert out["outside_hull"] is False and out["hull_distance_m"] == 0.0
    # Far outside: flagged, with the distance in metres for the given leg length.
    r = run_cli("library", "query", str(lib), "--step-length", "1.4", "--step-height", "0.1",
                "--leg-length", "1.0", "--json", "--method", "natural")
    out = json.loads(r.stdout)
    assert out["outside_hull"] is True and out["clamped"] == []
    assert out["hull_distance_m"] == pytest.approx(out["hull_distance_rel"])
    assert out["hull_distance_m"] > 0.5


def test_query_text_and_interpolated_params_file(built, tmp_path):
    lib, _ = built
    out = tmp_path / "q.json"
    r = run_cli("library", "query", str(lib), "--step-length", "0.70", "--step-height", "0.106",
                "--relative", "-o", str(out))
    assert r.returncode == 0, r.stderr
    assert "inside the convex hull" in r.stdout and "weight" in r.stdout and "wrote" in r.stdout
    doc = json.loads(out.read_text())
    assert doc["format"] == "walktune.params" and doc["version"] == 1
    names = parameter_names()
    assert sorted(doc["parameters"]) == sorted(names)
    assert doc["parameters"]["step_length"] == 0.70 and doc["parameters"]["step_height"] == 0.106
    for k, n in enumerate(names[2:], start=2):
        assert doc["parameters"][n] == pytest.approx(affine_value(k, 0.70, 0.106), abs=1e-9)
    # An interpolated set is no tuned cycle: no fit, no provenance; its coordinates are metres for the
    # library's median leg length (0.9 m here), since the query was given in leg lengths.
    assert set(doc) == {"format", "version", "parameters", "coordinates"}
    assert doc["coordinates"]["step_length_m"] == pytest.approx(0.70 * 0.9)
    assert doc["coordinates"]["step_height_m"] == pytest.approx(0.106 * 0.9)
    from walktune.io import params_file

    assert params_file.read_params(str(out))["parameters"]["step_length"] == 0.70


@pytest.mark.parametrize("length, height, expected", [
    ("3.0", "0.1", (1.45, 0.1)),    # step length above its bound
    ("0.1", "0.1", (0.25, 0.1)),    # below it
    ("0.8", "0.9", (0.8, 0.5)),     # step height above its bound
    ("2.0", "0.001", (1.45, 0.02)),  # both
])
def test_query_outside_the_parameter_bounds_is_clamped_and_eval_reads_the_file(built, tmp_path, length, height,
                                                                            expected):
    from walktune.io import params_file

    out = tmp_path / "q.json"
    r = run_cli("library", "query", str(built[0]), "--step-length", length, "--step-height", height,
                "--relative", "-o", str(out), "--json")
    assert r.returncode == 0, r.stderr
    report = json.loads(r.stdout)
    clamped_axes = [float(length) != expected[0], float(height) != expected[1]]
    assert len(report["clamped"]) == sum(clamped_axes)
    assert r.stderr.count("outside the") == sum(clamped_axes) and "bounds" in r.stderr
    assert report["query"]["step_length_rel"] == expected[0] and report["query"]["step_height_rel"] == expected[1]
    assert report["requested"]["step_length_m"] == pytest.approx(float(length) * 0.9)
    # The file is one the readers of eval and library build accept, at the clamped site.
    doc = params_file.read_params(str(out))
    assert (doc["parameters"]["step_length"], doc["parameters"]["step_height"]) == expected
    assert doc["coordinates"]["step_length_m"] == pytest.approx(expected[0] * 0.9)


def test_every_parameter_file_writer_validates_with_the_reader(tmp_path):
    # tune and query write through params_file.write_params, library build through save_library: each
    # refuses what its reader would, and leaves nothing behind.
    from walktune.io import library_file, params_file

    bad = params_file.make_params_document([row["default"] for row in params_file.parameter_table()], 0.9)
    bad["parameters"]["step_length"] = 3.0
    with pytest.raises(params_file.FormatError, match="outside its bounds"):
        params_file.write_params(tmp_path / "p.json", bad)
    with pytest.raises(params_file.FormatError, match="outside its bounds"):
        library_file.write_interpolated_params(tmp_path / "q.json", bad)
    with pytest.raises(library_file.FormatError):
        library_file.save_library(tmp_path / "lib.json", {"format": "walktune.library", "version": 1})
    assert os.listdir(tmp_path) == []


def test_plot_writes_an_image(built, tmp_path):
    lib, _ = built
    png = tmp_path / "tri.png"
    r = run_cli("library", "plot", str(lib), "-o", str(png))
    assert r.returncode == 0, r.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10000


@pytest.mark.parametrize("args, message", [
    (["query", "{lib}", "--step-length", "0.6", "--step-height", "0.1", "--leg-length", "-1"],
     "--leg-length: -1.0 must be a positive number"),
    (["query", "{lib}", "--step-length", "nan", "--step-height", "0.1"], "--step-length: nan"),
    (["query", "{missing}", "--step-length", "0.6", "--step-height", "0.1"], "No such file"),
    (["plot", "{lib}", "-o", "{tmp}/tri.gif"], "must end in .png, .pdf or .svg"),
    (["build", "{tmp}/empty", "-o", "{tmp}/x.json"], "folder holds no walktune.params files"),
    (["build", "{lib}", "-o", "{tmp}/x.json"], "format: expected 'walktune.params'"),
    (["build", "{params}", "-o", "{tmp}/nofolder/x.json"], "does not exist"),
])
def test_bad_input_is_one_clear_line(built, tmp_path, args, message):
    lib, paths = built
    (tmp_path / "empty").mkdir()
    fill = {"lib": str(lib), "missing": str(tmp_path / "missing.json"), "tmp": str(tmp_path),
            "params": os.path.dirname(paths[0])}
    r = run_cli("library", *[a.format(**fill) for a in args])
    assert r.returncode == 2
    assert message in r.stderr, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
