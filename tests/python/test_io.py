"""walktune.io: atomic writes and validated JSON reading."""

import json
import os
import stat

import numpy as np
import pytest

from walktune.io import atomic
from walktune.io.atomic import write_json_atomic, write_text_atomic
from walktune.io.json_util import (FormatError, loads_json, optional, read_json, require, require_format,
                                   require_numbers, stable_floats, to_jsonable)


def test_write_text_creates_and_replaces(tmp_path):
    path = tmp_path / "a.txt"
    write_text_atomic(str(path), "one")
    assert path.read_text() == "one"
    write_text_atomic(path, "two")
    assert path.read_text() == "two"
    assert os.listdir(tmp_path) == ["a.txt"]


def test_new_file_gets_normal_permissions_and_existing_keeps_its_own(tmp_path):
    path = tmp_path / "a.txt"
    write_text_atomic(path, "x")
    umask = os.umask(0o022)
    os.umask(umask)
    assert stat.S_IMODE(os.stat(path).st_mode) == 0o666 & ~umask
    os.chmod(path, 0o640)
    write_text_atomic(path, "y")
    assert stat.S_IMODE(os.stat(path).st_mode) == 0o640


def test_failed_replace_leaves_the_original_and_no_temporary(tmp_path, monkeypatch):
    path = tmp_path / "keep.json"
    path.write_text("original")

    def fail(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(atomic.os, "replace", fail)
    with pytest.raises(OSError):
        write_text_atomic(path, "new")
    assert path.read_text() == "original"
    assert os.listdir(tmp_path) == ["keep.json"]


def test_unserialisable_json_creates_nothing(tmp_path):
    path = tmp_path / "x.json"
    with pytest.raises(TypeError):
        write_json_atomic(path, {"a": object()})
    with pytest.raises(ValueError):
        write_json_atomic(path, {"a": float("nan")})
    assert os.listdir(tmp_path) == []


def test_missing_folder(tmp_path):
    with pytest.raises(FileNotFoundError):
        write_text_atomic(tmp_path / "no" / "x.txt", "x")


def test_json_round_trips_exactly_with_numpy(tmp_path):
    path = tmp_path / "p.json"
    value = 0.1 + 0.2
    write_json_atomic(path, {"b": np.array([1.5, value]), "a": np.float64(value), "n": np.int64(3)})
    text = path.read_text()
    assert text.index('"a"') < text.index('"b"')  # Sorted keys.
    back = json.loads(text)
    assert back == {"a": value, "b": [1.5, value], "n": 3}


DOC = {"format": "walktune.params", "version": 1,
       "fit": {"mpjpe_m": 0.021, "count": 3, "ok": True, "name": "x"},
       "samples": [{"params": [1, 2.5]}, {"params": [1, "two"]}]}


def test_require_reads_nested_fields():
    assert require(DOC, "fit.mpjpe_m", float, "p.json") == 0.021
    assert require(DOC, "fit.count", int) == 3
    assert isinstance(require(DOC, "fit.count", float), float)
    assert require(DOC, "samples[0].params", list, length=2) == [1, 2.5]
    assert require_numbers(DOC, "samples[0].params") == [1.0, 2.5]
    assert optional(DOC, "fit.absent", float, 7.0) == 7.0
    assert optional(DOC, "fit.mpjpe_m", float, 7.0) == 0.021


@pytest.mark.parametrize("call, field, words", [
    (lambda: require(DOC, "fit.worst_m", float, "p.json"), "fit.worst_m", "missing"),
    (lambda: require(DOC, "fit.name", float, "p.json"), "fit.name", "expected a number"),
    (lambda: require(DOC, "fit.ok", int, "p.json"), "fit.ok", "boolean"),
    (lambda: require(DOC, "fit.count", int, "p.json", maximum=2), "fit.count", "above the maximum"),
    (lambda: require(DOC, "fit.name", str, "p.json", choices=("a", "b")), "fit.name", "not one of"),
    (lambda: require_numbers(DOC, "samples[1].params", "p.json"), "samples[1].params[1]",
     "expected a number"),
    (lambda: require(DOC, "fit.mpjpe_m.x", float, "p.json"), "fit.mpjpe_m", "expected an object"),
    (lambda: require_format(DOC, "walktune.library", (1,), "p.json"), "format", "walktune.library"),
    (lambda: require_format(DOC, "walktune.params", (2, 3), "p.json"), "version", "not supported"),
])
def test_errors_name_file_and_field(call, field, words):
    with pytest.raises(FormatError) as info:
        call()
    e = info.value
    assert isinstance(e, ValueError)
    assert e.source == "p.json" and e.field == field
    assert str(e).startswith("p.json: %s: " % field)
    assert words in str(e)


def test_non_finite_numbers_are_refused():
    with pytest.raises(FormatError, match="finite"):
        require({"x": float("inf")}, "x", float, "p.json")
    assert require({"x": float("inf")}, "x", float, finite=False) == float("inf")


def test_read_json_syntax_error_names_file_line_and_column(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text('{\n  "a": 1,\n  "b": \n}\n')
    with pytest.raises(FormatError) as info:
        read_json(path)
    assert str(info.value).startswith("%s:4:1: invalid JSON" % path)
    assert loads_json('{"a": [1]}') == {"a": [1]}


def test_read_json_missing_file_is_os_error(tmp_path):
    with pytest.raises(FileNotFoundError):
        read_json(tmp_path / "absent.json")


def test_stable_floats():
    assert stable_floats({"a": 0.1 + 0.2, "b": [float("nan"), -0.0, 1e-30], "c": (1, "s")}) == \
        {"a": 0.3, "b": [None, 0.0, 1e-30], "c": [1, "s"]}
    assert to_jsonable({1: {2, 1}}) == {"1": [1, 2]}
