"""The report's figures: which figures a run's tables make (:func:`figure_items`), drawing
them on an executor (:func:`render_figures`), a failure kept with the figure's name, and
drawing ahead during the run (:class:`FiguresAhead`); :mod:`cryothermal.studies.report`
uses them."""

from __future__ import annotations

import functools
import multiprocessing as mp
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import pandas as pd

from . import figures as figs
from .executor import Executor, make_executor
from .tables import counts

if TYPE_CHECKING:
    from .report import StudyResults

def _plain(df: pd.DataFrame | None) -> pd.DataFrame | None:
    """A copy of `df` for the figures and the claims: the same values, without ``attrs``, consolidated.

    pandas copies ``attrs`` deeply into every frame an operation returns; the
    units dictionary there is neither drawn nor judged, and copying it into
    each of the many selections cost about a tenth of the figures' time.  A
    table is built column by column (one block of memory per column); the
    copy holds one block per dtype, so that selecting rows takes a few
    blocks instead of every column (5 times faster).
    """
    if df is None:
        return None
    out = df.copy()  # a deep copy consolidates the blocks
    out.attrs = {}
    return out


def figure_items(res: StudyResults) -> list[tuple]:
    """Descriptions of every figure of the report (see :func:`figures.render_item`)."""
    return _items({k: _plain(df) for k, df in res.tables.items()})


def _items(tables: Mapping[str, pd.DataFrame | None]) -> list[tuple]:
    """The figure items of `tables` (copies by :func:`_plain`); those of a missing table are left out."""
    items = []
    for key, df in tables.items():
        if df is None or counts(df)["ok"] == 0 or key == "map_variant_ours" or key.endswith("_calibrated"):
            continue  # the calibrated set's claims are in the side-by-side table, its tables in CSV
        case = key.split("_")[-1]
        specs = figs.SWEEP_FIGURES if key.startswith("sweep") else figs.MAP_FIGURES
        items += [("draw", df, s.key, case, key) for s in specs]
    dm, vm = tables.get("map_design"), tables.get("map_variant")
    if dm is not None and vm is not None and counts(dm)["ok"] and counts(vm)["ok"]:
        items.append(("compare", dm, vm, "CLF", "comparison"))
    om = tables.get("map_variant_ours")
    if dm is not None and om is not None and counts(dm)["ok"] and counts(om)["ok"]:
        items.append(("compare", dm, om, "CLF", "comparison_ours"))
    return items


def _item_id(item: tuple) -> tuple:
    """What a figure item draws, without its tables: ``(kind, figure, case or symbol, section)``."""
    return (item[0], item[2], item[3], item[4]) if item[0] == "draw" else (item[0], item[3], item[4])


class FiguresAhead:
    """The figures of the tables already complete, drawn by a process of their own during the run.

    A point that takes long (one that loads the exact property path: seconds)
    leaves a worker with nothing to do at the end of the points, and the
    figures wait for the last point.  Passed as ``on_table`` to
    :func:`run_studies` (:meth:`on_table`), this object has one more process
    (forked from this one, like the workers) draw the figures of every table
    whose last point is in; :func:`write_report` (``ahead=``) takes those it
    has drawn or is drawing and has the executor draw the rest.  A figure is
    drawn from the same rows either way, so it is the same figure.  A figure
    whose drawing ahead failed is drawn again by :func:`write_report`, which
    reports the error.
    """

    def __init__(self, fmt: str = "png", dpi: int = figs.DPI):
        self.fmt, self.dpi = fmt, dpi
        self._tables: dict[str, pd.DataFrame] = {}
        self._futures: dict = {}
        self._pool = None
        self._closed = False

    def on_table(self, name: str, table: pd.DataFrame) -> None:
        """A table is complete: draw the figures that it (with the tables before it) makes possible."""
        if self._closed:
            return
        try:
            self._tables[name] = _plain(table)
            new = [it for it in _items(self._tables) if _item_id(it) not in self._futures]
            if not new:
                return
            if self._pool is None:
                from concurrent.futures import ProcessPoolExecutor

                from .executor import _worker_init
                self._pool = ProcessPoolExecutor(1, mp_context=mp.get_context("fork"),
                                                 initializer=_worker_init, initargs=(os.getpid(),))
            fn = functools.partial(_render_safely, fmt=self.fmt, dpi=self.dpi)
            for it in new:
                self._futures[_item_id(it)] = self._pool.submit(fn, it)
        except Exception:  # noqa: BLE001 (drawing ahead only saves time: write_report draws the figure)
            self.close()

    def close(self) -> None:
        """Start no further figure; the one being drawn is finished (see :meth:`drawn`)."""
        self._closed = True
        for f in self._futures.values():
            f.cancel()
        if self._pool is not None:
            # its process finishes the figure it is drawing, then exits
            self._pool.shutdown(wait=False, cancel_futures=True)
            self._pool = None

    def taken(self) -> set:
        """Ids (:func:`_item_id`) of the figures drawn or being drawn; call after :meth:`close`."""
        return {k for k, f in self._futures.items() if not f.cancelled()}

    def drawn(self) -> tuple[dict, bool]:
        """({id: figure} of every figure drawn, interrupted); waits for the one being drawn."""
        self.close()
        out, interrupted = {}, False
        try:
            for k, f in self._futures.items():
                if not f.cancelled():
                    try:
                        got = f.result()
                    except Exception:  # noqa: BLE001 (drawn again by write_report, which raises)
                        continue
                    if isinstance(got, figs.RenderedFigure):  # a failure is drawn again, and raised
                        out[k] = got
        except KeyboardInterrupt:
            interrupted = True
        return out, interrupted


@dataclass
class _Failed:
    """A figure that could not be drawn: its file stem, the error and where it was raised."""

    key: str
    error: BaseException
    trace: str = ""


class FigureError(RuntimeError):
    """Raised by :func:`render_figures` when a figure could not be drawn (its name in the message)."""


def _render_safely(item: tuple, fmt: str = "png", dpi: int = figs.DPI) -> figs.RenderedFigure | _Failed:
    """:func:`figures.render_item`, a failure returned (with the figure's name), not raised.

    An executor that runs its items in its own thread (the serial one) would
    stop at the first error and draw none of the figures after it.
    """
    try:
        return figs.render_item(item, fmt=fmt, dpi=dpi)
    except Exception as exc:  # noqa: BLE001 (handed back to write_report, which raises it)
        import traceback
        return _Failed(figs.item_key(item), exc, traceback.format_exc())


def _raise_failed(failed: Sequence[_Failed]) -> None:
    """Raise the error of the first figure of `failed`, its name (and the others') added as notes."""
    if not failed:
        return
    first = failed[0]
    names = ", ".join(f"'{f.key}'" for f in failed)
    exc = first.error
    if not isinstance(exc, BaseException):  # pragma: no cover (an error that did not come back)
        exc = FigureError(str(exc))
    exc.add_note(f"figure '{first.key}' could not be drawn"
                 + (f" (nor could {len(failed) - 1} more: {names})" if len(failed) > 1 else ""))
    if first.trace:
        exc.add_note(f"where it was raised (the process that drew it):\n{first.trace.rstrip()}")
    raise exc


def render_figures(res: StudyResults, executor: Executor | str | int | None = "serial",
                   fmt: str = "png", dpi: int = figs.DPI) -> tuple[list[figs.RenderedFigure], bool]:
    """Every figure of the report, in report order; (figures, interrupted).

    Each is rendered to PNG (embedded in the report) and to `fmt` at `dpi`.
    An interrupt keeps the figures drawn so far.  A figure that cannot be
    drawn does not stop the others; the first such error is then raised, the
    figure's name in its notes (``__notes__``).
    """
    got, interrupted, failed = _render(figure_items(res), executor, fmt, dpi)
    _raise_failed([failed[i] for i in sorted(failed)])
    return [got[i] for i in sorted(got)], interrupted


def _render(items: list[tuple], executor, fmt: str, dpi: int
            ) -> tuple[dict[int, figs.RenderedFigure], bool, dict[int, _Failed]]:
    """The figures of `items` (:func:`figure_items`) on `executor`.

    Returns ({position: figure}, interrupted, {position: failure}): every
    figure is attempted, whichever fails.
    """
    got: dict[int, figs.RenderedFigure] = {}
    failed: dict[int, _Failed] = {}
    own = not isinstance(executor, Executor)
    ex = make_executor(executor)
    interrupted = False
    try:
        for c in ex.imap_unordered(functools.partial(_render_safely, fmt=fmt, dpi=dpi), items):
            if c.error is not None:  # lost by the executor (a worker died, a result not picklable)
                failed[c.index] = _Failed(figs.item_key(items[c.index]), c.error)
            elif isinstance(c.result, _Failed):
                failed[c.index] = c.result
            else:
                got[c.index] = c.result
    except KeyboardInterrupt:
        interrupted = True
    finally:
        if own:
            ex.close()
    return got, interrupted, failed


def _render_with(items: list[tuple], executor, fmt: str, dpi: int, ahead: FiguresAhead | None
                 ) -> tuple[list[figs.RenderedFigure], bool, list[_Failed]]:
    """As :func:`_render` for `items`, in report order; those of `ahead` (drawn or being drawn)
    taken from it.  Returns (figures, interrupted, failures)."""
    if ahead is not None and (ahead.fmt, ahead.dpi) != (fmt, dpi):
        ahead.close()
        ahead = None
    if ahead is None:
        got, interrupted, failed = _render(items, executor, fmt, dpi)
        return [got[i] for i in sorted(got)], interrupted, [failed[i] for i in sorted(failed)]
    ahead.close()
    taken = ahead.taken()
    rest = [i for i, it in enumerate(items) if _item_id(it) not in taken]
    try:
        part, interrupted, part_failed = _render([items[i] for i in rest], executor, fmt, dpi)
    finally:
        before, stopped = ahead.drawn()
    interrupted = interrupted or stopped
    got = {rest[j]: f for j, f in part.items()}
    failed = {rest[j]: f for j, f in part_failed.items()}
    for i, it in enumerate(items):
        f = before.get(_item_id(it))
        if f is not None:
            got[i] = f
    missing = [i for i in range(len(items)) if i not in got and i not in failed]
    if missing and not interrupted:
        # a figure whose drawing ahead failed (or its process died): drawn again, which reports its error
        again, interrupted, again_failed = _render([items[i] for i in missing], executor, fmt, dpi)
        got.update({missing[j]: f for j, f in again.items()})
        failed.update({missing[j]: f for j, f in again_failed.items()})
    return [got[i] for i in sorted(got)], interrupted, [failed[i] for i in sorted(failed)]

