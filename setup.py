"""Build step of the wheel: it carries the plant's numba kernels, compiled for any x86-64 CPU.

Everything else about the package is declared in ``pyproject.toml``; this file only extends
setuptools' ``build_py`` so that a built wheel holds ``cryothermal/_kernels``, the kernels'
cache (:mod:`cryothermal.kernel_cache`) compiled by ``cryothermal warm-up`` for numba's
``generic`` CPU, and an installed wheel's first model starts without compiling.  It needs
the package's dependencies in the build environment (``--no-build-isolation`` or an
isolated environment that has them); without them, or in an editable install, or with
``CRYOTHERMAL_BUNDLE_KERNELS=0``, the wheel is built without kernels, and they compile at
their first use as from a source tree.
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py


class BuildPyWithKernels(build_py):
    """``build_py``, then the kernels compiled into the built package (see the module text)."""

    def run(self):
        super().run()
        if getattr(self, "editable_mode", False) or os.environ.get(
                "CRYOTHERMAL_BUNDLE_KERNELS", "1") == "0":
            return
        lib = Path(self.build_lib).resolve()
        target = lib / "cryothermal" / "_kernels"
        shutil.rmtree(target, ignore_errors=True)
        env = dict(os.environ, PYTHONPATH=str(lib), CRYOTHERMAL_KERNEL_CACHE=str(target),
                   NUMBA_CPU_NAME="generic", NUMBA_CPU_FEATURES="", MPLBACKEND="Agg")
        print("cryothermal: compiling the plant's kernels into the wheel (about 90 s)",
              file=sys.stderr, flush=True)
        res = subprocess.run([sys.executable, "-m", "cryothermal", "warm-up", "--progress",
                              "never"], env=env, capture_output=True, text=True)
        if res.returncode != 0:
            shutil.rmtree(target, ignore_errors=True)
            last = (res.stderr.strip().splitlines() or ["(no message)"])[-1]
            print(f"cryothermal: the wheel carries no kernels (they compile at first use): "
                  f"{last}", file=sys.stderr)


setup(cmdclass={"build_py": BuildPyWithKernels})
