"""The tune, eval and plot-fit commands, end to end on a shared CMU clip (skipped without them)."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from conftest import REPO_ROOT, cli_env, foreground_sigint, run_cli, shared_clip_path

# Few evaluations: these tests check the plumbing and determinism, not the fit quality.
BUDGET = "1500"


def load(path):
    with open(path) as f:
        return json.load(f)


def test_tune_writes_a_valid_parameter_set_and_is_deterministic(tmp_path, shared_walk):
    from walktune.io import params_file

    a, b = str(tmp_path / "a.json"), str(tmp_path / "b.json")
    for out, threads in ((a, "1"), (b, "2")):
        r = run_cli("tune", shared_walk, "-o", out, "--seed", "7", "--budget", BUDGET, "--threads", threads,
                    "--quiet")
        assert r.returncode == 0, r.stderr
        assert "MPJPE" in r.stdout
    doc_a, doc_b = params_file.read_params(a), params_file.read_params(b)
    # Same seed: the same parameters bit for bit, whatever the thread count (only timing differs).
    assert doc_a["parameters"] == doc_b["parameters"]
    assert doc_a["fit"]["objective"] == doc_b["fit"]["objective"]
    assert doc_a["fit"]["evaluations"] == int(BUDGET)
    assert doc_a["provenance"]["clip"] == "cmu_02_01_walk.bvh"
    assert doc_a["provenance"]["cycle_end_frame"] > doc_a["provenance"]["cycle_start_frame"]
    assert 0 < doc_a["fit"]["mpjpe_m"] <= doc_a["fit"]["max_joint_error_m"]
    # The coordinates are the cycle's step length and height as the gait analysis measured them.
    from walktune.cli.common import load_clip
    from walktune.native import _native

    fit = _native.prepare_clip_fit(load_clip(shared_walk))
    cycle = next(i for i, c in enumerate(fit.cycles) if c["start_frame"] == doc_a["provenance"]["cycle_start_frame"])
    info = _native.make_cycle_objective(fit, cycle).target_info
    assert doc_a["coordinates"] == {"step_length_m": info["step_length_m"], "step_height_m": info["step_height_m"]}
    # Another seed explores differently.
    c = str(tmp_path / "c.json")
    assert run_cli("tune", shared_walk, "-o", c, "--seed", "8", "--budget", BUDGET, "--quiet").returncode == 0
    assert params_file.read_params(c)["parameters"] != doc_a["parameters"]


def test_eval_reports_the_fit_of_a_tuned_set_better_than_the_defaults(tmp_path, shared_walk):
    out = str(tmp_path / "p.json")
    assert run_cli("tune", shared_walk, "-o", out, "--budget", BUDGET, "--quiet").returncode == 0
    r = run_cli("eval", out, shared_walk, "--json")
    assert r.returncode == 0, r.stderr
    report = json.loads(r.stdout)
    tuned = load(out)
    # eval finds the cycle the file was tuned on from its provenance and measures the same fit.
    assert report["cycle"]["start_frame"] == tuned["provenance"]["cycle_start_frame"]
    assert report["fit"]["mpjpe_m"] == pytest.approx(tuned["fit"]["mpjpe_m"], rel=1e-6)
    assert report["fit"]["mpjpe_m"] < report["defaults"]["mpjpe_m"]
    text = run_cli("eval", out, shared_walk)
    assert text.returncode == 0 and "worst joint" in text.stdout


def test_all_cycles_writes_one_file_per_cycle(tmp_path):
    clip = shared_clip_path("cmu_08_07_walk_exaggerated_stride.bvh")
    out = str(tmp_path / "walk.json")
    r = run_cli("tune", clip, "-o", out, "--all-cycles", "--budget", "600", "--quiet")
    assert r.returncode == 0, r.stderr
    files = sorted(f for f in os.listdir(tmp_path) if f.startswith("walk_cycle"))
    assert files and files[0] == "walk_cycle0.json"
    starts = [load(str(tmp_path / f))["provenance"]["cycle_start_frame"] for f in files]
    assert len(set(starts)) == len(files)


def test_plot_fit_writes_an_image(tmp_path, shared_walk):
    pytest.importorskip("matplotlib")
    out = str(tmp_path / "p.json")
    assert run_cli("tune", shared_walk, "-o", out, "--budget", BUDGET, "--quiet").returncode == 0
    png = str(tmp_path / "fit.png")
    r = run_cli("plot-fit", out, shared_walk, "-o", png)
    assert r.returncode == 0, r.stderr
    with open(png, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    assert "RMS error" in r.stdout


@pytest.mark.parametrize("args, message", [
    (["--cycle", "99"], "no cycle 99"),
    (["--budget", "0"], "--budget"),
    (["--threads", "0"], "--threads"),
    (["--frames-per-cycle", "7"], "--frames-per-cycle"),
    (["--time-limit", "-1"], "--time-limit"),
])
def test_tune_rejects_bad_options_with_one_line(tmp_path, shared_walk, args, message):
    r = run_cli("tune", shared_walk, "-o", str(tmp_path / "x.json"), *args)
    assert r.returncode == 2
    assert message in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1, r.stderr


def test_tune_rejects_a_bad_init_file(tmp_path, shared_walk):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"format": "walktune.params", "version": 1, "parameters": {"step_length": 1.0}}))
    r = run_cli("tune", shared_walk, "-o", str(tmp_path / "x.json"), "--init", str(bad))
    assert r.returncode == 2
    assert "bad.json" in r.stderr


def test_tune_from_init_starts_where_the_file_is(tmp_path, shared_walk):
    first = str(tmp_path / "first.json")
    assert run_cli("tune", shared_walk, "-o", first, "--budget", BUDGET, "--quiet").returncode == 0
    second = str(tmp_path / "second.json")
    r = run_cli("tune", shared_walk, "-o", second, "--budget", "300", "--init", first, "--quiet")
    assert r.returncode == 0, r.stderr
    # Continuing from a tuned set never ends worse than where it started.
    assert load(second)["fit"]["objective"] <= load(first)["fit"]["objective"] * (1 + 1e-12)


def test_ctrl_c_writes_the_best_so_far(tmp_path, shared_walk):
    out = str(tmp_path / "p.json")
    proc = subprocess.Popen([sys.executable, "-m", "walktune", "tune", shared_walk, "-o", out, "--budget",
                             "100000000"], cwd=REPO_ROOT, env=cli_env(), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True,
                            preexec_fn=foreground_sigint)
    time.sleep(6.0)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert "interrupted" in stderr and "best" in stderr
    from walktune.io import params_file

    doc = params_file.read_params(out)
    assert 0 < doc["fit"]["evaluations"] < 100000000
