"""The CLI framework: command discovery, one-line errors with exit code 2, and interruption."""

import importlib.abc
import importlib.machinery
import json
import math
import sys

import numpy as np
import pytest

from conftest import fixture_path, run_cli


def _assert_one_line_error(result, command, *fragments):
    assert result.returncode == 2, result
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("walktune %s: error: " % command), lines[0]
    assert "Traceback" not in result.stderr
    for fragment in fragments:
        assert fragment in lines[0]
    assert result.stdout == ""


def test_help_lists_inspect():
    result = run_cli("--help")
    assert result.returncode == 0
    assert "inspect" in result.stdout


def test_no_command_is_a_usage_error():
    result = run_cli()
    assert result.returncode == 2
    assert "usage: walktune" in result.stderr


def test_unknown_command_is_a_usage_error():
    result = run_cli("frobnicate")
    assert result.returncode == 2
    assert "invalid choice" in result.stderr


def test_malformed_file_gives_one_line_and_exit_2():
    path = fixture_path("short_frame.bvh")
    _assert_one_line_error(run_cli("inspect", path), "inspect", "short_frame.bvh")


def test_missing_file_gives_one_line_and_exit_2(tmp_path):
    missing = str(tmp_path / "absent.bvh")
    _assert_one_line_error(run_cli("inspect", missing), "inspect", missing, "No such file")


def test_undetectable_unit_says_to_pass_unit_scale():
    _assert_one_line_error(run_cli("inspect", fixture_path("two_joints.bvh")), "inspect", "--unit-scale")


def test_unknown_preset_is_an_error():
    result = run_cli("inspect", fixture_path("two_joints.bvh"), "--unit-scale", "cm", "--preset", "nope")
    _assert_one_line_error(result, "inspect", "nope")


def test_bad_unit_scale_is_a_usage_error():
    result = run_cli("inspect", fixture_path("two_joints.bvh"), "--unit-scale", "furlongs")
    assert result.returncode == 2
    assert "--unit-scale" in result.stderr and "Traceback" not in result.stderr


def test_negative_axis_value_with_a_space():
    result = run_cli("inspect", fixture_path("two_joints.bvh"), "--unit-scale", "0.001",
                     "--axis-forward", "-Z", "--axis-up", "Y", "--json")
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    assert report["unit_scale"] == 0.001 and report["unit_detected"] is False


def test_inspect_without_legs_reports_the_missing_roles():
    result = run_cli("inspect", fixture_path("two_joints.bvh"), "--unit-scale", "cm", "--json")
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    assert report["joints"] == {"count": 2, "names": ["Hips", "Chest"]}
    assert report["frames"] == 3
    # Without legs the standing pose is the trunk's mean posture over the frames (docs/foundation.md):
    # Hips upright, then turned 90 degrees about file Z, then upright with the Chest 30 degrees about X.
    # The mean rotations put the 40 m Chest and its 10 m end site at these heights along Y (up).
    from walktune.rotations import quaternion_rotate

    c45, s45 = math.cos(math.pi / 4), math.sin(math.pi / 4)
    c15, s15 = math.cos(math.pi / 12), math.sin(math.pi / 12)
    hips = np.array([2.0 + c45, 0.0, 0.0, s45])
    chest = np.array([1.0 + c45 + c15, s15, 0.0, s45])
    chest_y = quaternion_rotate(hips / np.linalg.norm(hips), np.array([0.0, 40.0, 0.0]))[1]
    end_y = chest_y + quaternion_rotate(chest / np.linalg.norm(chest), np.array([0.0, 10.0, 0.0]))[1]
    assert report["axis_up"] == "Y"
    assert report["height_m"] == pytest.approx(max(0.0, chest_y, end_y) - min(0.0, chest_y, end_y), rel=1e-9)
    assert report["roles"]["complete"] is False and report["roles"]["missing"]
    assert report["gait_error"] and report["steps"] == [] and report["cycles"] == []
    plain = run_cli("inspect", fixture_path("two_joints.bvh"), "--unit-scale", "cm")
    assert plain.returncode == 0, plain.stderr
    assert "gait: not analysed" in plain.stdout and "missing roles" in plain.stdout


# In-process tests of main(): fake command modules are served by a meta-path finder, so the source
# tree is not touched.

class _FakeCommands(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    def __init__(self, modules):
        self.modules = modules  # name -> callable(module) that fills it, or an exception to raise

    def find_spec(self, fullname, path=None, target=None):
        if fullname in self.modules:
            return importlib.machinery.ModuleSpec(fullname, self)
        return None

    def create_module(self, spec):
        return None

    def exec_module(self, module):
        action = self.modules[module.__name__]
        if isinstance(action, BaseException):
            raise action
        action(module)


def _command(raising):
    def fill(module):
        def run(args):
            if raising is not None:
                raise raising
            print("ran with %s" % args.value)
            return 0

        def register(subparsers):
            parser = subparsers.add_parser("fake", prog="walktune fake")
            parser.add_argument("value")
            parser.set_defaults(func=run)

        module.register = register

    return fill


@pytest.fixture
def fake_commands(monkeypatch):
    from walktune.cli import main as cli_main

    def install(action, names=("fake",)):
        finder = _FakeCommands({"walktune.cli.cmd_" + n: action for n in names})
        monkeypatch.setattr(sys, "meta_path", [finder] + sys.meta_path)
        for n in names:
            monkeypatch.delitem(sys.modules, "walktune.cli.cmd_" + n, raising=False)
        monkeypatch.setattr(cli_main, "COMMANDS", ["absent_command_xyz"] + list(names))
        return cli_main

    return install


def test_missing_command_modules_are_skipped_and_found_ones_run(fake_commands, capsys):
    cli_main = fake_commands(_command(None))
    assert cli_main.main(["fake", "42"]) == 0
    assert capsys.readouterr().out == "ran with 42\n"


def test_a_command_module_that_fails_to_import_is_an_error(fake_commands):
    cli_main = fake_commands(RuntimeError("broken command module"))
    with pytest.raises(RuntimeError, match="broken command module"):
        cli_main.main(["fake", "1"])


def _cli_error(native):
    from walktune.cli.common import CliError

    return CliError("input.json: field x: bad")


def _format_error(native):
    from walktune.io.json_util import FormatError

    return FormatError("p.json", "a.b", "bad")


@pytest.mark.parametrize("exc", [
    _cli_error,
    lambda native: native.Error("f.bvh:3: bad token", "f.bvh", 3, "bad token"),
    lambda native: FileNotFoundError(2, "No such file or directory", "gone.bvh"),
    _format_error,
], ids=["CliError", "native.Error", "OSError", "FormatError"])
def test_user_errors_print_one_line_and_exit_2(fake_commands, capsys, native, exc):
    error = exc(native)
    cli_main = fake_commands(_command(error))
    assert cli_main.main(["fake", "1"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.count("\n") == 1
    assert captured.err.startswith("walktune fake: error: ")


def test_keyboard_interrupt_exits_130(fake_commands, capsys):
    cli_main = fake_commands(_command(KeyboardInterrupt()))
    assert cli_main.main(["fake", "1"]) == 130
    assert "interrupted" in capsys.readouterr().err


def test_a_bug_is_not_hidden(fake_commands):
    cli_main = fake_commands(_command(ZeroDivisionError("bug")))
    with pytest.raises(ZeroDivisionError):
        cli_main.main(["fake", "1"])


def test_usage_error_in_process_returns_2(fake_commands, capsys):
    cli_main = fake_commands(_command(None))
    assert cli_main.main(["fake"]) == 2
    assert "usage: walktune fake" in capsys.readouterr().err


