"""`walktune library build-default --workers N`: the same library as the serial build, tuned one cycle
per task on a local Dask cluster (synthesised clips on the project's fixture skeleton)."""

import json

import pytest

from conftest import run_cli, synth_walks

pytest.importorskip("distributed", reason="Dask (python3-distributed) is not installed; scripts/setup.sh installs it")

WALKS = [(0.55, 0.08), (0.70, 0.12), (0.85, 0.09)]


def _samples(path):
    doc = json.loads(path.read_text())
    for s in doc["samples"]:
        del s["fit"]["seconds"], s["fit"]["threads"]
    return doc


def test_build_default_on_a_local_cluster_equals_the_serial_build(tmp_path):
    mocap = tmp_path / "mocap"
    mocap.mkdir()
    synth_walks(mocap, {"walk_%g_%g.bvh" % (length, height): (length, height) for length, height in WALKS}, cycles=3)
    common = ["library", "build-default", "--mocap", str(mocap), "--budget", "500", "--max-cycles-per-clip", "2",
              "--max-mpjpe", "0.5", "--neighbour-pass"]
    serial, cluster = tmp_path / "serial.json", tmp_path / "cluster.json"
    r = run_cli(*common, "-o", str(serial), "--threads", "2", "--quiet")
    assert r.returncode == 0, r.stderr
    r = run_cli(*common, "-o", str(cluster), "--workers", "2", timeout=300)
    assert r.returncode == 0, r.stderr
    # Every cycle reported (first pass and second), the reference once, whatever order they finished in.
    assert r.stdout.count("second pass") == 6 and r.stdout.count(" kept") == 6
    a, b = _samples(serial), _samples(cluster)
    assert len(a["samples"]) == 6
    assert a == b
    assert {s["fit"]["start"] for s in b["samples"]} == {"neighbours"}  # Each sample's second pass kept.
    assert "tuned" in (tmp_path / "cluster.log.txt").read_text()
