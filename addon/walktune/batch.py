"""Headless entry point, run by Blender:

    blender -b [scene.blend] --python-exit-code 1 --python addon/walktune/batch.py -- <command> [options]

or by a plain Python that has the ``bpy`` module (Blender 4.5, 5.0 ... as a wheel), with addon/ on
its path; a first argument ending in .blend is the scene to open, as on Blender's command line:

    python -m walktune.batch [scene.blend] <command> [options]

Commands (``-- --help`` lists them, ``-- <command> --help`` their options):
    import CLIP.bvh [--scale S] [--save OUT.blend] [--json]
    tune [--armature NAME | --all] [--cycle K | --all-cycles] [--budget N] [--seed S] [--threads T]
    library build|load|save|show [-o LIB.json] [--selected]
    bake --rig OBJECT --path CURVE [--segments SEG.json] [--library LIB.json] [--frame-start F]
         [--push-to-nla] [--clamp] [--save OUT.blend]

Commands chain in one run, each command name starting the next one, e.g.
    -- import A.bvh import B.bvh import C.bvh tune --all --all-cycles library build -o lib.json --save out.blend
Every command is checked before any runs; the chain stops at the first failure. See docs/addon.md.

Exit codes: 0 success, 1 the command failed (e.g. a malformed clip), 2 bad arguments (one line on
stderr). ``--python-exit-code 1`` makes an unexpected exception exit 1 too instead of Blender's 0.

This file imports no bpy at module level (it sits in the bpy-free part of the package); the commands
live in walktune.blender.batch_commands, one module each, and run the same operators as the UI.
"""

import os
import sys


def _script_args(argv, in_blender):
    # Blender keeps its own arguments in sys.argv; the script's come after "--". A plain Python's
    # sys.argv is the script and its arguments.
    if "--" in argv:
        return argv[argv.index("--") + 1:]
    return [] if in_blender else argv[1:]


def _package():
    """This add-on's package as already imported (an installed extension is ``bl_ext.<repository>.walktune``),
    else imported from the folder this file sits in."""
    here = os.path.dirname(os.path.abspath(__file__))
    for module in list(sys.modules.values()):
        path = getattr(module, "__file__", None)
        if path and os.path.dirname(os.path.abspath(path)) == here and module.__name__.endswith("walktune"):
            return module
    addon_dir = os.path.dirname(here)
    if addon_dir not in sys.path:
        sys.path.insert(0, addon_dir)
    import walktune

    return walktune


def _in_blender():
    """True inside the Blender program, False in a plain Python with the bpy module."""
    import bpy

    # The program runs scripts with its own path in bpy.app.binary_path; the module has none.
    return bool(bpy.app.binary_path) and os.path.realpath(bpy.app.binary_path) != os.path.realpath(sys.executable)


def main(argv=None):
    """Runs the batch command(s); returns the process exit code."""
    import importlib

    try:
        in_blender = _in_blender()
    except ImportError:
        print("walktune batch: needs Blender or the bpy module: run it as `blender -b [FILE.blend] --python "
              "addon/walktune/batch.py -- COMMAND ...`, or with a Python that has `pip install bpy` "
              "(scripts/setup.sh makes one per Blender version)", file=sys.stderr)
        return 2
    args = _script_args(sys.argv if argv is None else argv, in_blender)
    package = _package()
    batch_commands = importlib.import_module(package.__name__ + ".blender.batch_commands")
    if not in_blender and args and args[0].endswith(".blend"):
        status = batch_commands.open_scene(args[0])
        if status:
            return status
        args = args[1:]
    return batch_commands.run(args)


if __name__ == "__main__":
    status = main()
    if "bpy" not in sys.modules or _in_blender():
        sys.exit(status)
    # The bpy module hangs (4.5) or crashes (4.2) in Python's shut-down while add-on classes are
    # registered (the user's enabled add-ons among them), so a plain Python leaves without it, as the
    # Blender program does; every file the commands wrote is closed and renamed into place by now.
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)
