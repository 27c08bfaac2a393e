"""Subcommands of the headless entry point (walktune/batch.py), one module each.

A command module defines NAME, HELP, ``add_arguments(parser)`` and ``run(args) -> exit code``; add
new ones (tune, library, bake) to COMMANDS. ``run`` parses the arguments, registers the add-on and
dispatches; argument errors are one line on stderr and exit code 2.
"""

import argparse
import sys

from . import import_clip

COMMANDS = (import_clip,)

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


def run(argv):
    """Parses `argv` (the arguments after "--"), runs the command and returns its exit code."""
    try:
        args = build_parser().parse_args(argv)
        check = getattr(args._command, "check_arguments", None)
        if check is not None:
            check(args)
    except ArgumentError as exc:
        print(str(exc).replace("\n", " "), file=sys.stderr, flush=True)
        return 2
    except SystemExit as exc:  # --help
        return int(exc.code or 0)
    import walktune

    walktune.register()
    return int(args._command.run(args))
