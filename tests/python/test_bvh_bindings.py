"""BVH bindings: RawClip fields, reading, parsing, writing, unit detection."""

import glob
import os

import numpy as np
import pytest

from conftest import TEST_DATA_DIR, fixture_path


def _read_fixture(native, name):
    return native.read_bvh(fixture_path(name))


def test_two_joints_fields(native):
    raw = _read_fixture(native, "two_joints.bvh")
    assert raw.source.endswith("two_joints.bvh")
    assert raw.joint_names == ["Hips", "Chest"]
    assert raw.joint_count == 2
    assert raw.parents == [-1, 0]
    np.testing.assert_array_equal(raw.offsets, [[0, 0, 0], [0, 4000, 0]])
    assert raw.channels == [
        ["Xposition", "Yposition", "Zposition", "Zrotation", "Yrotation", "Xrotation"],
        ["Zrotation", "Yrotation", "Xrotation"],
    ]
    assert raw.first_channels == [0, 6]
    assert raw.has_end_site == [False, True]
    np.testing.assert_array_equal(raw.end_sites, [[0, 0, 0], [0, 1000, 0]])
    assert raw.frame_count == 3
    assert raw.channel_count == 9
    assert raw.frame_time == pytest.approx(0.04)
    assert raw.fps == pytest.approx(25.0)
    assert raw.values.shape == (3, 9)
    assert raw.values.dtype == np.float64
    np.testing.assert_array_equal(raw.values[1, :4], [400, 500, 600, 90])
    assert raw.find_joint("Chest") == 1 and raw.find_joint("Nope") == -1


def test_values_are_a_read_only_view_that_keeps_the_clip(native):
    raw = _read_fixture(native, "two_joints.bvh")
    values = raw.values
    with pytest.raises(ValueError):
        values[0, 0] = 7.0
    del raw
    np.testing.assert_array_equal(values[0, :3], [100, 200, 300])


def test_parse_matches_read(native):
    path = fixture_path("two_joints.bvh")
    with open(path) as f:
        parsed = native.parse_bvh(f.read(), source="mem.bvh")
    read = native.read_bvh(path)
    assert parsed.source == "mem.bvh"
    assert parsed.joint_names == read.joint_names
    np.testing.assert_array_equal(parsed.values, read.values)


def test_read_accepts_path_objects(native):
    import pathlib

    raw = native.read_bvh(pathlib.Path(fixture_path("two_joints.bvh")))
    assert raw.frame_count == 3


def test_missing_file_is_an_error_naming_it(native, tmp_path):
    missing = str(tmp_path / "nope.bvh")
    with pytest.raises((native.Error, OSError)) as info:
        native.read_bvh(missing)
    assert "nope.bvh" in str(info.value)


def test_write_round_trip(native, tmp_path):
    raw = _read_fixture(native, "two_joints.bvh")
    out = tmp_path / "copy.bvh"
    native.write_bvh(raw, str(out))
    back = native.read_bvh(str(out))
    assert back.joint_names == raw.joint_names
    assert back.channels == raw.channels
    np.testing.assert_allclose(back.offsets, raw.offsets, rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(back.values, raw.values, rtol=1e-6, atol=1e-9)
    assert [p for p in os.listdir(tmp_path) if p != "copy.bvh"] == []  # No temporary left.
    assert native.format_bvh(raw) == out.read_text()


def test_write_to_a_missing_folder_fails_cleanly(native, tmp_path):
    raw = _read_fixture(native, "two_joints.bvh")
    with pytest.raises((native.Error, OSError)):
        native.write_bvh(raw, str(tmp_path / "no" / "such" / "dir.bvh"))


def _fixture_files(kind):
    return sorted(glob.glob(os.path.join(TEST_DATA_DIR, "bvh", kind, "*.bvh")))


def test_the_reader_fixtures_are_there():
    # The parametrised tests below would silently run on nothing if the fixture folders went missing.
    assert _fixture_files("valid") and _fixture_files("malformed")
    # Every malformed fixture says where its error is, and EXPECTED.tsv names no file that is gone.
    assert set(_expected_malformed()) == {os.path.basename(p) for p in _fixture_files("malformed")}


@pytest.mark.parametrize("path", _fixture_files("valid"), ids=os.path.basename)
def test_valid_fixtures_are_consistent(native, path):
    raw = native.read_bvh(path)
    count = raw.joint_count
    assert len(raw.joint_names) == len(raw.parents) == len(raw.channels) == count
    assert raw.offsets.shape == raw.end_sites.shape == (count, 3)
    assert all(-1 <= p < i for i, p in enumerate(raw.parents))
    assert sum(len(c) for c in raw.channels) == raw.channel_count
    firsts = np.cumsum([0] + [len(c) for c in raw.channels[:-1]]).tolist()
    assert raw.first_channels == firsts
    assert raw.values.shape == (raw.frame_count, raw.channel_count)


def _expected_malformed():
    # tests/data/bvh/malformed/EXPECTED.tsv (the BVH reader's fixtures): file, line, message fragment.
    table = os.path.join(TEST_DATA_DIR, "bvh", "malformed", "EXPECTED.tsv")
    rows = {}
    with open(table, encoding="utf-8") as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            name, expected_line, fragment = line.rstrip("\n").split("\t")[:3]
            rows[name] = (int(expected_line), fragment)
    return rows


_EXPECTED = _expected_malformed()


@pytest.mark.parametrize("path", _fixture_files("malformed"), ids=os.path.basename)
def test_malformed_fixtures_raise_error_naming_file_and_line(native, path):
    with pytest.raises(native.Error) as info:
        native.read_bvh(path)
    e = info.value
    assert os.path.basename(path) in e.file
    assert e.message and str(e).startswith(e.file)
    expected = _EXPECTED[os.path.basename(path)]
    assert (e.line, expected[1] in e.message) == (expected[0], True), str(e)


def test_detect_units_unknown_is_zero(native):
    # A 5000-unit bone path (no legs mapped) is no human in any unit the detector knows.
    raw = _read_fixture(native, "two_joints.bvh")
    units = native.detect_units(raw)
    assert units["metres_per_unit"] == 0.0 and units["rule"] == ""
    assert units["span_units"] == pytest.approx(5000.0)


def test_detect_units_cmu(native, shared_walk):
    raw = native.read_bvh(shared_walk)
    units = native.detect_units(raw, "Y")
    assert units["metres_per_unit"] == pytest.approx(0.056444, rel=1e-6)
    assert units["rule"] == "leg" and units["warnings"] == []
    assert 0.7 < units["leg_length_units"] * 0.056444 < 0.95
    assert native.detect_up_axis(raw)["axis"] == "Y"
