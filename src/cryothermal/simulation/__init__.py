"""Time-domain simulation of a scenario, split by job.

* :mod:`.run`: :func:`simulate` (initial stationary state, integration, final
  stationary state), the scenario's inputs over time;
* :mod:`.result`: :class:`SimulationResult` (time series, stationary states,
  conservation checks) and the columns' units;
* :mod:`.outputs`: the files of a run (CSV with units, summary, plots drawn by
  :func:`cryothermal.studies.figures.plot_run`).
"""

from ..solvers.dynamic import SimulationStopped
from ..solvers.stationary import stationary_fixed_vent
from .result import EXTRA_COLUMNS, SimulationResult, inventory_balances, meaning_of, unit_of
from .run import ScenarioSchedule, SimulationProgress, params_at, simulate


def __getattr__(name):
    # the plots live with the study figures (matplotlib is imported only when they are drawn)
    if name in ("PLOTS", "plot_run"):
        from ..studies import figures
        return getattr(figures, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

__all__ = ["EXTRA_COLUMNS", "PLOTS", "SimulationProgress", "ScenarioSchedule", "SimulationResult",
           "SimulationStopped", "inventory_balances", "meaning_of", "params_at", "plot_run", "simulate",
           "stationary_fixed_vent", "unit_of"]
