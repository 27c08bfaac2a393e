"""`walktune tune CLIPS_OR_DIRS... -o OUTDIR`: one file per cycle, resumable, and Ctrl-C keeping what
finished - run in this process and on a local Dask cluster (--workers).

The clips are synthesised on the project's CMU-like fixture skeleton, so nothing outside the
repository is needed.
"""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from conftest import REPO_ROOT, TEST_DATA_DIR, cli_env, foreground_sigint, run_cli

SKELETON = os.path.join(TEST_DATA_DIR, "bvh", "skeletons", "cmu_like.bvh")
BUDGET = "800"
NAMES = ["walk_a_cycle%d.json" % k for k in range(4)] + ["walk_b_cycle%d.json" % k for k in range(2)]


@pytest.fixture(scope="module")
def mocap(tmp_path_factory):
    folder = tmp_path_factory.mktemp("mocap")
    for name, cycles, length in (("walk_a.bvh", 3, 0.70), ("walk_b.bvh", 2, 0.60)):
        r = run_cli("synth", "--skeleton", SKELETON, "--cycles", str(cycles), "--set", "step_length_m=%g" % length,
                    "-o", str(folder / name))
        assert r.returncode == 0, r.stderr
    return folder


@pytest.fixture(scope="module")
def tuned(mocap, tmp_path_factory):
    out = tmp_path_factory.mktemp("tuned") / "params"
    r = run_cli("tune", str(mocap), "-o", str(out), "--all-cycles", "--budget", BUDGET, "--json")
    assert r.returncode == 0, r.stderr
    return out, json.loads(r.stdout)


def _comparable(path):
    with open(path) as f:
        doc = json.load(f)
    del doc["fit"]["seconds"], doc["fit"]["threads"]
    return doc


def _outputs(folder):
    return sorted(os.listdir(folder))


def test_a_folder_tunes_every_cycle_of_every_clip_into_stably_named_files(mocap, tuned):
    from walktune.io import params_file

    out, report = tuned
    assert _outputs(out) == NAMES
    assert [(os.path.basename(c["clip"]), c["cycle"]) for c in report["cycles"]] == \
        [("walk_a.bvh", k) for k in range(4)] + [("walk_b.bvh", k) for k in range(2)]
    for name in NAMES:
        doc = params_file.read_params(str(out / name))
        assert doc["provenance"]["clip"] == name.split("_cycle")[0] + ".bvh"
        assert doc["fit"]["evaluations"] == int(BUDGET)
    # Files given one by one tune the same cycles to the same parameters as their folder.
    single = out.parent / "by_file"
    r = run_cli("tune", str(mocap / "walk_b.bvh"), str(mocap / "walk_a.bvh"), "-o", str(single), "--all-cycles",
                "--budget", BUDGET, "--threads", "1", "--quiet")
    assert r.returncode == 0, r.stderr
    assert _outputs(single) == NAMES
    for name in NAMES:
        assert _comparable(str(single / name)) == _comparable(str(out / name))


def test_a_rerun_keeps_finished_files_and_redoes_corrupt_partial_or_foreign_ones(mocap, tuned, tmp_path):
    import shutil

    out = tmp_path / "params"
    shutil.copytree(tuned[0], out)
    reference = {n: _comparable(str(out / n)) for n in NAMES}
    (out / NAMES[0]).write_text((out / NAMES[0]).read_text()[:200])  # Cut short.
    (out / NAMES[1]).write_text("{not json")
    shutil.copy(out / NAMES[4], out / NAMES[5])  # Another cycle's valid file.
    doc = json.loads((out / NAMES[2]).read_text())
    doc["fit"]["seed"] = 99  # Another seed's.
    (out / NAMES[2]).write_text(json.dumps(doc))
    untouched = {n: os.stat(out / n).st_mtime_ns for n in (NAMES[3], NAMES[4])}
    r = run_cli("tune", str(mocap), "-o", str(out), "--all-cycles", "--budget", BUDGET, "--json")
    assert r.returncode == 0, r.stderr
    report = json.loads(r.stdout)
    redone = sorted(os.path.basename(c["output"]) for c in report["cycles"])
    assert redone == sorted([NAMES[0], NAMES[1], NAMES[2], NAMES[5]])
    assert sorted(os.path.basename(k["output"]) for k in report["kept"]) == [NAMES[3], NAMES[4]]
    assert {n: os.stat(out / n).st_mtime_ns for n in (NAMES[3], NAMES[4])} == untouched
    assert {n: _comparable(str(out / n)) for n in NAMES} == reference
    # The text report says why a cycle was redone.
    (out / NAMES[0]).write_text("")
    text = run_cli("tune", str(mocap), "-o", str(out), "--all-cycles", "--budget", BUDGET, "--quiet")
    assert text.returncode == 0, text.stderr
    assert "kept %s" % (out / NAMES[1]) in text.stdout
    assert "%s (redone: not a valid parameter set" % (out / NAMES[0]) in text.stdout


@pytest.mark.parametrize("where", [[], ["--workers", "2"]], ids=["serial", "local_cluster"])
def test_ctrl_c_keeps_the_finished_cycles_and_a_rerun_tunes_the_rest(mocap, tuned, tmp_path, where):
    if where:
        pytest.importorskip("distributed", reason="Dask (python3-distributed) is not installed; "
                                                  "scripts/setup.sh installs it")
    out = tmp_path / "params"
    budget = "40000"  # About half a second a cycle: Ctrl-C comes while cycles are still running.
    proc = subprocess.Popen([sys.executable, "-m", "walktune", "tune", str(mocap), "-o", str(out), "--all-cycles",
                             "--budget", budget, "--threads", "1"] + where,
                            cwd=REPO_ROOT, env=cli_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            process_group=0, preexec_fn=foreground_sigint)
    try:
        deadline = time.monotonic() + 120
        while not (out.is_dir() and any(n.endswith(".json") for n in os.listdir(out))):
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < deadline, "no cycle finished in 120 s"
            time.sleep(0.05)
        # The terminal's Ctrl-C goes to the whole foreground process group.
        os.killpg(proc.pid, signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=30)
    assert proc.returncode == 130, stderr
    assert "interrupted;" in stderr and "run the command again" in stderr, stderr
    from walktune.io import params_file

    finished = [n for n in _outputs(out) if not n.startswith(".")]
    assert not [n for n in _outputs(out) if n.startswith(".")], "temporary files left behind"
    assert 1 <= len(finished) < 6
    for name in finished:
        assert params_file.read_params(str(out / name))["fit"]["evaluations"] == int(budget)
    # The re-run (short budget would not match: same settings) tunes exactly the missing cycles.
    r = run_cli("tune", str(mocap), "-o", str(out), "--all-cycles", "--budget", budget, "--threads", "2", "--json",
                timeout=300)
    assert r.returncode == 0, r.stderr
    report = json.loads(r.stdout)
    assert sorted(os.path.basename(k["output"]) for k in report["kept"]) == sorted(finished)
    assert sorted(os.path.basename(c["output"]) for c in report["cycles"]) == sorted(set(NAMES) - set(finished))
    assert _outputs(out) == NAMES


def test_folder_mode_input_errors_are_one_line_with_exit_2(mocap, tmp_path):
    cases = [
        (["tune", str(mocap), "-o", str(tmp_path / "p.json")], "with several clips or a folder give an output folder"),
        (["tune", str(tmp_path / "missing.bvh"), "-o", str(tmp_path / "o")], "missing.bvh"),
        (["tune", str(tmp_path), "-o", str(tmp_path / "o")], "the folder holds no .bvh files"),
        (["tune", str(mocap), "-o", str(tmp_path / "no" / "such" / "o")], "does not exist"),
        (["tune", str(mocap), "-o", str(tmp_path / "o"), "--workers", "0"], "--workers: 0 must be at least 1"),
    ]
    for argv, needle in cases:
        r = run_cli(*argv)
        assert r.returncode == 2, (argv, r.stderr)
        assert needle in r.stderr, (argv, r.stderr)
        assert len(r.stderr.strip().splitlines()) == 1, r.stderr
    r = run_cli("tune", str(mocap), "-o", str(tmp_path / "o"), "--workers", "2", "--scheduler", "tcp://127.0.0.1:1")
    assert r.returncode == 2 and "not allowed with argument" in r.stderr
    # Two clips of the same name in different folders would collide in the output folder.
    other = tmp_path / "other"
    other.mkdir()
    (other / "walk_a.bvh").write_bytes((mocap / "walk_a.bvh").read_bytes())
    r = run_cli("tune", str(mocap), str(other), "-o", str(tmp_path / "o"))
    assert r.returncode == 2 and "two clips named walk_a" in r.stderr, r.stderr


def test_a_worker_with_another_build_refuses_the_task(mocap, native):
    from walktune.cli.common import CliError
    from walktune.cluster.cycle_task import ClipText, make_task, run_cycle_task

    clip = ClipText.from_file(str(mocap / "walk_b.bvh"))
    task = make_task(0, seed=1, chains=4, budget=50, frames_per_cycle=60, threads=1)
    assert run_cycle_task(clip, task)["doc"]["fit"]["evaluations"] == 50
    task["software"] = "walktune 0.0.1, parameter table 000000000000"
    with pytest.raises(CliError, match="runs walktune .* the client walktune 0.0.1"):
        run_cycle_task(clip, task)
    with pytest.raises(ValueError, match="chains must be fixed"):
        make_task(0, seed=1, chains=0, budget=50, frames_per_cycle=60)
