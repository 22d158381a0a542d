"""The wheel holds every file the package needs: each non-Python file tracked under ``src/``.

An editable install reads the source tree, so a file left out of
``[tool.setuptools.package-data]`` is invisible to every other test (the mission examples were
once missing from the wheel: ``mission --list`` printed nothing). This test really builds the
wheel, from a copy of the tracked files so that no stale ``build/`` folder can hide an omission.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _tracked_files() -> list[str]:
    """The files git tracks in the repository (relative paths), or skip if git cannot tell."""
    if shutil.which("git") is None or not (ROOT / ".git").exists():
        pytest.skip("not a git checkout: the tracked files are unknown")
    out = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True)
    return [p for p in out.stdout.decode().split("\0") if p]


def _build_wheel(tmp_path: Path, files: list[str]) -> Path:
    src = tmp_path / "src_copy"
    for rel in files:
        if not (ROOT / rel).is_file():
            continue  # deleted in the work tree, not yet in git
        dest = src / rel
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / rel, dest)
    out = tmp_path / "wheelhouse"
    cmd = [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
           "--disable-pip-version-check", "-q", "-w", str(out), str(src)]
    # the kernels the wheel carries (setup.py) compile for 90 s: .ci/wheel-smoke checks them
    env = dict(os.environ, CRYOTHERMAL_BUNDLE_KERNELS="0")
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=900, env=env)
    assert res.returncode == 0, f"wheel build failed:\n{res.stdout}\n{res.stderr}"
    wheels = sorted(out.glob("cryothermal-*.whl"))
    assert len(wheels) == 1, wheels
    return wheels[0]


def test_every_non_python_file_under_src_is_in_the_wheel(tmp_path: Path) -> None:
    files = _tracked_files()
    data = sorted(p for p in files if p.startswith("src/cryothermal/") and not p.endswith(".py")
                  and (ROOT / p).is_file())
    # the shipped data the package reads at run time, so that an empty list cannot pass
    assert any(p.startswith("src/cryothermal/missions/examples/") for p in data)
    assert any(p.startswith("src/cryothermal/parameters/") for p in data)
    wheel = _build_wheel(tmp_path, files)
    with zipfile.ZipFile(wheel) as z:
        names = set(z.namelist())
        missing = [p for p in data if p[len("src/"):] not in names]
        assert not missing, f"not in the wheel: {missing}"
        # and every Python module too (a package without __init__.py is silently dropped)
        py = [p for p in files if p.startswith("src/cryothermal/") and p.endswith(".py")
              and (ROOT / p).is_file()]
        missing_py = [p for p in py if p[len("src/"):] not in names]
        assert not missing_py, f"modules not in the wheel: {missing_py}"
        # the files are the tracked ones, byte for byte
        for p in data:
            assert z.read(p[len("src/"):]) == (ROOT / p).read_bytes(), p
