"""The library file (walktune.library v1): build from parameter sets, validation naming the field,
atomic round trip, and the native index behind it (hand-computed answers)."""

import copy
import json
import os

import numpy as np
import pytest

from test_library_fixtures import SITES, affine_value, parameter_names, params_doc, write_params_dir


@pytest.fixture
def lf():
    from walktune.io import library_file

    return library_file


@pytest.fixture
def library_doc(lf, tmp_path):
    paths = write_params_dir(tmp_path / "params")
    samples = [lf.sample_from_params(lf.load_params(p), i, params_file=p) for i, p in enumerate(paths)]
    return lf.build_library(samples, sources=paths)


def test_build_records_coordinates_provenance_and_normalisation(lf, library_doc):
    names = parameter_names()
    assert library_doc["format"] == "walktune.library" and library_doc["version"] == 1
    assert library_doc["parameter_names"] == names
    assert len(library_doc["samples"]) == len(SITES)
    s = library_doc["samples"][3]
    length, height, leg, clip = SITES[3]
    assert s["coordinates"]["step_length_m"] == length
    assert s["coordinates"]["step_length_rel"] == pytest.approx(length / leg)
    assert s["coordinates"]["step_height_rel"] == pytest.approx(height / leg)
    assert s["provenance"]["clip"] == clip and s["provenance"]["leg_length_m"] == leg
    assert s["provenance"]["params_file"] == "cycle_03.json"
    assert s["fit"]["mpjpe_m"] == 0.021
    rel = np.array([[a / c, b / c] for a, b, c, _ in SITES])
    norm = library_doc["normalization"]
    assert norm["method"] == "mean_std"
    assert norm["center"] == pytest.approx(rel.mean(axis=0).tolist())
    assert norm["scale"] == pytest.approx(rel.std(axis=0).tolist())
    assert library_doc["merges"] == []


def test_a_sample_sits_at_its_parameters_step_not_at_the_measured_coordinates(lf):
    names = parameter_names()
    doc = params_doc(names, 0.70, 0.11, 0.85)
    # A tuned set's coordinates are what the gait analysis measured; its parameters may differ.
    doc["coordinates"] = {"step_length_m": 0.74, "step_height_m": 0.13}
    s = lf.sample_from_params(doc, 0)
    assert s["coordinates"]["step_length_m"] == pytest.approx(0.70)
    assert s["coordinates"]["step_height_m"] == pytest.approx(0.11)
    assert s["coordinates"]["step_length_rel"] == pytest.approx(0.70 / 0.85)


def test_round_trip_through_an_atomic_write(lf, library_doc, tmp_path):
    path = tmp_path / "lib.json"
    lf.save_library(path, library_doc)
    assert not [p for p in os.listdir(tmp_path) if p.endswith(".tmp")]
    library = lf.load_library(path)
    assert library.doc == json.loads(path.read_text())
    assert library.index.site_count == len(SITES)
    assert library.index.shape == "triangulated"


def test_query_at_a_sample_returns_its_parameters_and_inside_reproduces_affine_values(lf, library_doc):
    library = lf.validate_library(library_doc, "lib.json")
    names = library.parameter_names
    s = library_doc["samples"][5]
    x, y = s["coordinates"]["step_length_rel"], s["coordinates"]["step_height_rel"]
    answer = library.query(x, y)
    assert answer["sample_ids"] == [5] and answer["weights"] == [1.0]
    assert answer["parameters"] == s["parameters"]
    # A point well inside the hull; every value is affine in the site, so both methods reproduce it.
    for method in ("barycentric", "natural"):
        qx, qy = 0.78, 0.118
        answer = library.query(qx, qy, method)
        assert not answer["outside_hull"]
        assert sum(answer["weights"]) == pytest.approx(1.0, abs=1e-12)
        for k, n in enumerate(names):
            if n in ("step_length", "step_height"):
                continue
            assert answer["parameters"][n] == pytest.approx(affine_value(k, qx, qy), abs=1e-9)
        assert answer["parameters"]["step_length"] == qx and answer["parameters"]["step_height"] == qy


def test_outside_the_hull_is_flagged_with_its_distance(lf, library_doc):
    library = lf.validate_library(library_doc, "lib.json")
    answer = library.query(3.0, 0.1)
    assert answer["outside_hull"] and "outside_hull" in answer["flags"]
    ax, ay = answer["answered_at"]
    assert answer["hull_distance"] == pytest.approx(np.hypot(3.0 - ax, 0.1 - ay))
    assert answer["parameters"]["step_length"] == 3.0  # The independent parameters are the query.


def test_near_duplicate_samples_are_merged_and_recorded(lf, tmp_path):
    names = parameter_names()
    sites = SITES + [(SITES[0][0] * (1 + 1e-6), SITES[0][1], SITES[0][2], "cmu_99_01_walk")]
    paths = write_params_dir(tmp_path / "p", names, sites)
    samples = [lf.sample_from_params(lf.load_params(p), i) for i, p in enumerate(paths)]
    doc = lf.build_library(samples)
    assert [(m["kept_id"], m["merged_ids"]) for m in doc["merges"]] == [(0, [0, 7])]
    library = lf.validate_library(copy.deepcopy(doc), "lib.json")
    assert library.index.site_count == len(SITES)
    # Editing the records away is caught on load.
    doc["merges"] = []
    with pytest.raises(lf.FormatError, match=r"lib.json: merges: the merge records do not match"):
        lf.validate_library(doc, "lib.json")


@pytest.mark.parametrize("edit, message", [
    (lambda d: d.update(format="walktune.params"), r"lib.json: format: expected 'walktune.library'"),
    (lambda d: d.update(version=7), r"lib.json: version: version 7 is not supported"),
    (lambda d: d["samples"][2].pop("fit"), r"lib.json: samples\[2\].fit: missing"),
    (lambda d: d["samples"][1]["parameters"].pop("step_height"),
     r"lib.json: samples\[1\].parameters: missing parameter\(s\) step_height"),
    (lambda d: d["samples"][4]["parameters"].update(step_length="x"),
     r"lib.json: samples\[4\].parameters.step_length: expected a number"),
    (lambda d: d["samples"][3]["coordinates"].update(step_height_rel=0.5),
     r"lib.json: samples\[3\].coordinates.step_height_rel: 0.5 is not step_height_m / provenance.leg_length_m"),
    (lambda d: d["samples"][0]["provenance"].update(cycle_end_frame=3),
     r"lib.json: samples\[0\].provenance.cycle_end_frame: 3 is not after cycle_start_frame 10"),
    (lambda d: d["samples"][0]["provenance"].update(leg_length_m=-1.0),
     r"lib.json: samples\[0\].provenance.leg_length_m: -1.0 must be > 0"),
    (lambda d: d["samples"][6].update(id=0), r"lib.json: samples\[6\].id: id 0 is used by another sample"),
    (lambda d: d["normalization"]["scale"].__setitem__(1, 9.0),
     r"lib.json: normalization.scale\[1\]: 9.0 does not match the samples"),
    (lambda d: d["parameter_names"].append("step_length"),
     r"lib.json: parameter_names\[194\]: 'step_length' is listed twice"),
    (lambda d: d.update(samples=[]), r"lib.json: samples: a library needs at least one sample"),
])
def test_validation_names_the_field(lf, library_doc, edit, message):
    doc = copy.deepcopy(library_doc)
    edit(doc)
    with pytest.raises(lf.FormatError, match=message):
        lf.validate_library(doc, "lib.json")


def test_params_files_are_validated_field_by_field(lf, tmp_path):
    doc = params_doc(parameter_names(), 0.6, 0.1, 0.9)
    del doc["coordinates"]["step_height_m"]
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(lf.FormatError, match=r"bad.json: coordinates.step_height_m: missing"):
        lf.load_params(path)


def test_folder_input_skips_other_json_and_refuses_an_empty_folder(lf, tmp_path):
    paths = write_params_dir(tmp_path / "p")
    (tmp_path / "p" / "report.json").write_text(json.dumps({"format": "walktune.report"}))
    assert lf.find_params_files([tmp_path / "p"]) == sorted(paths)
    (tmp_path / "empty").mkdir()
    with pytest.raises(lf.FormatError, match="folder holds no walktune.params files"):
        lf.find_params_files([tmp_path / "empty"])


def test_degenerate_libraries_answer_as_documented(lf, tmp_path):
    names = parameter_names()
    # Two samples of one subject: the answer lies on their segment, clamped to its ends.
    paths = write_params_dir(tmp_path / "two", names, SITES[:2])
    samples = [lf.sample_from_params(lf.load_params(p), i) for i, p in enumerate(paths)]
    library = lf.validate_library(lf.build_library(samples), "two.json")
    assert library.index.shape == "two_sites"
    a = library.query(5.0, 0.1)
    assert a["sample_ids"] == [1] and a["outside_hull"] and "two_sites" in a["flags"]
    # One sample: always that sample.
    library = lf.validate_library(lf.build_library(samples[:1]), "one.json")
    a = library.query(0.1, 0.1)
    assert a["sample_ids"] == [0] and "single_site" in a["flags"]
    assert a["parameters"][names[2]] == samples[0]["parameters"][names[2]]


def test_native_index_rejects_mismatched_arrays(native):
    with pytest.raises(native.Error, match="sites must be an \\(n, 2\\) array"):
        native.GaitLibraryIndex([0, 1], [[0.5, 0.1]], [[1.0], [2.0]])
    with pytest.raises(native.Error, match="id already used"):
        native.GaitLibraryIndex([0, 0], [[0.5, 0.1], [0.6, 0.1]], [[1.0], [2.0]])
    index = native.GaitLibraryIndex([0, 1, 2], [[0, 0], [1, 0], [0, 1]], [[0.0], [1.0], [2.0]])
    with pytest.raises(native.Error, match="unknown interpolation method"):
        index.query(0.2, 0.2, "cubic")
    values, distance, flags = index.query_path(np.array([[0.25, 0.25], [0.5, -1.0]]))
    assert values[:, 0] == pytest.approx([0.75, 0.5])
    assert distance == pytest.approx([0.0, 1.0])
    assert flags[1] & 1 and not flags[0] & 1


def test_path_queries_match_single_queries_with_and_without_a_cursor(native, lf, library_doc):
    library = lf.validate_library(library_doc, "lib.json")
    t = np.linspace(0.0, 1.0, 60)
    points = np.column_stack([0.55 + 0.5 * t, 0.10 + 0.05 * np.sin(9.0 * t)])  # Leaves the hull.
    for method in ("barycentric", "natural"):
        values, distance, flags = library.query_path(points, method)
        cursor = native.LibraryQueryCursor()
        for k, (x, y) in enumerate(points):
            single = library.query(x, y, method)
            hinted = library.index.query(x, y, method, cursor)
            assert values[k] == pytest.approx(np.array([single["parameters"][n] for n in library.parameter_names]),
                                              abs=1e-12)
            assert list(hinted["values"]) == pytest.approx(single["values"], abs=1e-12)
            assert distance[k] == pytest.approx(single["hull_distance"], abs=1e-12)
            assert bool(flags[k] & 1) == single["outside_hull"]
        assert flags.any() and not (flags & 1).all()
