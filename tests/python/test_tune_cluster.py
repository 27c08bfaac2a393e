"""`walktune tune ... --scheduler` on a real Dask cluster on 127.0.0.1: a `dask scheduler` and two
`dask worker` processes, one of them killed while it tunes a cycle.

The six cycles come from two walks `walktune synth` makes on the project's CMU-like fixture skeleton,
so nothing outside the repository is needed. Every process the test starts is in its own process
group and is killed at the end, whatever happened; every wait is bounded.
"""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from conftest import ADDON_DIR, REPO_ROOT, TEST_DATA_DIR, cli_env, run_cli

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")

distributed = pytest.importorskip(
    "distributed", reason="Dask (python3-distributed) is not installed; scripts/setup.sh installs it")

SKELETON = os.path.join(TEST_DATA_DIR, "bvh", "skeletons", "cmu_like.bvh")
# Enough evaluations that a cycle takes a second or two on one thread, so a worker is killed mid-task.
BUDGET = "6000"
START_TIMEOUT_S = 60
RUN_TIMEOUT_S = 150


def _synth_database(folder):
    # 3 synthesised cycles give 4 gait cycles (left and right), 2 give 2: six cycles in all.
    for name, cycles, length in (("walk_a.bvh", 3, 0.70), ("walk_b.bvh", 2, 0.60)):
        r = run_cli("synth", "--skeleton", SKELETON, "--cycles", str(cycles), "--set", "step_length_m=%g" % length,
                    "-o", str(folder / name))
        assert r.returncode == 0, r.stderr
    return folder


class Processes:
    """Processes started by the test, each leading its own process group, killed (group and all) by close()."""

    def __init__(self, log_dir):
        self.log_dir = log_dir
        self.procs = {}

    def start(self, name, argv, env=None):
        log = open(os.path.join(self.log_dir, name + ".log"), "wb")
        proc = subprocess.Popen(argv, cwd=REPO_ROOT, env=env, stdout=log, stderr=subprocess.STDOUT,
                                process_group=0)
        log.close()
        self.procs[name] = proc
        return proc

    def kill(self, name):
        proc = self.procs[name]
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.wait(timeout=30)

    def log(self, name):
        with open(os.path.join(self.log_dir, name + ".log"), "rb") as f:
            return f.read().decode("utf-8", "replace")

    def close(self):
        for name in list(self.procs):
            self.kill(name)


@pytest.fixture
def cluster(tmp_path):
    """A scheduler and two workers on 127.0.0.1 (ports chosen by the OS); yields (address, processes)."""
    logs = tmp_path / "logs"
    logs.mkdir()
    procs = Processes(str(logs))
    env = cli_env()  # Workers import walktune from this checkout.
    env["PYTHONPATH"] = ADDON_DIR + os.pathsep + env.get("PYTHONPATH", "")
    scheduler_file = str(tmp_path / "scheduler.json")
    try:
        procs.start("scheduler", [sys.executable, "-m", "dask", "scheduler", "--host", "127.0.0.1", "--port", "0",
                                  "--no-dashboard", "--scheduler-file", scheduler_file], env)
        deadline = time.monotonic() + START_TIMEOUT_S
        while not os.path.exists(scheduler_file):
            assert procs.procs["scheduler"].poll() is None, procs.log("scheduler")
            assert time.monotonic() < deadline, "no scheduler file after %d s:\n%s" % (START_TIMEOUT_S,
                                                                                      procs.log("scheduler"))
            time.sleep(0.1)
        time.sleep(0.2)  # The file is written in one go but may just have been created.
        with open(scheduler_file) as f:
            address = json.load(f)["address"]
        assert address.startswith("tcp://127.0.0.1:"), address
        for name in ("w0", "w1"):
            procs.start(name, [sys.executable, "-m", "dask", "worker", address, "--host", "127.0.0.1", "--nthreads",
                               "1", "--name", name, "--no-dashboard", "--local-directory",
                               str(tmp_path / name)], env)
        with distributed.Client(address, timeout=START_TIMEOUT_S, set_as_default=False) as client:
            client.wait_for_workers(2, timeout=START_TIMEOUT_S)
        yield address, procs
    finally:
        procs.close()


def _comparable(path):
    # Everything but the wall time and the thread count the run happened to use.
    with open(path) as f:
        doc = json.load(f)
    del doc["fit"]["seconds"], doc["fit"]["threads"]
    return doc


def _busy_worker(address, deadline):
    """Name of a worker that is tuning a cycle right now."""
    with distributed.Client(address, timeout=30, set_as_default=False) as client:
        while time.monotonic() < deadline:
            names = {a: w["name"] for a, w in client.scheduler_info()["workers"].items()}
            for worker, keys in client.processing().items():
                if any(str(k).startswith("walktune-cycle-") for k in keys) and worker in names:
                    return names[worker]
            time.sleep(0.05)
    raise AssertionError("no worker was tuning a cycle")


def test_cluster_tune_survives_a_killed_worker_and_matches_the_serial_run(tmp_path, cluster):
    from walktune.io import params_file

    address, procs = cluster
    mocap = tmp_path / "mocap"
    mocap.mkdir()
    _synth_database(mocap)
    serial, distributed_out = tmp_path / "serial", tmp_path / "cluster"
    r = run_cli("tune", str(mocap), "-o", str(serial), "--all-cycles", "--budget", BUDGET, "--quiet",
                timeout=RUN_TIMEOUT_S)
    assert r.returncode == 0, r.stderr
    names = sorted(os.listdir(serial))
    assert names == ["walk_a_cycle%d.json" % k for k in range(4)] + ["walk_b_cycle%d.json" % k for k in range(2)]

    argv = [sys.executable, "-m", "walktune", "tune", str(mocap), "-o", str(distributed_out), "--all-cycles",
            "--budget", BUDGET, "--threads", "1", "--scheduler", address, "--json"]
    run = subprocess.Popen(argv, cwd=REPO_ROOT, env=cli_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True, process_group=0)
    try:
        deadline = time.monotonic() + RUN_TIMEOUT_S
        # Wait until a cycle is done, so the run is under way, then kill a worker in the middle of one.
        while not (distributed_out.is_dir() and any(n.endswith(".json") for n in os.listdir(distributed_out))):
            assert run.poll() is None, run.communicate()
            assert time.monotonic() < deadline, "no cycle finished in %d s" % RUN_TIMEOUT_S
            time.sleep(0.05)
        victim = _busy_worker(address, deadline)
        done_at_kill = len([n for n in os.listdir(distributed_out) if n.endswith(".json")])
        procs.kill(victim)
        assert done_at_kill < 6, "the run finished before a worker could be killed"
        out, err = run.communicate(timeout=max(1.0, deadline - time.monotonic()))
    finally:
        if run.poll() is None:
            os.killpg(run.pid, signal.SIGKILL)
            run.wait(timeout=30)
    assert run.returncode == 0, err
    report = json.loads(out)
    assert len(report["cycles"]) == 6 and report["kept"] == []
    assert "scheduler at %s" % address in report["runner"]

    # All six present, valid through the parameter-set loader, and the serial run's parameters.
    assert sorted(n for n in os.listdir(distributed_out) if not n.startswith(".")) == names
    assert not [n for n in os.listdir(distributed_out) if n.startswith(".")], "temporary files left behind"
    for name in names:
        params_file.read_params(str(distributed_out / name))
        assert _comparable(str(distributed_out / name)) == _comparable(str(serial / name)), name

    # The killed worker is gone for the scheduler too: its cycle was tuned again on the other one.
    with distributed.Client(address, timeout=30, set_as_default=False) as client:
        assert [w["name"] for w in client.scheduler_info()["workers"].values()] == \
            ["w1" if victim == "w0" else "w0"]

    # A second run finds every cycle finished and tunes nothing (on the one worker left).
    before = {n: (distributed_out / n).read_bytes() for n in names}
    stamps = {n: os.stat(distributed_out / n).st_mtime_ns for n in names}
    again = run_cli("tune", str(mocap), "-o", str(distributed_out), "--all-cycles", "--budget", BUDGET,
                    "--scheduler", address, "--json", timeout=RUN_TIMEOUT_S)
    assert again.returncode == 0, again.stderr
    second = json.loads(again.stdout)
    assert second["cycles"] == [] and len(second["kept"]) == 6
    assert {n: (distributed_out / n).read_bytes() for n in names} == before
    assert {n: os.stat(distributed_out / n).st_mtime_ns for n in names} == stamps


@pytest.fixture
def cmu_clips():
    from conftest import shared_clip_path

    return [shared_clip_path("cmu_08_07_walk_exaggerated_stride.bvh"), shared_clip_path("cmu_07_01_walk.bvh")]


def test_cluster_tune_of_cmu_clips_matches_the_serial_run(tmp_path, cmu_clips, cluster):
    # The same on real takes (CMU skeletons in file units, sent to the workers as tasks). The clips
    # are looked up before the cluster starts, so the test skips at once without them.
    clips = cmu_clips
    address, _ = cluster
    serial, distributed_out = tmp_path / "serial", tmp_path / "cluster"
    for out, where in ((serial, []), (distributed_out, ["--scheduler", address])):
        r = run_cli("tune", *clips, "-o", str(out), "--all-cycles", "--budget", "1500", "--quiet", *where,
                    timeout=RUN_TIMEOUT_S)
        assert r.returncode == 0, r.stderr
    names = sorted(os.listdir(serial))
    assert len(names) == 5 and sorted(os.listdir(distributed_out)) == names
    for name in names:
        assert _comparable(str(distributed_out / name)) == _comparable(str(serial / name)), name


def test_an_unreachable_scheduler_is_a_clear_error(tmp_path):
    import socket

    mocap = tmp_path / "mocap"
    mocap.mkdir()
    _synth_database(mocap)
    # A port that was just free on 127.0.0.1: nothing listens there.
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    r = run_cli("tune", str(mocap), "-o", str(tmp_path / "out"), "--budget", "100",
                "--scheduler", "tcp://127.0.0.1:%d" % port, timeout=RUN_TIMEOUT_S)
    assert r.returncode == 2
    assert "--scheduler tcp://127.0.0.1:%d: cannot reach a Dask scheduler" % port in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert not [n for n in os.listdir(tmp_path / "out") if n.endswith(".json")]
