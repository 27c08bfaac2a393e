"""Blender's own command line, for the tests' child processes, on whichever Blender runs the tests.

Inside the Blender program, a child is that program with the arguments the tests give
(``-b [scene.blend] --factory-startup --python-exit-code 1 --python FILE -- ...``). The ``bpy``
module has no such command line, so there the child is this file run by the same Python:

    python blender_cli.py -b [scene.blend] [--factory-startup] [--python-exit-code N]
                          (--python FILE | --python-expr CODE) [-- ARGS...]

It does what Blender does with those options: loads the user's preferences (enabling their add-ons
and extensions) unless told --factory-startup, opens the file, runs the script with ``sys.argv``
holding everything (so the script finds its arguments after "--"), and exits with the script's
``sys.exit`` code, or N when the script raises. Options it does not know are an error (exit 2), so
a test cannot silently run something else on the module than on the program.
"""

import os
import runpy
import sys
import traceback


def command(*blender_args):
    """The command line of a background Blender child with `blender_args` (after the program)."""
    import bpy

    if is_module():
        return [sys.executable, os.path.abspath(__file__), *blender_args]
    return [bpy.app.binary_path, *blender_args]


def is_module():
    """True when the running Blender is the ``bpy`` module in a plain Python, not the Blender program."""
    import bpy

    binary = os.path.realpath(bpy.app.binary_path) if bpy.app.binary_path else ""
    return not binary or binary == os.path.realpath(sys.executable)


def _parse(argv):
    options = {"blend": None, "exit_code": 0, "factory": False, "script": None, "expr": None}
    i = 0
    while i < len(argv):
        arg = argv[i]
        if arg == "--":
            break
        if arg in ("-b", "--background"):
            pass
        elif arg == "--factory-startup":
            options["factory"] = True
        elif arg in ("--python-exit-code", "--python", "--python-expr") and i + 1 < len(argv):
            key = {"--python-exit-code": "exit_code", "--python": "script", "--python-expr": "expr"}[arg]
            options[key] = int(argv[i + 1]) if key == "exit_code" else argv[i + 1]
            i += 1
        elif arg.endswith(".blend") and not arg.startswith("-"):
            options["blend"] = arg
        else:
            raise SystemExit("blender_cli: unsupported Blender argument %r" % arg)
        i += 1
    if (options["script"] is None) == (options["expr"] is None):
        raise SystemExit("blender_cli: give exactly one of --python FILE and --python-expr CODE")
    return options


def main(argv):
    try:
        options = _parse(argv)
    except SystemExit as exc:
        print(exc, file=sys.stderr)
        return 2
    import bpy

    if options["factory"]:
        bpy.ops.wm.read_factory_settings(use_empty=False)
    else:
        # The program starts with the user's preferences and the add-ons they enable; the module starts
        # with neither until asked.
        bpy.ops.wm.read_userpref()
    if options["blend"]:
        bpy.ops.wm.open_mainfile(filepath=options["blend"])
    sys.argv = [sys.executable, *argv]
    try:
        if options["script"]:
            runpy.run_path(options["script"], run_name="__main__")
        else:
            exec(compile(options["expr"], "<string>", "exec"), {"__name__": "__main__"})
    except SystemExit as exc:
        code = exc.code
        if code is None:
            return 0
        if isinstance(code, int):
            return code
        print(code, file=sys.stderr)
        return 1
    except BaseException:
        traceback.print_exc()
        return options["exit_code"]
    return 0


if __name__ == "__main__":
    status = main(sys.argv[1:])
    # As Blender does on exit, and as run.py does: not through Python's shut-down, which the bpy
    # module of 4.5 hangs in (and 4.2 crashes in) while add-on classes are registered.
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)
