"""Provenance of an output: versions, parameter fingerprint, command line, time taken.

Every output folder records how it was made (``summary.json`` of a run,
``provenance.json`` beside the study tables, the head of ``report.html``), so a
result can be traced to the code, the libraries and the parameters behind it.
"""

from __future__ import annotations

import platform
import shlex
import sys
from datetime import UTC, datetime

#: the command line of this process when it runs the CLI (set by :func:`cryothermal.cli.main`)
_COMMAND: list[str] | None = None


def set_command(argv: list[str] | None) -> None:
    """Record the arguments the CLI was called with (``None``: those of this process)."""
    global _COMMAND
    _COMMAND = list(sys.argv[1:] if argv is None else argv)


def command_line() -> str:
    """``cryothermal ARGS`` of the CLI call, or ``"(Python API)"``."""
    return "(Python API)" if _COMMAND is None else shlex.join(["cryothermal", *_COMMAND])


def versions() -> dict[str, str]:
    """Versions of the package, Python and the numerical libraries the results depend on."""
    from importlib.metadata import PackageNotFoundError, version

    import numpy
    import pandas
    import scipy

    from ._version import __version__
    try:  # the installed distribution's version: importing CoolProp takes seconds
        coolprop = version("CoolProp")
    except PackageNotFoundError:  # pragma: no cover - CoolProp is a dependency
        coolprop = "not installed"
    return {"cryothermal": __version__, "python": platform.python_version(), "CoolProp": coolprop,
            "numpy": numpy.__version__, "scipy": scipy.__version__, "pandas": pandas.__version__}


def provenance(params=None, wall_time: float | None = None, **extra) -> dict:
    """How an output was made.

    Parameters
    ----------
    params : Parameters, optional
        The parameter set (its fingerprint, :func:`cryothermal.studies.executor.params_key`,
        and its file).
    wall_time : float, optional
        Wall-clock time the command took [s] (a resumed run: this run's, with the
        points' own computing time in `extra`).
    **extra
        Further fields (e.g. ``points_seconds``, ``points_reused``).

    Returns
    -------
    dict
        ``package``, ``versions``, ``params_key``, ``params_source``, ``command``,
        ``created`` (UTC, ISO 8601), ``wall_time_s`` and the `extra` fields.
    """
    out = {"package": "cryothermal", "versions": versions(), "command": command_line(),
           "created": datetime.now(UTC).isoformat(timespec="seconds")}
    if params is not None:
        from .studies.executor import params_key
        out["params_key"] = params_key(params)
        out["params_source"] = str(params.source) if params.source else "design case (built in)"
    if wall_time is not None:
        out["wall_time_s"] = round(float(wall_time), 3)
    out.update(extra)
    return out


def study_times(tables) -> dict:
    """Computing time of the points of study tables [s] and how many were reused from a checkpoint."""
    total, reused = 0.0, 0
    for df in tables:
        if df is None:
            continue
        if "seconds" in df.columns:
            total += float(df["seconds"].fillna(0.0).sum())
        st = df.attrs.get("checkpoint") or {}
        reused = max(reused, int(st.get("reused", 0) or 0))  # a report shares one checkpoint
    return {"points_seconds": round(total, 3), "points_reused": reused}


def write_provenance(folder, params=None, wall_time: float | None = None, **extra):
    """Write ``folder/provenance.json`` (atomically); returns its path."""
    import json
    from pathlib import Path

    from .io import atomic_write_text
    from .text import tidy_numbers
    path = Path(folder) / "provenance.json"
    atomic_write_text(path, json.dumps(tidy_numbers(provenance(params, wall_time, **extra)), indent=1) + "\n")
    return path


__all__ = ["command_line", "provenance", "set_command", "study_times", "versions", "write_provenance"]
