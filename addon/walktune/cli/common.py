"""What every command shares: the error type, clip loading, JSON output, a progress bar and the
clip options (--unit-scale, --axis-forward, --axis-up).

Nothing here imports the native module at import time, so ``walktune --help`` works before the
module is built; load_clip() imports it when first called.
"""

import json
import math
import os
import sys
import threading
import time

from ..io.json_util import stable_floats

__all__ = [
    "CliError",
    "AXES",
    "UNIT_NAMES",
    "add_clip_options",
    "parse_unit_scale",
    "load_clip",
    "load_clip_text",
    "print_json",
    "format_table",
    "ProgressBar",
]

AXES = ("X", "Y", "Z", "-X", "-Y", "-Z")

# Named unit scales, metres per file unit, accepted by --unit-scale beside a number.
UNIT_NAMES = {
    "cmu": 0.056444,  # CMU cgspeed: 1 unit = 1/0.45 inch.
    "m": 1.0,
    "cm": 0.01,
    "mm": 0.001,
    "inch": 0.0254,
    "in": 0.0254,
}


class CliError(Exception):
    """A bad argument or input; the message names the file or option and is printed as one line."""


def parse_unit_scale(text):
    """--unit-scale value: metres per file unit as a number, a unit name, or 0/"auto" to detect."""
    key = text.strip().lower()
    if key in ("auto", "detect"):
        return 0.0
    if key in UNIT_NAMES:
        return UNIT_NAMES[key]
    try:
        value = float(key)
    except ValueError:
        raise CliError("--unit-scale: %r is neither a number of metres per file unit nor one of %s or auto"
                       % (text, ", ".join(sorted(UNIT_NAMES)))) from None
    if not math.isfinite(value) or value < 0:
        raise CliError("--unit-scale: %r must be a positive number of metres per file unit (0 = detect)"
                       % text)
    return value


def _unit_scale_arg(text):
    # argparse turns ArgumentTypeError into its usual "argument --unit-scale: ..." usage error.
    import argparse

    try:
        return parse_unit_scale(text)
    except CliError as exc:
        raise argparse.ArgumentTypeError(str(exc).split(": ", 1)[1]) from None


def _axis_arg(text):
    import argparse

    axis = text.strip().upper()
    if axis in ("", "AUTO", "DETECT"):
        return ""
    if axis not in AXES:
        raise argparse.ArgumentTypeError("%r is not an axis; use one of %s or auto" % (text, " ".join(AXES)))
    return axis


def add_clip_options(parser):
    """Adds --unit-scale, --axis-forward and --axis-up (the BVH import options) to a parser."""
    group = parser.add_argument_group("clip import")
    group.add_argument("--unit-scale", type=_unit_scale_arg, default=0.0, metavar="S",
                       help="metres per file unit, or cmu, cm, mm, m, inch; default: detect from the "
                            "leg bones, checked against the pelvis height over the motion")
    group.add_argument("--axis-forward", type=_axis_arg, default="", metavar="AXIS",
                       help="file axis pointing forward (%s); default: -Z for a Y-up file, as Blender's BVH "
                            "importer, Y for Z up" % " ".join(AXES))
    group.add_argument("--axis-up", type=_axis_arg, default="", metavar="AXIS",
                       help="file axis pointing up; default: detected from the motion (feet to head)")
    return group


def load_clip(path, unit_scale=0.0, axis_forward="", axis_up="", warn=None):
    """Reads a BVH file and imports it (metres, Z up). Returns a walktune._native.Clip.

    A zero unit_scale and empty axes are detected (the clip's unit_evidence and up_evidence say how);
    the detection's doubts are printed as "PATH: warning: ..." on stderr (or passed to ``warn``).
    A missing file raises FileNotFoundError; bad content raises _native.Error naming file and line; a
    unit scale that cannot be detected raises CliError saying to pass --unit-scale.
    """
    from ..native import _native

    path = os.fspath(path)
    if not os.path.exists(path):
        raise FileNotFoundError(2, "No such file or directory", path)
    if os.path.isdir(path):
        raise IsADirectoryError(21, "Is a directory (expected a BVH file)", path)
    return _import_raw(_native.read_bvh(path), path, unit_scale, axis_forward, axis_up, warn)


def load_clip_text(text, source, unit_scale=0.0, axis_forward="", axis_up="", warn=None):
    """Like load_clip, from the BVH text itself (a cluster worker has no access to the client's files);
    ``source`` names the clip in error messages."""
    from ..native import _native

    return _import_raw(_native.parse_bvh(text, source), source, unit_scale, axis_forward, axis_up, warn)


def _import_raw(raw, source, unit_scale, axis_forward, axis_up, warn):
    from ..native import _native

    if not unit_scale:
        units = _native.detect_units(raw, axis_up)
        if units["metres_per_unit"] == 0.0:
            raise CliError("%s: cannot detect the unit scale: leg %.4g, pelvis height %.4g, longest bone path "
                           "%.4g file units fit no human in CMU units, cm, inches, mm or m; pass --unit-scale "
                           "(metres per file unit, e.g. 0.056444 for CMU, cm, m)"
                           % (source, units["leg_length_units"], units["pelvis_height_units"], units["span_units"]))
    clip = _native.import_clip(raw, unit_scale, axis_forward, axis_up)
    for text in clip.warnings:
        if warn is not None:
            warn(text)
        else:
            print("%s: warning: %s" % (source, text), file=sys.stderr)
    return clip


def print_json(obj, stream=None):
    """Prints one JSON document: keys sorted, floats to 10 significant digits, NaN/inf as null."""
    stream = stream or sys.stdout
    stream.write(json.dumps(stable_floats(obj), indent=2, sort_keys=True, allow_nan=False) + "\n")


def format_table(headers, rows, align=None):
    """Text of an aligned table: a header line, a rule, then the rows. ``align`` holds '<' or '>' per
    column (default: numbers right, text left)."""
    cells = [[str(h) for h in headers]] + [[_cell(v) for v in row] for row in rows]
    widths = [max(len(r[i]) for r in cells) for i in range(len(headers))]
    if align is None:
        align = [">" if rows and isinstance(rows[0][i], (int, float)) else "<" for i in range(len(headers))]
    lines = []
    for n, row in enumerate(cells):
        padded = ("%*s" % (w if a == ">" else -w, c) for c, w, a in zip(row, widths, align))
        lines.append("  ".join(padded).rstrip())
        if n == 0:
            lines.append("  ".join("-" * w for w in widths).rstrip())
    return "\n".join(lines)


def _cell(value):
    if isinstance(value, float):
        return "%.3f" % value
    return str(value)


class ProgressBar:
    """Progress on stderr for long commands, safe to call from native progress callbacks.

    On a terminal it redraws one line in place (at most ``redraw_s`` apart); otherwise (logs, pipes,
    CI) it prints a plain line every ``interval_s`` seconds, so logs show progress without flooding.
    Nothing goes to stdout, which stays clean for results and --json.

        with ProgressBar(total=budget, label="tune") as bar:
            run(progress=lambda done, info: bar.update(done, info))
    """

    def __init__(self, total=None, label="", stream=None, interval_s=5.0, redraw_s=0.1, width=30):
        self.total = total
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        self.interval_s = interval_s
        self.redraw_s = redraw_s
        self.width = width
        self.done = 0
        self.info = ""
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._start = time.monotonic()
        self._last = None
        self._drawn = False
        self._closed = False
        self._lock = threading.Lock()

    @property
    def is_tty(self):
        return self._tty

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        self.close()
        return False

    def update(self, done, info="", total=None):
        """Records progress (``done`` of ``total`` units, ``info`` a short status) and draws if due."""
        with self._lock:
            if self._closed:
                return
            self.done = done
            self.info = info
            if total is not None:
                self.total = total
            now = time.monotonic()
            due = self.redraw_s if self._tty else self.interval_s
            if self._last is None and not self._tty:
                self._last = now  # The first plain line comes after one interval, not at once.
                return
            if self._last is None or now - self._last >= due:
                self._last = now
                self._draw(now)

    def close(self, info=None):
        """Draws the final state (ending the in-place line on a terminal) and stops drawing."""
        with self._lock:
            if self._closed:
                return
            if info is not None:
                self.info = info
            if self._tty or self._drawn:
                self._draw(time.monotonic(), final=True)
            self._closed = True

    def line(self, now=None):
        """The text of the progress line (without the terminal's carriage return)."""
        elapsed = (now if now is not None else time.monotonic()) - self._start
        parts = [self.label] if self.label else []
        if self.total:
            frac = min(max(self.done / self.total, 0.0), 1.0)
            if self._tty:
                filled = int(round(frac * self.width))
                parts.append("[" + "#" * filled + "." * (self.width - filled) + "]")
            parts.append("%d/%d (%3.0f%%)" % (self.done, self.total, 100 * frac))
        else:
            parts.append(str(self.done))
        parts.append("%.1fs" % elapsed)
        if self.info:
            parts.append(self.info)
        return " ".join(parts)

    def _draw(self, now, final=False):
        text = self.line(now)
        try:
            if self._tty:
                self.stream.write("\r\x1b[K" + text + ("\n" if final else ""))
            else:
                self.stream.write(text + "\n")
            self.stream.flush()
        except (OSError, ValueError):
            pass  # A closed or broken stderr must not stop the work.
        self._drawn = True
