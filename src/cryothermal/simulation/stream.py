"""A run's time series kept on disk as it is computed, and the state to restart it from.

A long run (a mission of days) must not keep everything in memory until its
end, nor lose everything to a kill, a crash or a full disk.  While
:func:`~cryothermal.simulation.simulate` runs with an output folder, every
output row goes to a :class:`SeriesStream`, which writes them in chunks
(``DIR/timeseries.parts/part-NNNNN.csv``, each written atomically: one header
row, numbers only) every :data:`CHUNK_ROWS` rows or :data:`CHUNK_SECONDS` of
wall time, and after each chunk the state of the run at its last row
(``restart.json``: time, every state and quadrature, the LOX valve, the events
so far, and a fingerprint of the scenario and its parameters).  A killed run
thus leaves every row up to its last chunk, readable with ``pandas``.

``--resume`` (``simulate(..., resume=True)``) reads the chunks and the restart
state of the same scenario and parameters and integrates on from there; the
result is the run from start to end, equal to an uninterrupted one to the
integrator's tolerance (a restarted adaptive integrator takes other steps).
When the run ends, the whole series is written as ``timeseries.csv`` and the
chunks are removed.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import time
from pathlib import Path

import numpy as np
import pandas as pd

from .._version import __version__
from ..io import atomic_write_text, write_table_csv

#: rows of one chunk, and the longest wall time [s] between two chunks
CHUNK_ROWS = 2000
CHUNK_SECONDS = 10.0
PARTS = "timeseries.parts"
RESTART = "restart.json"


def fingerprint(scenario, params_key: str) -> str:
    """What a restart state belongs to: the scenario's every entry and the parameters' values."""
    text = repr(scenario) + params_key + __version__
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


class SeriesStream:
    """The rows of a run as they come, kept in chunks and (with a folder) written to disk.

    Parameters
    ----------
    out_dir : Path or None
        The run's output folder (checked and created before the run); None keeps
        the rows in memory only.
    key : str
        Fingerprint of the run (:func:`fingerprint`).
    chunk_rows, chunk_seconds : int, float, optional
        When a chunk is written: after this many rows or this much wall time [s]
        (default :data:`CHUNK_ROWS`, :data:`CHUNK_SECONDS`).  Rows are also kept
        as a DataFrame per chunk, which holds them in an eighth of the memory of
        the rows as they come.
    """

    def __init__(self, out_dir: str | Path | None, key: str = "", chunk_rows: int | None = None,
                 chunk_seconds: float | None = None):
        self.dir = None if out_dir is None else Path(out_dir) / PARTS
        self.key = key
        self.chunk_rows = CHUNK_ROWS if chunk_rows is None else chunk_rows
        self.chunk_seconds = CHUNK_SECONDS if chunk_seconds is None else chunk_seconds
        self.frames: list[pd.DataFrame] = []
        self.pending: list[dict] = []
        self.pending_t: list[float] = []
        self.n_parts = 0
        self.n_rows = 0
        #: the run at its latest row (time, states and quadratures, valve, events)
        self.last_state: dict = {}
        #: the model's warm start for evaluating rows, kept apart from the integrator's
        self.warm = None
        self._last_write = time.monotonic()

    def start_fresh(self) -> None:
        """Remove the chunks of an earlier run of this folder."""
        if self.dir is not None:
            shutil.rmtree(self.dir, ignore_errors=True)
            self.dir.mkdir(parents=True, exist_ok=True)

    def add(self, t: float, row: dict, state: dict) -> None:
        """Keep a row; write a chunk (and `state`, the run at this row) when one is due."""
        self.pending.append(row)
        self.pending_t.append(float(t))
        self.last_state = state
        if (len(self.pending) >= self.chunk_rows
                or (self.dir is not None and time.monotonic() - self._last_write >= self.chunk_seconds)):
            self.save()

    def save(self) -> None:
        """Make the rows not yet kept a chunk: written to disk with the restart state."""
        if not self.pending:
            return
        df = pd.DataFrame(self.pending, index=pd.Index(self.pending_t, name="t"))
        self.frames.append(df)
        self.n_rows += len(df)
        self.pending, self.pending_t = [], []
        if self.dir is None:
            return
        self.n_parts += 1
        write_table_csv(self.dir / f"part-{self.n_parts:05d}.csv", df, index=True, float_format=None)
        body = dict(self.last_state, fingerprint=self.key, rows=self.n_rows, parts=self.n_parts)
        atomic_write_text(self.dir / RESTART, json.dumps(body, default=float))
        self._last_write = time.monotonic()

    def frame(self) -> pd.DataFrame:
        """Every row of the run so far."""
        self.save()
        return pd.concat(self.frames) if self.frames else pd.DataFrame()

    def finish(self) -> None:
        """The run's files are written: the chunks are no longer needed."""
        if self.dir is not None:
            shutil.rmtree(self.dir, ignore_errors=True)


def load_restart(out_dir: str | Path, key: str) -> tuple[dict, pd.DataFrame] | None:
    """The restart state and the rows saved by an earlier run of the same scenario, or None.

    None if there is no restart state, or if it belongs to another scenario,
    other parameters or another version (the fingerprint differs).
    """
    d = Path(out_dir) / PARTS
    try:
        state = json.loads((d / RESTART).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(state, dict) or state.get("fingerprint") != key:
        return None
    try:
        parts = [d / f"part-{k:05d}.csv" for k in range(1, int(state.get("parts", 0)) + 1)]
    except (TypeError, ValueError):
        return None
    if not parts or not all(p.is_file() for p in parts):
        return None
    rows = pd.concat([pd.read_csv(p, index_col="t") for p in parts])
    if len(rows) != int(state.get("rows", -1)):
        return None
    state["y"] = np.asarray(state["y"], float)
    return state, rows


__all__ = ["CHUNK_ROWS", "CHUNK_SECONDS", "PARTS", "RESTART", "SeriesStream", "fingerprint",
           "load_restart"]
