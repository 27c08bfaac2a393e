"""bench/bench_library_loo.py's candidates (modes x warm-start options x held parameters) and the
held parameters of a build, on a tiny synthetic MoCap folder named like CMU takes (subjects 91 and
92), at a small budget so the whole comparison takes seconds."""

import os
import subprocess
import sys

import pytest

from conftest import REPO_ROOT, cli_env, run_cli, synth_walks

WALKS = {"cmu_91_01_walk.bvh": (0.55, 0.08), "cmu_91_02_walk.bvh": (0.70, 0.12), "cmu_92_01_walk.bvh": (0.85, 0.09)}
BENCH = os.path.join(REPO_ROOT, "bench", "bench_library_loo.py")


@pytest.fixture(scope="module")
def mocap(tmp_path_factory):
    return synth_walks(tmp_path_factory.mktemp("mocap"), WALKS)


def _bench(*args):
    return subprocess.run([sys.executable, BENCH, *args], cwd=REPO_ROOT, env=cli_env(), capture_output=True,
                          text=True, timeout=300)


def test_build_without_held_parameters_tunes_the_pelvis_lead(mocap):
    from walktune.library_build import default_build as db

    lead = db.held_values(["pelvis_lead"])["pelvis_lead"]
    tuner = db.Tuner()
    kwargs = dict(budget=300, threads=1, max_cycles_per_clip=2, max_mpjpe_m=0.5, tuner=tuner)
    held = db.build_default(str(mocap), **kwargs)
    assert {s["parameters"]["pelvis_lead"] for s in held["doc"]["samples"]} == {lead}
    tuned_before = tuner.tuned
    free = db.build_default(str(mocap), held_parameters=(), **kwargs)
    # Nothing of the held build is reused: the held parameters are part of every cycle's cache key.
    assert tuner.tuned == tuned_before + free["stats"]["tuned"] and tuner.reused == 0
    assert any(s["parameters"]["pelvis_lead"] != lead for s in free["doc"]["samples"])
    assert "held at their defaults: none" in db.format_log(free)
    with pytest.raises(ValueError, match="no_such_parameter: not in the native parameter table"):
        db.build_default(str(mocap), held_parameters=("no_such_parameter",), **kwargs)


def test_bench_compares_warm_options_and_held_parameters(mocap):
    r = _bench("--mocap", str(mocap), "--budget", "200", "--threads", "1", "--by", "subject",
               "--score-subjects", "91", "--modes", "reference", "--warm", "shipped",
               "initial_acceptance=0.3,initial_step=0.1", "--held", "shipped", "none")
    assert r.returncode == 0, r.stderr
    table = r.stdout[r.stdout.index("\ncandidate") + 1:]
    names = ["reference", "reference held none", "reference warm initial_acceptance=0.3,initial_step=0.1",
             "reference warm initial_acceptance=0.3,initial_step=0.1 held none"]
    rows = {line.split("  ")[0].strip(): line for line in table.splitlines()[1:5]}
    assert sorted(rows) == sorted(names)
    # Subject 91's two clips are left out together; each of its kept cycles is scored once per candidate.
    for line in rows.values():
        cycles = int(line.split("|")[0].split()[-2])
        assert cycles > 0
    compared = [line for line in r.stdout.splitlines() if "cycles, median difference" in line]
    assert len(compared) == 3 and all("lower on" in line for line in compared)


@pytest.mark.parametrize("args, message", [
    (["--warm", "initial_acceptance=2"], "--warm initial_acceptance=2: annealer options: initial_acceptance"),
    (["--warm", "no_such_option=1"], "unknown option 'no_such_option'"),
    (["--warm", "initial_step=fast"], "initial_step: expected a number, found 'fast'"),
    (["--held", "no_such_parameter"], "--held no_such_parameter: held parameter(s) no_such_parameter"),
])
def test_bench_refuses_bad_candidates_before_building(mocap, args, message):
    r = _bench("--mocap", str(mocap), "--modes", "reference", *args)
    assert r.returncode == 2 and message in r.stderr, r.stderr
