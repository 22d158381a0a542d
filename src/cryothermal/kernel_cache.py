"""Whether numba's cache already holds the compiled plant kernels (the note of a first run).

The kernels of the tables path (:mod:`cryothermal.wiring_kernel` and the block kernels it
calls) are compiled by numba on their first call and cached (``cache=True``): next to their
sources in ``__pycache__`` when the package folder is writable, else under
``NUMBA_CACHE_DIR`` or numba's per-user cache folder.  The first run after an install
compiles them, which takes a few minutes on a small machine (about 3 min on 2 cores); the command line says so
instead of appearing to hang.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

#: kernels every computing command calls, whose cache entries stand for all of them
#: (package subfolder, module)
WITNESSES = (("plant", "osh_kernel"), ("plant", "compressor_kernel"),
             ("plant", "evaporator_kernel"))
NOTE = ("cryothermal: first use: compiling the plant's numba kernels once (a few minutes); "
        "later runs load them from the cache")


def _cache_dirs() -> list[Path]:
    root = Path(__file__).resolve().parent
    dirs = sorted({root / sub / "__pycache__" for sub, _ in WITNESSES})
    if os.environ.get("NUMBA_CACHE_DIR"):
        dirs.append(Path(os.environ["NUMBA_CACHE_DIR"]))
    xdg = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    dirs.append(Path(xdg) / "numba")
    return dirs


def cached() -> bool:
    """True when every kernel of :data:`WITNESSES` has an index file in one of numba's cache folders."""
    dirs = [d for d in _cache_dirs() if d.is_dir()]
    return all(any(next(d.rglob(f"{mod}.*.nbi"), None) is not None for d in dirs)
               for _, mod in WITNESSES)


#: set by the command line: models built on the tables then print :data:`NOTE` when needed
ANNOUNCE = [False]
_SAID = [False]


def note_first_use(stream=None) -> bool:
    """Print :data:`NOTE` to `stream` (stderr) when the kernels are not cached; returns whether it did."""
    if cached():
        return False
    print(NOTE, file=stream or sys.stderr, flush=True)
    return True


def announce() -> None:
    """:func:`note_first_use`, once a process, where the command line asked for it (:data:`ANNOUNCE`).

    Called when a model is built on the property tables, i.e. just before the kernels are
    first needed, so a command refused for a bad input never prints it.
    """
    if ANNOUNCE[0] and not _SAID[0]:
        _SAID[0] = True
        note_first_use()
