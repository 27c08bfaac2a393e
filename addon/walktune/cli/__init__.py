"""The bpy-free command line, ``python3 -m walktune <command> ...``; see walktune.cli.main."""
