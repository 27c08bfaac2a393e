"""Atomic file writes: a reader never sees a half-written file, and a failed write leaves none.

The text goes to a temporary file in the destination's own folder (so the final rename stays on one
file system and is atomic), is flushed and fsynced, and is then renamed over the destination with
os.replace. On any failure the temporary file is removed and the destination is left as it was.
"""

import json
import os
import tempfile

from .json_util import to_jsonable

__all__ = ["write_bytes_atomic", "write_text_atomic", "write_json_atomic"]


def _current_umask():
    # os.umask can only be read by setting it; do it once, at import, before threads exist.
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


_UMASK = _current_umask()


def write_bytes_atomic(path, data):
    """Writes ``data`` (bytes) to ``path`` atomically and returns the path written."""
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise FileNotFoundError(2, "folder does not exist", folder)
    try:
        mode = os.stat(path).st_mode & 0o7777  # Keep an existing file's permissions.
    except FileNotFoundError:
        mode = 0o666 & ~_UMASK  # What open() would have given a new file (mkstemp uses 0600).
    fd, tmp = tempfile.mkstemp(dir=folder, prefix="." + os.path.basename(path) + ".", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    _fsync_folder(folder)
    return path


def write_text_atomic(path, text, encoding="utf-8"):
    """Writes ``text`` to ``path`` atomically (UTF-8 by default) and returns the path written."""
    if not isinstance(text, str):
        raise TypeError("write_text_atomic expects str, got %s" % type(text).__name__)
    return write_bytes_atomic(path, text.encode(encoding))


def write_json_atomic(path, obj, indent=2):
    """Writes ``obj`` as JSON to ``path`` atomically, keys sorted, floats exact (they round-trip).

    numpy arrays and scalars are converted to lists and numbers. NaN and infinity are refused
    (ValueError) because they are not JSON. The object is serialised before any file is created, so a
    value that cannot be written leaves nothing behind.
    """
    text = json.dumps(to_jsonable(obj), indent=indent, sort_keys=True, allow_nan=False) + "\n"
    return write_text_atomic(path, text)


def _fsync_folder(folder):
    # The rename is durable only once the folder entry is on disk; not every platform allows this.
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)
