"""Whether numba's cache already holds the compiled plant kernels (the note of a first run).

The kernels of the tables path (:mod:`cryothermal.wiring_kernel` and the block kernels it
calls) are compiled by numba on their first call and cached (``cache=True``): next to their
sources in ``__pycache__`` when the package folder is writable, else under
``NUMBA_CACHE_DIR`` or numba's per-user cache folder.  The first run after an install
compiles them, which takes a minute or two on a small machine; the command line says so
instead of appearing to hang.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

#: the kernel whose cache entry stands for all of them (it is compiled last, calling the rest)
WITNESS = "wiring_kernel"
NOTE = ("cryothermal: first use: compiling the plant's numba kernels once (a minute or two); "
        "later runs load them from the cache")


def _cache_dirs() -> list[Path]:
    dirs = [Path(__file__).resolve().parent / "__pycache__"]
    if os.environ.get("NUMBA_CACHE_DIR"):
        dirs.append(Path(os.environ["NUMBA_CACHE_DIR"]))
    xdg = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    dirs.append(Path(xdg) / "numba")
    return dirs


def cached() -> bool:
    """True when an index file of the compiled right-hand side is in one of numba's cache folders."""
    for d in _cache_dirs():
        if d.is_dir() and next(d.rglob(f"{WITNESS}.*.nbi"), None) is not None:
            return True
    return False


def note_first_use(stream=None) -> bool:
    """Print :data:`NOTE` to `stream` (stderr) when the kernels are not cached; returns whether it did."""
    if cached():
        return False
    print(NOTE, file=stream or sys.stderr, flush=True)
    return True
