"""walktune._native.Error: a ValueError with .file, .line and .message, raised by the core."""

import pickle

import pytest

from conftest import fixture_path


def test_error_is_a_value_error_with_parts(native):
    e = native.Error("a.bvh:3: bad", "a.bvh", 3, "bad")
    assert isinstance(e, ValueError)
    assert (e.file, e.line, e.message, str(e)) == ("a.bvh", 3, "bad", "a.bvh:3: bad")


def test_error_from_python_with_text_only(native):
    e = native.Error("just words")
    assert (e.file, e.line, e.message, str(e)) == ("", 0, "just words", "just words")


def test_error_survives_pickling(native):
    e = native.Error("a.bvh:3: bad", "a.bvh", 3, "bad")
    back = pickle.loads(pickle.dumps(e))
    assert type(back) is native.Error
    assert (back.file, back.line, back.message, str(back)) == ("a.bvh", 3, "bad", "a.bvh:3: bad")


def test_core_error_carries_file_and_line(native):
    path = fixture_path("short_frame.bvh")
    with pytest.raises(native.Error) as info:
        native.read_bvh(path)
    e = info.value
    assert e.file.endswith("short_frame.bvh")
    assert e.line > 0
    assert e.message and e.message in str(e)
    assert str(e).startswith("%s:%d: " % (e.file, e.line))


def test_parse_error_names_the_source(native):
    with pytest.raises(native.Error) as info:
        native.parse_bvh("HIERARCHY\nROOT Hips\n{\n", source="inline.bvh")
    assert info.value.file == "inline.bvh"
    assert str(info.value).startswith("inline.bvh")
