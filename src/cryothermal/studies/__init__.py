"""Studies built on the solvers: design points, the f sweep, the operating map, the claims and the report.

* :mod:`~cryothermal.studies.design_points`: the engine's range and the design points.
* :mod:`~cryothermal.studies.sweeps`: :func:`sweep_f` and :func:`operating_map` (DataFrames).
* :mod:`~cryothermal.studies.claims`: the paper's claims R1-R11 from those tables.
* :mod:`~cryothermal.studies.report`: :func:`run_studies`, :func:`write_report`, :func:`report.report`.
* :mod:`~cryothermal.studies.executor`: where points are computed (process pool, serial, your own).
* :mod:`~cryothermal.studies.checkpoint`: points kept on disk as they finish; resuming a run.
* :mod:`~cryothermal.studies.validate`: the checks of the studies' arguments (:class:`StudyInputError`).

The names above are importable from this package; they load on first use.
"""

from __future__ import annotations

import importlib

_LAZY = {
    "sweep_f": "sweeps", "operating_map": "sweeps", "run_plans": "sweeps",
    "evaluate_claims": "claims", "claims_frame": "claims",
    "run_studies": "report", "write_report": "report",
    "Executor": "executor", "ProcessExecutor": "executor", "SerialExecutor": "executor",
    "make_executor": "executor",
    "Checkpoint": "checkpoint", "resume_stats": "sweeps", "StudyInputError": "validate",
    "read_table": "tables", "write_table": "tables",
    "operating_range": "design_points",
}


def __getattr__(name: str):
    mod = _LAZY.get(name)
    if mod is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{mod}", __name__), name)
    globals()[name] = value
    return value


__all__ = sorted(_LAZY)
