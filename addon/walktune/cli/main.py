"""Entry point of ``python3 -m walktune``: one argparse parser, one subcommand per cmd_<name> module.

Commands are found in the fixed list COMMANDS; a command whose module does not exist (yet) is skipped,
so engineers add commands by adding modules. Each module exposes ``register(subparsers)``, which adds
its parser and sets ``func=run``; ``run(args)`` returns an exit code (None means 0).

Errors a user can fix (bad input files, bad options) print ONE line on stderr,
``walktune <cmd>: error: <message>``, and exit 2; Ctrl-C exits 130. Set WALKTUNE_DEBUG=1 to get the
traceback instead.
"""

import argparse
import importlib
import importlib.util
import os
import sys

from .common import CliError
from ..io.json_util import FormatError

COMMANDS = ["inspect", "params", "synth", "tune", "eval", "plot_fit", "library", "walk"]

# Options whose values may begin with "-" (axes such as -Z); argparse would take them for options.
_NEGATIVE_VALUE_OPTIONS = ("--axis-forward", "--axis-up")

EXIT_USAGE = 2
EXIT_INTERRUPTED = 130


# Errors a user can act on that come from modules this one must not import eagerly: the native core's
# Error (importing walktune._native fails on an unbuilt checkout, and --help must still work) and the
# loader's NativeModuleError. They are recognised by where they are defined.
_USER_ERROR_TYPES = {("walktune._native", "Error"), ("walktune.native", "NativeModuleError")}


def _is_user_error(exc):
    if isinstance(exc, (CliError, FormatError, OSError)):
        return True
    return any((t.__module__, t.__qualname__) in _USER_ERROR_TYPES for t in type(exc).__mro__)


def _load_command_modules():
    modules = []
    for name in COMMANDS:
        module_name = "walktune.cli.cmd_" + name
        if importlib.util.find_spec(module_name) is None:
            continue
        # A module that exists but fails to import is a bug to see, so the exception propagates.
        modules.append(importlib.import_module(module_name))
    return modules


def build_parser():
    """The full parser with every available command registered."""
    parser = argparse.ArgumentParser(
        prog="walktune",
        description="Tunable procedural walks from motion capture: the bpy-free command line.",
    )
    from .. import __version__

    parser.add_argument("--version", action="version", version="walktune " + __version__)
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module in _load_command_modules():
        module.register(subparsers)
    return parser


def _join_negative_values(argv):
    # "--axis-forward -Z" -> "--axis-forward=-Z", so the documented form works with a space too.
    out = []
    i = 0
    while i < len(argv):
        arg = argv[i]
        if arg in _NEGATIVE_VALUE_OPTIONS and i + 1 < len(argv) and argv[i + 1].startswith("-") \
                and argv[i + 1].lstrip("-").upper() in ("X", "Y", "Z"):
            out.append(arg + "=" + argv[i + 1])
            i += 2
            continue
        out.append(arg)
        i += 1
    return out


def _error_line(command, message):
    message = " ".join(str(message).split("\n")).strip() or "unknown error"
    return "walktune %s: error: %s" % (command, message) if command else "walktune: error: %s" % message


def _os_error_message(exc):
    if exc.filename is not None and exc.strerror:
        return "%s: %s" % (exc.filename, exc.strerror)
    return str(exc)


def main(argv=None):
    """Runs the CLI and returns the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = os.environ.get("WALKTUNE_DEBUG", "") not in ("", "0")
    command = None
    try:
        parser = build_parser()
        args = parser.parse_args(_join_negative_values(argv))
        command = getattr(args, "command", None)
        if command is None or not hasattr(args, "func"):
            parser.print_help(sys.stderr)
            return EXIT_USAGE
        code = args.func(args)
        return 0 if code is None else int(code)
    except KeyboardInterrupt:
        sys.stderr.write("walktune%s: interrupted\n" % (" " + command if command else ""))
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        # The reader went away (e.g. `| head`); stop quietly without a second error at exit.
        try:
            sys.stdout = open(os.devnull, "w")
        except OSError:
            pass
        return 0
    except SystemExit as exc:
        # argparse exits 2 on a usage error and 0 after --help; hand the code back like a return.
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    except Exception as exc:
        if debug or not _is_user_error(exc):
            raise
        message = _os_error_message(exc) if isinstance(exc, OSError) else str(exc)
        sys.stderr.write(_error_line(command, message) + "\n")
        return EXIT_USAGE
