"""``python3 -m walktune``: the bpy-free command line (see walktune.cli.main)."""

import sys

from walktune.cli.main import main

if __name__ == "__main__":
    sys.exit(main())
