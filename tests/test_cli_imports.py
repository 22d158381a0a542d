"""`cryothermal --help` and `--version` start without the model's heavy imports."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

SRC = str(Path(__file__).resolve().parent.parent / "src")
HEAVY = ("CoolProp", "numpy", "scipy", "pandas", "matplotlib")


@pytest.mark.parametrize("args", [["--version"], ["--help"], ["simulate", "--help"], ["map", "--help"]])
def test_help_and_version_import_nothing_heavy(args):
    code = ("import sys\nfrom cryothermal.cli import main\n"
            f"try:\n    main({args!r})\nexcept SystemExit:\n    pass\n"
            f"print('loaded:' + ','.join(m for m in {HEAVY!r} if m in sys.modules))")
    env = dict(os.environ, PYTHONPATH=SRC + os.pathsep + os.environ.get("PYTHONPATH", ""))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                         check=True).stdout
    assert out.strip().splitlines()[-1] == "loaded:"
