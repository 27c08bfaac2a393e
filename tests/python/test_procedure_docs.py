"""docs/parameters.md is generated from the native parameter table; this fails when they differ."""

import os
import subprocess
import sys

from conftest import REPO_ROOT


def test_parameter_docs_match_the_table(native):
    result = subprocess.run([sys.executable, os.path.join(REPO_ROOT, "tools", "gen_param_docs.py"), "--check"],
                            cwd=REPO_ROOT, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr + " (regenerate: /usr/bin/python3 tools/gen_param_docs.py)"


def test_parameter_docs_list_every_parameter(native):
    with open(os.path.join(REPO_ROOT, "docs", "parameters.md"), encoding="utf-8") as f:
        text = f.read()
    for row in native.param_table():
        assert "`%s`" % row["name"] in text, row["name"]
