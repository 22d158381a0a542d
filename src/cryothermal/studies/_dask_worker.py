"""The worker side of :class:`~cryothermal.studies.dask_executor.DaskExecutor` (imports distributed).

Kept apart so that importing the executor's module does not import Dask.
"""

from __future__ import annotations

import dataclasses
import threading
from collections.abc import Callable
from typing import Any

from distributed import WorkerPlugin

from .executor import PointTask, model_for

#: parameter sets shipped to this (worker) process, by fingerprint
_SHIPPED: dict = {}
#: one point at a time in a worker process: a plant model (its CoolProp states) is not thread-safe
_LOCK = threading.Lock()


class ShipModels(WorkerPlugin):
    """Worker plugin carrying parameter sets; its setup builds their models on the worker.

    Parameters
    ----------
    params : dict
        Parameter sets by fingerprint (:func:`~cryothermal.studies.executor.params_key`).
    """

    def __init__(self, params: dict):
        self.params = dict(params)

    def setup(self, worker=None) -> None:
        for key, p in self.params.items():
            _SHIPPED[key] = p
            with _LOCK:
                model_for(p, key)


def run_shipped(fn: Callable[[Any], Any], item: Any) -> Any:
    """Run `fn` on an item on a worker, giving a point back the parameter set shipped for it."""
    if isinstance(item, PointTask) and item.params is None:
        item = dataclasses.replace(item, params=_SHIPPED[item.params_key])
    with _LOCK:
        return fn(item)
