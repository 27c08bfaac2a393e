"""Subcommands of the headless entry point (walktune/batch.py), one module each.

A command module defines NAME, HELP, ``add_arguments(parser)`` and ``run(args) -> exit code``; add
new ones (tune, library, bake) to COMMANDS. ``run`` parses the arguments, registers the add-on and
dispatches; argument errors are one line on stderr and exit code 2.

Several commands may be chained on one command line; each command name starts a new command:

    -- import A.bvh import B.bvh import C.bvh tune --all library build -o lib.json --save out.blend

Every command of a chain is parsed and checked before the first one runs (a typo in the last one
costs nothing), then they run in order on the same scene and the chain stops at the first failure.
An option value that equals a command name must be written ``--option=value``.
"""

import argparse
import sys

from . import bake, import_clip, library, tune

COMMANDS = (import_clip, tune, library, bake)

PROG = "walktune batch"


class ArgumentError(Exception):
    """Bad command-line arguments; the message is one line."""


class _Parser(argparse.ArgumentParser):
    # argparse prints the usage and exits; a pipeline wants one line it can log, and exit code 2.
    def error(self, message):
        raise ArgumentError("%s: %s (see --help)" % (self.prog, message))


def build_parser():
    parser = _Parser(
        prog=PROG,
        description=("Headless walktune: blender -b [scene.blend] --python-exit-code 1 --python "
                     "addon/walktune/batch.py -- <command> [options]"),
    )
    sub = parser.add_subparsers(dest="command", metavar="<command>", parser_class=_Parser)
    sub.required = True
    for command in COMMANDS:
        command_parser = sub.add_parser(command.NAME, help=command.HELP, description=command.HELP)
        command.add_arguments(command_parser)
        command_parser.set_defaults(_command=command)
    return parser


def split_chain(argv):
    """`argv` cut into one argument list per command: each command name starts a new one."""
    names = {command.NAME for command in COMMANDS}
    segments = []
    for token in argv:
        if token in names or not segments:
            segments.append([token])
        else:
            segments[-1].append(token)
    return segments or [[]]


def check_save(command, path):
    """Checks a --save OUT.blend option of `command`; raises ArgumentError."""
    import os

    if path is None:
        return
    if not path.endswith(".blend"):
        raise ArgumentError("walktune batch %s: --save %r must end in .blend" % (command, path))
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise ArgumentError("walktune batch %s: --save folder %r does not exist" % (command, folder))


def save_if_asked(command, path):
    """Saves the scene to `path` when given; returns the exit code (0)."""
    if path:
        import os

        import bpy

        out = os.path.abspath(path)
        bpy.ops.wm.save_as_mainfile(filepath=out, check_existing=False)
        print("walktune %s: saved %s" % (command, out), flush=True)
    return 0


def operator_message(exc, fallback):
    """The one-line message of an operator's ERROR report, raised by bpy.ops as RuntimeError."""
    text = str(exc).strip()
    line = text.splitlines()[-1] if text else fallback
    return line[len("Error: "):] if line.startswith("Error: ") else line


def open_scene(path):
    """Opens the .blend a batch run starts from, when the Blender program did not (the bpy module);
    returns the exit code: 0, or 2 with one line on stderr when it is not a readable .blend."""
    import os

    import bpy

    if not os.path.isfile(path):
        print("walktune batch: scene %r is not a file" % path, file=sys.stderr, flush=True)
        return 2
    try:
        bpy.ops.wm.open_mainfile(filepath=os.path.abspath(path))
    except RuntimeError as exc:
        print("walktune batch: cannot open scene %r: %s" % (path, operator_message(exc, "not a .blend file")),
              file=sys.stderr, flush=True)
        return 2
    return 0


def run(argv):
    """Parses `argv` (the arguments after "--"), runs the command(s) and returns the exit code."""
    chain = []
    try:
        for segment in split_chain(argv):
            args = build_parser().parse_args(segment)
            check = getattr(args._command, "check_arguments", None)
            if check is not None:
                check(args)
            chain.append(args)
    except ArgumentError as exc:
        print(str(exc).replace("\n", " "), file=sys.stderr, flush=True)
        return 2
    except SystemExit as exc:  # --help
        return int(exc.code or 0)
    # The package by its own name: an installed extension is bl_ext.<repository>.walktune, not walktune.
    from ... import register

    register()
    for args in chain:
        status = int(args._command.run(args))
        if status:
            if len(chain) > 1:
                print("walktune batch: %s failed (exit %d); the rest of the chain was not run"
                      % (args._command.NAME, status), file=sys.stderr, flush=True)
            return status
    return 0
