"""Headless entry point, run by Blender:

    blender -b [scene.blend] --python-exit-code 1 --python addon/walktune/batch.py -- <command> [options]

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


def _script_args(argv):
    # Blender keeps its own arguments in sys.argv; the script's come after "--".
    return argv[argv.index("--") + 1:] if "--" in argv else []


def main(argv=None):
    """Runs one batch command; returns the process exit code."""
    addon_dir = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    if addon_dir not in sys.path:
        sys.path.insert(0, addon_dir)
    from walktune.blender import batch_commands

    return batch_commands.run(_script_args(sys.argv if argv is None else argv))


if __name__ == "__main__":
    sys.exit(main())
