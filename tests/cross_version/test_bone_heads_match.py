"""The same stepping-stone bake on every Blender version gives the same evaluated bone heads.

Run after each version's Blender suite has written its file (tests/blender/test_cross_version_bake.py)
into $WALKTUNE_CROSS_VERSION_DIR; $WALKTUNE_CROSS_VERSIONS lists the versions that must be there
("3.4 4.5 5.0"). scripts/test.sh sets both and runs this last:

    WALKTUNE_CROSS_VERSION_DIR=build/cross_version WALKTUNE_CROSS_VERSIONS="3.4 4.5 5.0" \\
        /usr/bin/python3 -m pytest tests/cross_version -q

A version without its file fails the comparison, so it cannot pass on fewer versions than asked for.
"""

import itertools
import json
import os

import numpy as np
import pytest

TOLERANCE_M = 1e-5
RIG_KINDS = ("bvh_import", "rigify_metarig", "rigify_generated")


def _setting(name):
    value = os.environ.get(name, "").strip()
    if not value:
        pytest.fail("$%s is not set; scripts/test.sh sets it after running every version's Blender suite" % name)
    return value


@pytest.fixture(scope="module")
def runs():
    folder = _setting("WALKTUNE_CROSS_VERSION_DIR")
    versions = _setting("WALKTUNE_CROSS_VERSIONS").split()
    if len(versions) < 2:
        pytest.fail("$WALKTUNE_CROSS_VERSIONS lists %r: a comparison needs two versions or more" % versions)
    out = {}
    for version in versions:
        path = os.path.join(folder, "bone_heads_%s.json" % version)
        if not os.path.isfile(path):
            pytest.fail("Blender %s wrote no bone heads (%s is missing): its suite did not run the "
                        "cross-version bake or it failed" % (version, path))
        with open(path) as f:
            document = json.load(f)
        if document.get("format") != "walktune.cross_version_heads":
            pytest.fail("%s: not a walktune.cross_version_heads file" % path)
        out[version] = document
    return out


@pytest.mark.parametrize("kind", RIG_KINDS)
def test_every_version_bakes_the_same_bone_heads(runs, kind):
    worst = []
    for (a, run_a), (b, run_b) in itertools.combinations(runs.items(), 2):
        rig_a, rig_b = run_a["rigs"].get(kind), run_b["rigs"].get(kind)
        assert rig_a is not None and rig_b is not None, "%s is missing on %s" % (kind, a if rig_a is None else b)
        assert rig_a["bones"] == rig_b["bones"], "%s: the walked bones differ between %s and %s" % (kind, a, b)
        assert rig_a["frames"] == rig_b["frames"], "%s: the baked frames differ between %s and %s" % (kind, a, b)
        heads_a, heads_b = np.array(rig_a["heads"]), np.array(rig_b["heads"])
        assert heads_a.shape == heads_b.shape == (len(rig_a["frames"]), len(rig_a["bones"]), 3)
        error = np.abs(heads_a - heads_b).max()
        frame, bone, _ = np.unravel_index(np.abs(heads_a - heads_b).argmax(), heads_a.shape)
        worst.append((error, a, b, rig_a["bones"][bone], rig_a["frames"][frame]))
    error, a, b, bone, frame = max(worst)
    print("%s: largest bone-head difference %.3g m (%s vs %s, %s on frame %d), over %d versions" % (
        kind, error, a, b, bone, frame, len(runs)))
    assert error <= TOLERANCE_M, "%s: %s's head differs by %.3g m between Blender %s and %s on frame %d" % (
        kind, bone, error, a, b, frame)


@pytest.mark.parametrize("kind", RIG_KINDS)
def test_feet_are_on_their_footprints_on_every_version(runs, kind):
    for version, run in runs.items():
        assert run["rigs"][kind]["planted_distance_m"] <= 1e-3, (version, kind)
