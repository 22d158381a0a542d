"""Where a command's time goes: marks of its phases, recorded only when asked for.

With the environment variable ``CRYOTHERMAL_PHASES`` set to a file name,
:func:`mark` appends one JSON line per mark to that file: the phase's name,
the wall clock (``time.time``), this process's CPU seconds
(``time.process_time``), its pid and whether it is the main process or a
worker.  Workers of a process pool inherit the variable and append their own
marks (one per point or figure computed), so a benchmark can tell each
process's CPU per phase (``benchmarks/bench_report.py`` reads the file).
Without the variable :func:`mark` does nothing and costs one dictionary look-up;
nothing is ever printed.
"""

from __future__ import annotations

import json
import os
import time

#: the environment variable that names the file of marks
ENV = "CRYOTHERMAL_PHASES"


def enabled() -> bool:
    """Whether marks are recorded (``CRYOTHERMAL_PHASES`` is set)."""
    return bool(os.environ.get(ENV))


def mark(phase: str, role: str | None = None, **extra: float | int | str) -> None:
    """Record that `phase` ends now in this process.

    Parameters
    ----------
    phase : str
        Name of the phase that ends (``imports``, ``points``, ...).
    role : str, optional
        ``main`` or ``worker``; by default ``worker`` in a child process of
        :mod:`multiprocessing`, else ``main``.
    **extra
        Further numbers or words kept with the mark.
    """
    path = os.environ.get(ENV)
    if not path:
        return
    if role is None:
        import multiprocessing as mp
        role = "main" if mp.parent_process() is None else "worker"
    rec = {"phase": phase, "role": role, "t": time.time(), "cpu": time.process_time(),
           "pid": os.getpid(), **extra}
    try:
        # one short line per write with O_APPEND: the lines of several processes do not mix
        fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
        try:
            os.write(fd, (json.dumps(rec) + "\n").encode("utf-8"))
        finally:
            os.close(fd)
    except OSError:
        pass  # the marks only measure: a file that cannot be written changes nothing


__all__ = ["ENV", "enabled", "mark"]
