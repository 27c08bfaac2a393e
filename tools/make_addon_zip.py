"""Packs the add-on for installation: out/walktune-addon.zip holding the folder walktune/.

    /usr/bin/python3 tools/make_addon_zip.py [-o out/walktune-addon.zip]

The zip holds addon/walktune as it is in the working tree, with the built native module
(_native*.so and _build_info.py, written by the build) and without __pycache__ folders or
temporary files. Its one top folder, walktune/, is what Edit > Preferences > Add-ons > Install
expects, and with blender_manifest.toml inside it Blender 4.2+ installs it as an extension too.
The zip is written to a temporary file and renamed, so a reader never sees half a zip.
Exit codes: 0 written, 1 the native module is not built or the folder is missing.
"""

import argparse
import os
import sys
import tempfile
import zipfile

REPO_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PACKAGE_DIR = os.path.join(REPO_ROOT, "addon", "walktune")
DEFAULT_OUTPUT = os.path.join(REPO_ROOT, "out", "walktune-addon.zip")

_SKIP_DIRS = {"__pycache__", ".pytest_cache"}
_SKIP_SUFFIXES = (".pyc", ".pyo", ".tmp", "~")


def package_files(package_dir=PACKAGE_DIR):
    """(path on disk, path in the zip) of every file that goes in, sorted for a stable zip."""
    out = []
    for root, dirs, files in os.walk(package_dir):
        dirs[:] = sorted(d for d in dirs if d not in _SKIP_DIRS and not d.startswith("."))
        for name in sorted(files):
            if name.endswith(_SKIP_SUFFIXES) or name.startswith("."):
                continue
            path = os.path.join(root, name)
            arcname = os.path.join("walktune", os.path.relpath(path, package_dir))
            out.append((path, arcname.replace(os.sep, "/")))
    return out


def check_package(files):
    """Raises SystemExit(1) with a message when the package cannot be installed as it is."""
    names = {arc for _, arc in files}
    if "walktune/__init__.py" not in names:
        raise SystemExit("make_addon_zip: %s has no __init__.py" % PACKAGE_DIR)
    if not any(arc.startswith("walktune/_native") and arc.endswith((".so", ".pyd")) for arc in names):
        raise SystemExit("make_addon_zip: the native module (addon/walktune/_native*.so) is not built; build "
                         "the target _native first (cmake --build <build dir> --target _native)")
    if "walktune/_build_info.py" not in names:
        raise SystemExit("make_addon_zip: addon/walktune/_build_info.py is missing; rebuild the target _native")
    if "walktune/blender_manifest.toml" not in names:
        raise SystemExit("make_addon_zip: addon/walktune/blender_manifest.toml is missing")


def write_zip(output, files):
    folder = os.path.dirname(os.path.abspath(output))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".walktune-addon-", suffix=".zip.tmp", dir=folder)
    try:
        with os.fdopen(fd, "wb") as raw, zipfile.ZipFile(raw, "w", compression=zipfile.ZIP_DEFLATED) as zf:
            for path, arcname in files:
                zf.write(path, arcname)
        os.chmod(tmp, 0o644)
        os.replace(tmp, output)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def main(argv=None):
    parser = argparse.ArgumentParser(prog="make_addon_zip.py", description=__doc__.split("\n\n")[0])
    parser.add_argument("-o", "--output", default=DEFAULT_OUTPUT,
                        help="zip to write (default out/walktune-addon.zip under the repository)")
    args = parser.parse_args(argv)
    if not os.path.isdir(PACKAGE_DIR):
        raise SystemExit("make_addon_zip: %s is not a folder" % PACKAGE_DIR)
    files = package_files()
    check_package(files)
    write_zip(args.output, files)
    size = os.path.getsize(args.output)
    print("make_addon_zip: wrote %s (%d files, %.1f MB)" % (args.output, len(files), size / 1e6))
    return 0


if __name__ == "__main__":
    sys.exit(main())
