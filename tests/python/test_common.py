"""walktune.cli.common: JSON printing, tables, unit-scale parsing and the progress bar."""

import io

import pytest

from walktune.cli.common import CliError, ProgressBar, format_table, parse_unit_scale, print_json


def test_print_json_is_sorted_and_stable():
    out = io.StringIO()
    print_json({"b": 0.1 + 0.2, "a": [1, float("inf")]}, out)
    assert out.getvalue() == '{\n  "a": [\n    1,\n    null\n  ],\n  "b": 0.3\n}\n'


def test_format_table_aligns_columns():
    text = format_table(("foot", "frame", "length"), [("L", 5, 0.61234), ("R", 120, 0.7)])
    lines = text.splitlines()
    assert lines[0].split() == ["foot", "frame", "length"]
    assert lines[2] == "L         5   0.612"
    assert lines[3] == "R       120   0.700"


@pytest.mark.parametrize("text, value", [("0", 0.0), ("auto", 0.0), ("cmu", 0.056444), ("cm", 0.01),
                                         ("0.0254", 0.0254), ("M", 1.0)])
def test_parse_unit_scale(text, value):
    assert parse_unit_scale(text) == value


@pytest.mark.parametrize("text", ["-1", "nan", "furlong", ""])
def test_parse_unit_scale_rejects(text):
    with pytest.raises(CliError, match="--unit-scale"):
        parse_unit_scale(text)


class _Tty(io.StringIO):
    def isatty(self):
        return True


def test_progress_on_a_terminal_redraws_one_line():
    stream = _Tty()
    with ProgressBar(total=10, label="tune", stream=stream, redraw_s=0.0) as bar:
        for i in range(1, 11):
            bar.update(i, "best 0.5")
    text = stream.getvalue()
    assert text.count("\r") == 11 and text.endswith("\n") and text.count("\n") == 1
    assert "10/10 (100%)" in text and "best 0.5" in text


def test_progress_off_a_terminal_prints_plain_lines_at_an_interval():
    stream = io.StringIO()
    bar = ProgressBar(total=4, label="tune", stream=stream, interval_s=0.0)
    for i in range(1, 5):
        bar.update(i)
    bar.close()
    lines = stream.getvalue().splitlines()
    assert "\r" not in stream.getvalue()
    assert lines[-1].startswith("tune 4/4 (100%)")
    assert len(lines) == 4  # The first update starts the interval; three more, then the final line.


def test_progress_quiet_when_the_interval_has_not_passed():
    stream = io.StringIO()
    with ProgressBar(total=4, stream=stream, interval_s=3600) as bar:
        bar.update(1)
        bar.update(2)
    assert stream.getvalue() == ""
