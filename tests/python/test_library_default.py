"""The default library shipped with the add-on: it loads, validates, answers queries and meets the
leave-one-out acceptance (median LOO MPJPE <= 1.5 x median own MPJPE) when the CMU clips are at hand."""

import json
import os

import pytest

from conftest import ADDON_DIR, SHARED_MOCAP_DIR, SHARED_SKIP_MESSAGE, run_cli

DEFAULT_LIBRARY = os.path.join(ADDON_DIR, "walktune", "data", "default_library.json")
DEFAULT_LOG = os.path.join(ADDON_DIR, "walktune", "data", "default_library.log.txt")


@pytest.fixture(scope="module")
def library():
    from walktune.io import library_file as lf

    assert os.path.samefile(lf.default_library_path(), DEFAULT_LIBRARY)
    return lf.load_default_library()


def test_default_library_loads_and_is_a_triangulation_of_many_clips(library):
    assert library.index.shape == "triangulated"
    assert len(library.samples) >= 20
    assert len({s["provenance"]["clip"] for s in library.samples}) >= 10
    # Every sample was tuned by build-default: its start and budget are recorded with its fit.
    assert all(s["fit"]["start"] in ("defaults", "reference", "neighbours") for s in library.samples)


def test_default_library_log_lists_every_sample(library):
    with open(DEFAULT_LOG, encoding="utf-8") as f:
        log = f.read()
    assert "walktune library build-default" in log
    kept = [line for line in log.splitlines() if line.endswith(" kept")]
    assert len(kept) == len(library.samples)


def test_default_library_answers_queries_inside_and_outside(library):
    import numpy as np

    sites = np.array([[s["coordinates"]["step_length_rel"], s["coordinates"]["step_height_rel"]]
                      for s in library.samples])
    centre = np.median(sites, axis=0)
    answer = library.query(centre[0], centre[1])
    assert not answer["outside_hull"] and sum(answer["weights"]) == pytest.approx(1.0)
    assert answer["parameters"]["step_length"] == pytest.approx(centre[0])
    first = library.samples[0]
    at = library.query(first["coordinates"]["step_length_rel"], first["coordinates"]["step_height_rel"])
    assert list(at["sample_ids"]) == [first["id"]]
    far = library.query(3.0, 0.1, "natural")
    assert far["outside_hull"] and far["hull_distance"] > 1.0
    values, distance, flags = library.query_path(np.column_stack([np.linspace(0.6, 1.0, 9), np.full(9, 0.2)]))
    assert values.shape == (9, len(library.parameter_names)) and np.all(np.isfinite(values))


def test_default_library_query_cli_writes_a_parameter_set(tmp_path):
    out = tmp_path / "walk.json"
    r = run_cli("library", "query", DEFAULT_LIBRARY, "--step-length", "0.65", "--step-height", "0.14",
                "--leg-length", "0.85", "-o", str(out))
    assert r.returncode == 0, r.stderr
    assert json.loads(out.read_text())["format"] == "walktune.params"


def test_default_library_per_sample_leave_one_out_keeps_its_ratio(library):
    from walktune.library_build import leave_one_out

    if not os.path.isdir(SHARED_MOCAP_DIR):
        pytest.skip(SHARED_SKIP_MESSAGE)
    report = leave_one_out.validate(library, "barycentric", leave_one_out.make_clip_cache([SHARED_MOCAP_DIR], None))
    summary = report["summary"]
    assert summary["missing_clips"] == [] and summary["with_motion"] == len(library.samples)
    # Per-sample leave-one-out (the other cycles of the same take stay in, so it is the optimistic
    # figure; `library validate --by clip|subject` gives the honest one): a regression guard on the
    # shipped library, the ratio it had when it was built.
    assert summary["mpjpe_ratio"] <= 1.5, summary
    # Each own set re-measured is the fit the build recorded (same objective, same cycle).
    fits = {s["id"]: s["fit"]["mpjpe_m"] for s in library.samples}
    assert all(r["own_mpjpe_m"] == pytest.approx(fits[r["id"]], rel=1e-6) for r in report["samples"])


def test_default_library_validates_without_the_clips(library):
    from walktune.library_build import leave_one_out

    summary = leave_one_out.validate(library, "natural", None)["summary"]
    assert summary["held_out"] == len(library.samples) and 0 < summary["median_param_error"] < 1
