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
import io as _io
import json
import math
import os
import shutil
import stat
import time
from pathlib import Path

import numpy as np
import pandas as pd

from .._version import __version__
from ..errors import InputError
from ..io import atomic_write_text, one_line, read_regular_file, write_table_csv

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
            check_parts_folder(self.dir.parent)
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


class RestartError(InputError):
    """A restart state or a chunk of an earlier run that cannot be used (named in the message)."""


def _bad(path: Path, what: str) -> RestartError:
    return RestartError(f"cannot resume from '{path}': {what}; the rows saved there are kept: "
                        f"run without --resume to start again (it replaces them)")


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _is_count(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def check_parts_folder(out_dir: str | Path) -> Path:
    """The chunks' folder of `out_dir`, refused if it is a symbolic link or not a folder.

    A link there would send the chunks and the restart state into its target.
    """
    d = Path(out_dir) / PARTS
    try:
        st = os.lstat(d)
    except FileNotFoundError:
        return d
    except OSError as exc:
        raise InputError(f"cannot use '{d}': {exc.strerror or exc}") from None
    if stat.S_ISLNK(st.st_mode):
        raise InputError(f"'{d}' is a symbolic link; cryothermal writes its chunks only into a real "
                         f"folder: remove the link or choose another output folder")
    if not stat.S_ISDIR(st.st_mode):
        raise InputError(f"'{d}' is not a folder; remove it or choose another output folder")
    return d


def _read_regular(path: Path, limit: int) -> bytes:
    """The bytes of a file of the chunks' folder, refusing links and special files unopened."""
    try:
        st = os.lstat(path)
    except OSError as exc:
        raise _bad(path, f"it cannot be read ({exc.strerror or exc})") from None
    if stat.S_ISLNK(st.st_mode):
        raise _bad(path, "it is a symbolic link")
    if not stat.S_ISREG(st.st_mode):
        raise _bad(path, "it is not a regular file (a FIFO, socket or device)")
    if st.st_size > limit:
        raise _bad(path, f"it is {st.st_size} bytes, more than a restart file of this package "
                         f"writes ({limit})")
    try:
        return read_regular_file(path, "restart file", limit + 1)
    except InputError as exc:
        raise _bad(path, str(exc)) from None


#: largest restart state read [bytes]: a state vector, a few numbers and the events
MAX_RESTART_BYTES = 16 * 2**20
#: largest chunk read [bytes] (CHUNK_ROWS rows of a few hundred numbers each is ~10 MB)
MAX_PART_BYTES = 256 * 2**20


def load_restart(out_dir: str | Path, key: str, n_y: int | None = None,
                 t_end: float | None = None) -> tuple[dict, pd.DataFrame] | None:
    """The restart state and the rows saved by an earlier run of the same scenario, or None.

    None if there is no restart state, or if it belongs to another scenario, other parameters
    or another version (the fingerprint differs): the run then starts afresh.  A restart state
    of this run that cannot be used is refused (:class:`RestartError`, one line naming the
    file and what is wrong), never used half-checked: not JSON; `t` not a finite time in
    ``[0, t_end]``; `y` not `n_y` finite numbers; `valve` not a bool; `events` not a list of
    (time, kind) pairs; `parts` or `rows` not counts matching the chunk files present; a chunk
    that is not a table of finite numbers with increasing times ending at `t`.

    Parameters
    ----------
    out_dir : str or Path
        The run's output folder.
    key : str
        The run's fingerprint (:func:`fingerprint`).
    n_y : int, optional
        Length of the state vector.
    t_end : float, optional
        End time of the run [s].
    """
    d = check_parts_folder(out_dir)
    path = d / RESTART
    if not d.is_dir() or not os.path.lexists(path):
        return None
    raw = _read_regular(path, MAX_RESTART_BYTES)
    try:
        state = json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, ValueError, RecursionError):
        raise _bad(path, "it is not a JSON restart state") from None
    if not isinstance(state, dict):
        raise _bad(path, "it is not a JSON object")
    if state.get("fingerprint") != key:
        return None  # another scenario or other parameters: not this run's
    t, y = _checked_state(path, state, n_y, t_end)
    expected, rows = _checked_parts(d, path, state)
    saved = _read_chunks(d, expected)
    times = saved.index.to_numpy(float)
    if len(saved) != rows:
        raise _bad(path, f"it names rows = {rows} and the chunks hold {len(saved)}")
    if np.any(np.diff(times) < 0):
        raise _bad(d, "the times of its chunks do not increase")
    if abs(times[-1] - t) > 1e-9 * max(1.0, abs(t)):
        raise _bad(path, f"its time t = {t:g} s is not that of the last saved row ({times[-1]:g} s)")
    state["y"] = np.asarray(y, float)
    return state, saved


def _checked_state(path: Path, state: dict, n_y: int | None, t_end: float | None) -> tuple[float, list]:
    """The time and state vector of a restart state, its valve and events checked
    (:func:`load_restart`): ``(t, y)``."""
    t = state.get("t")
    if not _is_number(t) or t < 0 or (t_end is not None and t > t_end):
        rng = "[0, inf)" if t_end is None else f"[0, {t_end:g}]"
        raise _bad(path, f"its time t = {t!r} is not a time of this run; allowed {rng} s")
    y = state.get("y")
    if not isinstance(y, list) or not all(_is_number(v) for v in y) or (n_y is not None and len(y) != n_y):
        want = "" if n_y is None else f"{n_y} "
        raise _bad(path, f"its state y is not a list of {want}finite numbers")
    if not isinstance(state.get("valve"), bool):
        raise _bad(path, f"its LOX valve state {state.get('valve')!r} is not true or false")
    events = state.get("events")
    if not isinstance(events, list) or not all(
            isinstance(e, list) and len(e) == 2 and _is_number(e[0]) and 0 <= e[0] <= t
            and isinstance(e[1], str) for e in events):
        raise _bad(path, "its events are not a list of [time, kind] pairs at or before its time")
    return t, y


def _checked_parts(d: Path, path: Path, state: dict) -> tuple[list[str], int]:
    """The chunk files a restart state names, checked against those present in `d`, and its row
    count: ``(names, rows)``."""
    present = sorted(p.name for p in d.glob("part-*.csv"))
    parts, rows = state.get("parts"), state.get("rows")
    if not _is_count(parts) or not 1 <= parts <= len(present):
        raise _bad(path, f"it names parts = {parts!r} chunks and {len(present)} are present")
    expected = [f"part-{k:05d}.csv" for k in range(1, parts + 1)]
    if present[:parts] != expected:
        missing = sorted(set(expected) - set(present))
        raise _bad(path, f"the chunk {missing[0] if missing else expected[0]} is missing")
    if not _is_count(rows) or rows < 1:
        raise _bad(path, f"its row count rows = {rows!r} is not a positive count")
    return expected, rows


def _read_chunks(d: Path, expected: list[str]) -> pd.DataFrame:
    """The saved rows: the chunks `expected` of `d`, each a table of numbers with the same columns."""
    frames, columns = [], None
    for name in expected:
        p = d / name
        raw = _read_regular(p, MAX_PART_BYTES)
        try:
            df = pd.read_csv(_io.BytesIO(raw), index_col="t")
        except Exception as exc:  # pandas raises many kinds on a garbled file
            raise _bad(p, f"it is not a table of this run ({one_line(exc)})") from None
        if columns is None:
            columns = list(df.columns)
        if list(df.columns) != columns or len(df) == 0:
            raise _bad(p, "its columns differ from those of the first chunk" if len(df)
                       else "it holds no rows")
        index = df.index.to_numpy()
        if (not all(pd.api.types.is_numeric_dtype(dt) for dt in df.dtypes)
                or not np.issubdtype(index.dtype, np.number) or not np.isfinite(index).all()):
            raise _bad(p, "it holds values that are not numbers")
        frames.append(df)
    return pd.concat(frames)


__all__ = ["CHUNK_ROWS", "CHUNK_SECONDS", "PARTS", "RESTART", "RestartError", "SeriesStream",
           "check_parts_folder", "fingerprint", "load_restart"]
