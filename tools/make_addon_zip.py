"""Packs the add-on for installation, in one of two forms:

    /usr/bin/python3 tools/make_addon_zip.py [-o out/walktune-addon.zip]
    /usr/bin/python3 tools/make_addon_zip.py --extension [-o out/walktune-0.1.0-linux_x64.zip]

The legacy zip (Blender 3.x to 4.1: Edit > Preferences > Add-ons > Install) holds the folder
walktune/; the extension (Blender 4.2+: Get Extensions > Install from Disk) holds the package's files
at its root, blender_manifest.toml among them, as ``blender --command extension build`` lays it out
and under the name that command gives a one-platform build. Both carry addon/walktune as it is in
the working tree, with the built native module (_native*.so and _build_info.py, written by the
build) and without __pycache__ folders or temporary files. The zip is written to a temporary file and
renamed, so a reader never sees half a zip.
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
# The platform of the native module, in the manifest's spelling and in the zip's name.
EXTENSION_PLATFORM = "linux-x64"

_SKIP_DIRS = {"__pycache__", ".pytest_cache"}
_SKIP_SUFFIXES = (".pyc", ".pyo", ".tmp", "~")


def package_files(package_dir=PACKAGE_DIR, top="walktune"):
    """(path on disk, path in the zip) of every file that goes in, sorted for a stable zip; under the
    folder `top`, or at the zip's root when `top` is empty."""
    out = []
    for root, dirs, files in os.walk(package_dir):
        dirs[:] = sorted(d for d in dirs if d not in _SKIP_DIRS and not d.startswith("."))
        for name in sorted(files):
            if name.endswith(_SKIP_SUFFIXES) or name.startswith("."):
                continue
            path = os.path.join(root, name)
            arcname = os.path.join(top, os.path.relpath(path, package_dir))
            out.append((path, arcname.replace(os.sep, "/")))
    return out


def check_package(files, top="walktune"):
    """Raises SystemExit(1) with a message when the package cannot be installed as it is."""
    prefix = top + "/" if top else ""
    names = {arc[len(prefix):] for _, arc in files if arc.startswith(prefix)}
    if "__init__.py" not in names:
        raise SystemExit("make_addon_zip: %s has no __init__.py" % PACKAGE_DIR)
    if not any(arc.startswith("_native") and arc.endswith((".so", ".pyd")) for arc in names):
        raise SystemExit("make_addon_zip: the native module (addon/walktune/_native*.so) is not built; build "
                         "the target _native first (cmake --build <build dir> --target _native)")
    if "_build_info.py" not in names:
        raise SystemExit("make_addon_zip: addon/walktune/_build_info.py is missing; rebuild the target _native")
    if "blender_manifest.toml" not in names:
        raise SystemExit("make_addon_zip: addon/walktune/blender_manifest.toml is missing")


def extension_name(package_dir=PACKAGE_DIR):
    """The file name `blender --command extension build --split-platforms` gives this package."""
    import tomllib

    path = os.path.join(package_dir, "blender_manifest.toml")
    try:
        with open(path, "rb") as f:
            manifest = tomllib.load(f)
        return "%s-%s-%s.zip" % (manifest["id"], manifest["version"], EXTENSION_PLATFORM.replace("-", "_"))
    except (OSError, tomllib.TOMLDecodeError, KeyError) as exc:
        raise SystemExit("make_addon_zip: %s: %s" % (path, exc)) from None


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
    parser.add_argument("--extension", action="store_true",
                        help="build the Blender 4.2+ extension instead of the legacy add-on zip")
    parser.add_argument("-o", "--output",
                        help="zip to write (default out/walktune-addon.zip, or with --extension "
                             "out/walktune-VERSION-linux_x64.zip, under the repository)")
    args = parser.parse_args(argv)
    if not os.path.isdir(PACKAGE_DIR):
        raise SystemExit("make_addon_zip: %s is not a folder" % PACKAGE_DIR)
    top = "" if args.extension else "walktune"
    files = package_files(top=top)
    check_package(files, top)
    if args.output is None:
        args.output = os.path.join(REPO_ROOT, "out", extension_name()) if args.extension else DEFAULT_OUTPUT
    write_zip(args.output, files)
    size = os.path.getsize(args.output)
    print("make_addon_zip: wrote %s (%d files, %.1f MB)" % (args.output, len(files), size / 1e6))
    return 0


if __name__ == "__main__":
    sys.exit(main())
