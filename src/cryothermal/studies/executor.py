"""Executors: how the independent points of a study are computed.

A study turns its grid into a list of :class:`PointTask` objects — each one
self-contained and picklable (the parameter set, ``n``, ``C_r``, ``f`` and the
labels of the point) — and hands them with the module-level function
:func:`solve_task` to an executor.  The executor runs the function on every
task, wherever it likes, and yields a :class:`Completed` record per task as
they finish, in any order.  The studies never see how or where points are
computed, so another engine (a cluster scheduler, a job queue) plugs in by
implementing :class:`Executor` — one method, :meth:`Executor.imap_unordered`
— and passing an instance as ``executor=`` to any study.

Two executors come with the package:

* :class:`SerialExecutor`: in this process, one point after the other.
* :class:`ProcessExecutor` (the default): a local pool of worker processes,
  one per core.  On Linux the workers are forked, so they inherit the already
  imported property library (importing CoolProp takes seconds) and the
  models built in the parent, after the parent has solved one point
  (:func:`warm_up`: what a first point loads lazily is then loaded once, not
  once per worker); elsewhere they are spawned and each builds its model
  once, on its first point.  Workers ignore SIGINT: an interrupt
  (Ctrl-C) reaches the parent, which stops handing out points and keeps the
  results it has.  A worker whose parent is killed exits by itself.

:func:`solve_task` never raises for a point that fails: the failure becomes
part of its result (``status = "failed"`` and the error's message), so one
bad point does not stop a sweep.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import multiprocessing as mp
import os
import signal
import sys
import threading
import time
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import CryothermalError, InputError
from ..parameters import Parameters
from ..phases import mark
from .validate import StudyInputError, count

#: what the number of workers is called in messages
WORKERS = "number of worker processes"
#: most worker processes of a local pool: each holds a model and the property library
#: (about 150 MB) and more processes than a few per core only add switching
MAX_WORKERS = max(8, 4 * (os.cpu_count() or 1))

#: how often a point may be lost with a dead worker and be computed again
MAX_LOSSES = 2


class WorkerLost(RuntimeError):
    """A point whose worker process died every time it was computed."""


#: status of a point: solved, failed (with its reason), not computed (run interrupted)
OK, FAILED, INTERRUPTED = "ok", "failed", "interrupted"


@dataclass(frozen=True)
class PointTask:
    """One stationary point to compute.

    Attributes
    ----------
    index : int
        Position of the point in its study's grid.
    params : Parameters
        Parameter set of the plant.
    params_key : str
        Fingerprint of `params` (see :func:`params_key`); workers keep one model per key.
    n, C_r, f : float
        Engine speed [rpm], load torque [N m], compressor mass flow coefficient [-].
    tags : dict
        Labels of the point in its study (case, study, point, ...), copied to its table row.
    """

    index: int
    params: Parameters
    params_key: str
    n: float
    C_r: float
    f: float
    tags: dict = field(default_factory=dict)


@dataclass
class PointResult:
    """What :func:`solve_task` returns for one point."""

    index: int
    status: str
    values: dict | None
    error: str = ""
    error_type: str = ""
    seconds: float = 0.0
    #: the failure need not happen again (the executor lost the point, an unexpected error):
    #: it is not kept in a checkpoint, so a resumed run computes the point again
    transient: bool = False


@dataclass
class Completed:
    """One finished task as an executor reports it.

    ``result`` is what the function returned; ``error`` is set instead when the
    executor itself lost the task (a worker died, a remote node vanished).
    """

    index: int
    result: Any = None
    error: BaseException | None = None


def _canonical(obj):
    """A parameter set as plain JSON data: every value, floats exact, without file names
    (nor the notes of changed values: text, not values)."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: _canonical(getattr(obj, f.name)) for f in dataclasses.fields(obj)
                if f.name not in ("source", "notes")}
    if isinstance(obj, np.ndarray):
        return [_canonical(v) for v in obj.tolist()]
    if isinstance(obj, (list, tuple)):
        return [_canonical(v) for v in obj]
    if isinstance(obj, dict):
        return {str(k): _canonical(v) for k, v in obj.items()}
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return float(obj).hex()
    if obj is None or isinstance(obj, str):
        return obj
    return repr(obj)


def params_key(params: Parameters) -> str:
    """A fingerprint of a parameter set: SHA-1 of all its values (not of the file it came from).

    The same values give the same key in every process and session, so the key
    also tells whether a checkpointed point was computed with these parameters.
    """
    text = json.dumps(_canonical(params), sort_keys=True, separators=(",", ":"))
    return hashlib.sha1(text.encode("utf-8")).hexdigest()


_MODELS: dict = {}
_MAX_MODELS = 8


def model_for(params: Parameters, key: str | None = None):
    """The process-wide model of a parameter set, built on first use."""
    from ..model import CryothermalModel
    from ..properties import default_path
    # one model per parameter set and property path (--properties may change the path)
    key = (params_key(params) if key is None else key, default_path())
    m = _MODELS.get(key)
    if m is None:
        if len(_MODELS) >= _MAX_MODELS:
            _MODELS.pop(next(iter(_MODELS)))
        m = _MODELS[key] = CryothermalModel(params)
    return m


def solve_task(task: PointTask) -> PointResult:
    """Solve one point; a failure is returned with its reason, never raised."""
    from ..solvers import solve_stationary
    t0 = time.perf_counter()
    try:
        model = model_for(task.params, task.params_key)
        res = solve_stationary(model, task.n, task.C_r, task.f)
        values = {k: float(v) for k, v in res.values.items() if isinstance(v, (int, float))}
        mark("point")
        return PointResult(task.index, OK, values, seconds=time.perf_counter() - t0)
    except Exception as exc:  # noqa: BLE001 (any failure of one point is that point's result)
        msg = " ".join(str(exc).split()) or type(exc).__name__
        expected = isinstance(exc, CryothermalError)
        if not expected:
            msg = f"{type(exc).__name__}: {msg}"
        return PointResult(task.index, FAILED, None, msg, type(exc).__name__,
                           time.perf_counter() - t0, transient=not expected)


def warm_up(tasks: Iterable[PointTask]) -> None:
    """Load in this process what the first point of a model loads lazily, before workers fork.

    The first stationary point of a process loads the compiled kernels from
    their cache and fills the model's caches (its reference Jacobian).  Solving
    one point for each task of `tasks` here (its result is not kept; a failure
    is ignored) does it once in the parent, so the forked
    workers inherit it all instead of each doing it again on its first point.
    The point solved is the set's maximum-power design point (inside the
    property tables, so the exact path's library is not loaded here for nothing).
    The points the workers then compute are the same: a point depends on its
    own inputs only.
    """
    from .design_points import operating_range
    for t in tasks:
        # at the set's maximum-power design point with its own f, not at the task's inputs:
        # a point far out (a sweep's end) can leave the property tables in its iterations
        # and import the exact path's library here, serially (CoolProp: 2-3 s)
        d = operating_range(t.params)["max_power"]
        solve_task(dataclasses.replace(t, n=d["n"], C_r=d["C_r"], f=None))
    if "matplotlib" in sys.modules:
        # the figures are drawn on the same workers: their renderer, imported once here
        import matplotlib.backends.backend_agg  # noqa: F401


class Executor:
    """Interface of an executor: run a function on many items, report as they finish.

    Subclasses implement :meth:`imap_unordered`; :meth:`close` releases
    resources (called by ``with`` blocks).  ``workers`` is the number of items
    computed at once (informative).
    """

    workers: int = 1

    def imap_unordered(self, fn: Callable[[Any], Any], items: Iterable[Any]) -> Iterator[Completed]:
        """Yield one :class:`Completed` per item (``index`` = its position), in any order.

        `fn` is a picklable module-level function.  If the consumer stops
        iterating (an interrupt), pending items must not be started.
        """
        raise NotImplementedError

    def prepare(self, tasks: list[PointTask]) -> None:  # noqa: B027 (optional hook)
        """Optional hook called with the tasks before :meth:`imap_unordered`."""

    def close(self) -> None:  # noqa: B027 (optional hook)
        """Release workers; the executor may not be used afterwards."""

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


class SerialExecutor(Executor):
    """Computes every item in this process, in order."""

    workers = 1

    def imap_unordered(self, fn, items):
        for i, item in enumerate(items):
            yield Completed(i, fn(item))


def _exit_with_parent(parent: int, every: float = 0.5) -> None:
    # a worker whose parent was killed (SIGKILL, crash) would wait for work forever
    while True:
        time.sleep(every)
        if os.getppid() != parent:
            os._exit(1)


def _worker_init(parent: int | None = None) -> None:
    # Ctrl-C goes to the whole process group; only the parent acts on it
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if parent is not None:
        threading.Thread(target=_exit_with_parent, args=(parent,), daemon=True,
                         name="exit-with-parent").start()


class ProcessExecutor(Executor):
    """A local pool of worker processes (one per core by default).

    Parameters
    ----------
    workers : int, optional
        Number of processes; ``os.cpu_count()`` by default.
    start_method : str, optional
        ``"fork"`` (default where available: workers inherit the imported
        property library and the models already built), ``"spawn"`` or
        ``"forkserver"``.
    """

    def __init__(self, workers: int | None = None, start_method: str | None = None):
        n = (os.cpu_count() or 1) if workers is None else count("workers", workers, WORKERS, 1, MAX_WORKERS)
        methods = mp.get_all_start_methods()
        if start_method is None:
            start_method = "fork" if "fork" in methods else "spawn"
        if start_method not in methods:
            raise InputError(f"process start method '{start_method}' is not available here; "
                             f"allowed: {', '.join(methods)}")
        self.workers = n
        self.start_method = start_method
        self._pool: ProcessPoolExecutor | None = None

    def prepare(self, tasks):
        # build the models in the parent before forking, so every worker inherits them
        if self.start_method == "fork" and self._pool is None:
            firsts = {}
            for t in tasks:
                if isinstance(t, PointTask):
                    firsts.setdefault(t.params_key, t)
            for key, t in firsts.items():
                model_for(t.params, key)
            # what is loaded lazily is mostly the same for every model: one point (a robustness
            # study has a parameter set per point, and must not compute them all here)
            warm_up(list(firsts.values())[:1])
            mark("warm-up")

    def _ensure_pool(self, n_items: int) -> ProcessPoolExecutor:
        if self._pool is None:
            # never more processes than points: 1000 workers for 4 points would only fork
            size = max(1, min(self.workers, n_items))
            self._pool = ProcessPoolExecutor(size, mp_context=mp.get_context(self.start_method),
                                             initializer=_worker_init, initargs=(os.getpid(),))
            mark("pool")
        return self._pool

    def _drop_pool(self) -> None:
        # a pool whose worker died is broken for good: every later submit fails
        if self._pool is not None:
            self._pool.shutdown(wait=False, cancel_futures=True)
            self._pool = None

    def imap_unordered(self, fn, items):
        """As :meth:`Executor.imap_unordered`; survives the death of a worker.

        A worker killed from outside (the out-of-memory killer, a signal) breaks
        the whole pool and fails every point it held.  The pool is then rebuilt
        and those points computed again; a point lost more than
        :data:`MAX_LOSSES` times is reported as lost (it may be what kills the
        worker), the others complete.
        """
        items = list(items)
        queue = deque(range(len(items)))
        losses = [0] * len(items)
        # keep a bounded number of submitted items, so an interrupt leaves little queued work
        pending: dict = {}
        limit = 2 * self.workers
        try:
            while queue or pending:
                pool = self._ensure_pool(len(items))
                while queue and len(pending) < limit:
                    i = queue.popleft()
                    try:
                        pending[pool.submit(fn, items[i])] = i
                    except BrokenProcessPool:
                        queue.appendleft(i)
                        break
                if not pending:
                    # the new pool broke before it took a point: it cannot be started at all
                    self._drop_pool()
                    raise BrokenProcessPool("the worker processes cannot be started")
                done, _ = wait(list(pending), return_when=FIRST_COMPLETED)
                broken = False
                for fut in done:
                    i = pending.pop(fut)
                    exc = fut.exception()
                    if isinstance(exc, BrokenProcessPool):
                        broken = True
                        losses[i] += 1
                        if losses[i] > MAX_LOSSES:
                            yield Completed(i, None, WorkerLost(
                                f"its worker process died {losses[i]} times while computing it"))
                        else:
                            queue.append(i)
                    else:
                        yield Completed(i, None, exc) if exc is not None else Completed(i, fut.result())
                if broken:
                    # the other points of the broken pool are lost with it: compute them again
                    for i in pending.values():
                        losses[i] += 1
                        queue.append(i)
                    pending.clear()
                    self._drop_pool()
        finally:
            for fut in pending:
                fut.cancel()

    def close(self):
        if self._pool is not None:
            self._pool.shutdown(wait=False, cancel_futures=True)
            self._pool = None


def make_executor(spec: Executor | str | int | None = None) -> Executor:
    """An executor from a short description.

    ``None`` or ``"process"``: a process pool on all cores; an int or
    ``"process:N"``: a pool of N processes (1 means serial); ``"serial"``;
    ``"dask"`` (a Dask LocalCluster), ``"dask:ADDRESS"`` (the cluster of a Dask
    scheduler) or a ``distributed.Client``: see :mod:`~cryothermal.studies.dask_executor`;
    an :class:`Executor` instance is returned as is.
    """
    if isinstance(spec, Executor):
        return spec
    if type(spec).__module__.startswith("distributed") or (
            isinstance(spec, str) and (spec == "dask" or spec.startswith("dask:"))):
        from .dask_executor import DaskExecutor
        if isinstance(spec, str):
            return DaskExecutor(scheduler=spec.split(":", 1)[1] if ":" in spec else None)
        return DaskExecutor(client=spec)
    if spec is None or spec == "process":
        n = os.cpu_count() or 1
        return ProcessExecutor(n) if n > 1 else SerialExecutor()
    if spec == "serial":
        return SerialExecutor()
    if isinstance(spec, str) and spec.startswith("process:"):
        spec = spec.split(":", 1)[1]
    if isinstance(spec, str):
        try:
            float(spec)
        except ValueError:
            raise StudyInputError("executor", f"executor '{spec}' is not known; allowed: 'process', "
                                              f"'process:N', 'serial', 'dask', 'dask:ADDRESS', a number "
                                              f"of workers or an Executor instance") from None
    n = count("executor", spec, WORKERS, 1, MAX_WORKERS)
    return SerialExecutor() if n == 1 else ProcessExecutor(n)


__all__ = ["Completed", "Executor", "FAILED", "INTERRUPTED", "OK", "PointResult", "PointTask",
           "ProcessExecutor", "SerialExecutor", "make_executor", "model_for", "params_key",
           "solve_task"]
