"""Shared set-up for the bpy-free Python tests (run: /usr/bin/python3 -m pytest tests/python).

Puts addon/ on sys.path so ``import walktune`` finds the package in this checkout, and gives fixtures
for the project's own test data, the shared CMU clips (tests skip when they are absent) and a helper
that runs the CLI as a subprocess.
"""

import os
import subprocess
import sys

import pytest

REPO_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ADDON_DIR = os.path.join(REPO_ROOT, "addon")
TEST_DATA_DIR = os.path.join(REPO_ROOT, "tests", "data")
CLI_FIXTURES = os.path.join(TEST_DATA_DIR, "bvh", "cli")
# The shared CMU clips live beside the checkout; users' clones do not have them.
SHARED_MOCAP_DIR = os.path.normpath(os.path.join(REPO_ROOT, "..", "shared", "mocap"))
SHARED_SKIP_MESSAGE = ("shared MoCap folder not found (expected ../shared/mocap beside the checkout); "
                       "skipping a test that needs the CMU clips")

if ADDON_DIR not in sys.path:
    sys.path.insert(0, ADDON_DIR)
# tests/ itself, for the reference math shared with the Blender-side tests (pose_reference.py).
TESTS_DIR = os.path.join(REPO_ROOT, "tests")
if TESTS_DIR not in sys.path:
    sys.path.append(TESTS_DIR)


def fixture_path(*parts):
    return os.path.join(CLI_FIXTURES, *parts)


@pytest.fixture(scope="session")
def native():
    """The compiled core; a clear failure (not a skip) when it is missing or built for another Python."""
    try:
        from walktune.native import _native
    except ImportError as exc:
        pytest.fail("walktune._native cannot be imported: %s" % exc, pytrace=False)
    return _native


def shared_clip_path(name):
    path = os.path.join(SHARED_MOCAP_DIR, name)
    if not os.path.isdir(SHARED_MOCAP_DIR):
        pytest.skip(SHARED_SKIP_MESSAGE)
    if not os.path.isfile(path):
        pytest.skip("shared clip %s is not in ../shared/mocap" % name)
    return path


@pytest.fixture
def shared_walk():
    """Path of one plain CMU walk (subject 2, trial 1)."""
    return shared_clip_path("cmu_02_01_walk.bvh")


def cli_env():
    env = dict(os.environ)
    env["PYTHONPATH"] = ADDON_DIR + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    env.pop("WALKTUNE_DEBUG", None)
    return env


def foreground_sigint():
    """preexec_fn of a CLI child a test interrupts with SIGINT. A runner started in the background
    inherits SIGINT ignored, and so would the child: Python then installs no KeyboardInterrupt handler
    and the child never stops. The CLI keeps an inherited SIG_IGN on purpose (a background job is meant
    to be immune to the terminal's Ctrl-C), so the child gets SIGINT's default disposition, as a shell
    gives a foreground command."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)


CMU_LIKE_SKELETON = os.path.join(TEST_DATA_DIR, "bvh", "skeletons", "cmu_like.bvh")


def synth_walks(folder, walks, cycles=4):
    """A MoCap folder of walks `walktune synth` makes on the CMU-like fixture skeleton: ``walks`` maps
    a file name to its (step length m, step height m). Returns the folder."""
    for name, (length, height) in walks.items():
        r = run_cli("synth", "--skeleton", CMU_LIKE_SKELETON, "--cycles", str(cycles), "--set",
                    "step_length_m=%g" % length, "--set", "step_height_m=%g" % height, "-o", str(folder / name))
        assert r.returncode == 0, r.stderr
    return folder


def foot_tracks(positions, roles):
    """{"L"|"R": {"ankle"|"toe": (F, 3) track}} of a walk's (F, J, 3) joint positions, as
    walktune.walk_checks.measure and measure_terrain take them; roles: _native.map_roles's result."""
    return {foot: {joint: positions[:, roles[side][joint]] for joint in ("ankle", "toe")}
            for foot, side in (("L", "left"), ("R", "right"))}


def run_cli(*args, timeout=120):
    """Runs ``python3 -m walktune ARGS`` (the interpreter running the tests) from the repository root."""
    return subprocess.run([sys.executable, "-m", "walktune", *args], cwd=REPO_ROOT, env=cli_env(),
                          capture_output=True, text=True, timeout=timeout)


def run_python(code, timeout=120):
    """Runs a snippet in a fresh interpreter with addon/ on the path."""
    return subprocess.run([sys.executable, "-c", code], cwd=REPO_ROOT, env=cli_env(), capture_output=True,
                          text=True, timeout=timeout)
