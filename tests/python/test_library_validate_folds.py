"""`walktune library validate --by clip|subject` on a small synthetic MoCap folder.

The walks are made by `walktune synth` on the project's CMU-like test skeleton and named like CMU takes
(subject 91 has three clips, subjects 92 and 93 one each), so the folds are real folds of the rule and the
test needs no shared clips; a small budget keeps it to seconds. cmu_91_03 walks at the middle of the
others' sites, so it stays the warm-start reference when another clip is left out.
"""

import json

import pytest

from conftest import run_cli, synth_walks

# File name -> (step length m, step height m); the sites span a quadrilateral.
WALKS = {"cmu_91_01_walk.bvh": (0.55, 0.08), "cmu_91_02_walk.bvh": (0.62, 0.13), "cmu_91_03_walk.bvh": (0.69, 0.105),
         "cmu_92_01_walk.bvh": (0.85, 0.09), "cmu_93_04_walk.bvh": (0.72, 0.11)}
BUDGET = "300"


@pytest.fixture(scope="module")
def mocap(tmp_path_factory):
    return synth_walks(tmp_path_factory.mktemp("mocap"), WALKS)


@pytest.fixture(scope="module")
def library(mocap, tmp_path_factory):
    out = tmp_path_factory.mktemp("lib") / "lib.json"
    r = run_cli("library", "build-default", "--mocap", str(mocap), "-o", str(out), "--budget", BUDGET,
                "--max-cycles-per-clip", "2", "--threads", "1", "--quiet")
    assert r.returncode == 0, r.stderr
    return out


def _validate(library, mocap, *extra):
    r = run_cli("library", "validate", str(library), "--mocap", str(mocap), "--threads", "1",
                "--max-cycles-per-clip", "2", "--json", *extra)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def test_subject_comes_from_the_cmu_file_name():
    from walktune.library_build.leave_one_out import subject_of

    assert subject_of("cmu_07_01_walk.bvh") == "07"
    assert subject_of("some/folder/143_17.bvh") == "143"
    with pytest.raises(ValueError, match="walk.bvh: cannot tell its subject"):
        subject_of("walk.bvh")


def test_leave_one_clip_out_rebuilds_each_fold_without_the_clip(library, mocap):
    report = _validate(library, mocap, "--by", "clip")
    doc = json.loads(library.read_text())
    # The full rebuild with the library's own settings is the library (same seed, same budget).
    rep = report["full"]["reproduces_library"]
    assert rep["same_cycles"] and rep["max_parameter_difference"] == 0.0
    assert report["settings"]["budget"] == int(BUDGET)
    assert [f["left_out"] for f in report["folds"]] == sorted(WALKS)
    cycles = report["cycles"]
    assert len(cycles) == len(doc["samples"])
    for c in cycles:
        # No sample of the left-out clip takes part in its answer or is its nearest sample.
        assert c["clip"] not in c["blend_clips"] and c["nearest_clip"] != c["clip"]
        for b in ("library", "mean", "nearest"):
            assert c[b + "_mpjpe_m"] > 0 and c[b + "_ratio"] == pytest.approx(c[b + "_mpjpe_m"] / c["own_mpjpe_m"])
    # Queried where the gait analysis measured the cycle, not at the tuned site.
    import walktune.native  # noqa: F401  (the module must load for the analysis below)
    from walktune.cli.common import load_clip
    from walktune.library_build.cycle_screen import screen_cycles
    from walktune.native import _native

    c = cycles[0]
    gait = _native.analyze_gait(load_clip(str(mocap / c["clip"])))
    record = next(r for r in screen_cycles(gait) if [r["start_frame"], r["end_frame"]] == c["cycle"])
    assert c["measured_site_m"] == pytest.approx([record["step_length_m"], record["step_height_m"]])
    s = report["summary"]
    assert s["cycles"] == len(cycles)
    for b in ("library", "mean", "nearest"):
        assert s["median_%s_ratio" % b] is not None
    # Every cycle a fold tunes is either annealed or handed back from the cache, and folds whose
    # reference did not change reuse the full rebuild's anneals instead of re-tuning them.
    folds = [f for f in report["folds"] if "skipped" not in f]
    assert all(f["tuned"] + f["reused"] == f["cycles_tuned"] for f in folds)
    same_reference = [f for f in folds if f["reference"] == report["full"]["reference"]]
    assert same_reference and all(f["reused"] > 0 for f in same_reference)


def test_leave_one_subject_out_keeps_a_subjects_clips_together(library, mocap):
    report = _validate(library, mocap, "--by", "subject")
    folds = {f["left_out"]: f for f in report["folds"]}
    assert sorted(folds) == ["91", "92", "93"]
    assert folds["91"]["clips"] == ["cmu_91_01_walk.bvh", "cmu_91_02_walk.bvh", "cmu_91_03_walk.bvh"]
    for c in report["cycles"]:
        assert not any(clip.startswith("cmu_%s_" % c["subject"]) for clip in c["blend_clips"])
    scored = _validate(library, mocap, "--by", "subject", "--score-subjects", "92,93")
    assert sorted(f["left_out"] for f in scored["folds"]) == ["92", "93"]
    assert {c["subject"] for c in scored["cycles"]} == {"92", "93"}


def test_text_report_and_progress(library, mocap):
    r = run_cli("library", "validate", str(library), "--mocap", str(mocap), "--by", "clip", "--threads", "1",
                "--budget", "200", "--max-cycles-per-clip", "2")
    assert r.returncode == 0, r.stderr
    assert "fold 1/5 without cmu_91_01_walk.bvh" in r.stdout
    assert "median ratio to the own set's MPJPE: library" in r.stdout and "nearest sample" in r.stdout


def test_fold_validation_refuses_bad_input(library, mocap, tmp_path):
    r = run_cli("library", "validate", str(library), "--by", "clip")
    assert r.returncode == 2 and "--mocap DIR" in r.stderr
    r = run_cli("library", "validate", str(library), "--mocap", str(mocap), "--budget", "0")
    assert r.returncode == 2 and "--budget" in r.stderr
    r = run_cli("library", "validate", str(library), "--mocap", str(mocap), "--score-subjects", "x")
    assert r.returncode == 2 and "--score-subjects" in r.stderr
    r = run_cli("library", "validate", str(library), "--mocap", str(mocap), "--score-subjects", "9")
    assert r.returncode == 2 and "no clip of subject(s) 9" in r.stderr and "91, 92, 93" in r.stderr
    empty = tmp_path / "empty"
    empty.mkdir()
    r = run_cli("library", "validate", str(library), "--mocap", str(empty))
    assert r.returncode == 2 and "holds no .bvh files" in r.stderr
    r = run_cli("library", "validate", str(library), "--by", "sample", "--budget", "10")
    assert r.returncode == 2 and "only with --by clip" in r.stderr
