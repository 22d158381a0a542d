"""An executor on a Dask cluster (:mod:`dask.distributed`): a study's points on many machines.

:class:`DaskExecutor` implements the studies' :class:`~cryothermal.studies.executor.Executor`
interface, so every study (``sweep_f``, ``operating_map``, ``run_studies``, ``report``)
runs on a cluster unchanged, with the same checkpoints, resume, progress bar and
failed-point records as the local pool: those live in
:func:`cryothermal.studies.sweeps.run_tasks`, which only sees the :class:`Completed`
records this executor yields.

Where the points run
    * ``DaskExecutor(client=c)``: on the cluster of a :class:`distributed.Client`
      you made (it is left open when the executor closes);
    * ``DaskExecutor(scheduler="tcp://host:8786")``: on the cluster of a running
      ``dask scheduler`` and its ``dask worker`` processes;
    * ``DaskExecutor()``: on a :class:`distributed.LocalCluster` of worker
      processes on this machine (one per core, or ``workers``).

The parameter sets travel once per worker, not once per point
    Before the points are submitted, the distinct parameter sets of the tasks are
    registered as a worker plugin (:class:`~cryothermal.studies._dask_worker.ShipModels`).
    The scheduler hands a plugin to every worker once, also to workers that join (or are restarted)
    later, and its ``setup`` builds the plant model (with its property backend)
    there.  Each point is then sent without its parameter set (``params=None``,
    only the fingerprint ``params_key``) and finds model and parameters in the
    worker's process.

A worker that dies loses only its points
    The scheduler knows which points were running or queued on a worker that
    vanished and gives them to the other workers (and to the worker's
    replacement: a nanny restarts it); the points already delivered are kept.
    A point whose worker died ``distributed.scheduler.allowed-failures`` times
    (3 by default) is reported by Dask as ``KilledWorker`` and recorded as lost
    by the executor (transient: a resumed run computes it again).

Threads
    A worker process may run several threads, but one plant model (its CoolProp
    states) must not be used by two threads at once, so a worker computes one
    point at a time (a lock); start workers with ``--nthreads 1`` and as many
    processes as cores (``dask worker ADDRESS --nworkers auto --nthreads 1``).

Dask is imported when an executor is made, not when this module is imported.
"""

from __future__ import annotations

import dataclasses
import hashlib
import uuid
from collections.abc import Iterable, Iterator
from typing import Any

from ..errors import InputError
from .executor import Completed, Executor, PointTask


def _distributed():
    try:
        import distributed
    except ImportError as exc:
        raise InputError("the dask executor needs dask.distributed: pip install 'dask[distributed]' "
                         f"({exc})") from None
    return distributed


class DaskExecutor(Executor):
    """Points of a study computed on a Dask cluster.

    Parameters
    ----------
    client : distributed.Client, optional
        A client of the cluster to use (not closed by :meth:`close`).
    scheduler : str, optional
        Address of a running scheduler, e.g. ``"tcp://10.0.0.5:8786"``.
    workers : int, optional
        Without `client` and `scheduler`: the number of worker processes of the
        :class:`~distributed.LocalCluster` started (default: one per core).
    retries : int, optional
        How many times Dask runs a point again whose function raised (a point's
        own failure is a result, not an exception, so this covers unexpected
        errors only; a worker's death is handled by the scheduler, see above).
    """

    def __init__(self, client=None, scheduler: str | None = None, workers: int | None = None,
                 retries: int = 1):
        dd = _distributed()
        if client is not None and scheduler is not None:
            raise InputError("give the Dask executor a client or a scheduler address, not both")
        self._cluster = None
        self._own = client is None
        self.retries = int(retries)
        self._shipped: set[str] = set()
        if client is None and scheduler is not None:
            try:
                client = dd.Client(scheduler, timeout="10s")
            except (OSError, TimeoutError, ValueError) as exc:
                raise InputError(f"cannot reach the Dask scheduler at '{scheduler}': "
                                 f"{' '.join(str(exc).split())}") from None
        elif client is None:
            self._cluster = dd.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                            dashboard_address=None)
            client = dd.Client(self._cluster)
        self.client = client
        self.workers = max(1, sum(self.client.nthreads().values()))

    def _ship(self, items: list) -> None:
        """Register the parameter sets not shipped yet as a worker plugin (once per worker)."""
        new = {t.params_key: t.params for t in items
               if isinstance(t, PointTask) and t.params_key not in self._shipped}
        if not new:
            return
        from ._dask_worker import ShipModels
        name = "cryothermal-models-" + hashlib.sha1("".join(sorted(new)).encode()).hexdigest()[:12]
        self.client.register_plugin(ShipModels(new), name=name)
        self._shipped.update(new)

    def imap_unordered(self, fn, items: Iterable[Any]) -> Iterator[Completed]:
        dd = _distributed()
        from ._dask_worker import run_shipped
        items = list(items)
        self._ship(items)
        run = uuid.uuid4().hex[:8]
        futures = {}
        for i, item in enumerate(items):
            light = dataclasses.replace(item, params=None) if isinstance(item, PointTask) else item
            fut = self.client.submit(run_shipped, fn, light, key=f"cryothermal-point-{run}-{i}",
                                     pure=False, retries=self.retries)
            futures[fut] = i
        try:
            for fut in dd.as_completed(list(futures)):
                i = futures[fut]
                if fut.status == "finished":
                    yield Completed(i, fut.result())
                elif fut.status == "error":       # KilledWorker after repeated deaths, or a raise
                    yield Completed(i, None, fut.exception())
                else:                             # cancelled by someone else on the cluster
                    yield Completed(i, None, RuntimeError(f"the point's task was {fut.status}"))
                fut.release()
        finally:
            # an interrupt (the consumer stops): points not started are not started
            pending = [f for f in futures if not f.done()]
            if pending:
                self.client.cancel(pending)

    def close(self) -> None:
        if self._own and self.client is not None:
            self.client.close()
            if self._cluster is not None:
                self._cluster.close()
        self.client = None


__all__ = ["DaskExecutor"]
