"""cryothermal: the Cryo-thermal closed-cycle Diesel plant, stationary and in time.

Quick use::

    import cryothermal as ct
    params = ct.design_case()
    point = ct.solve_point(params, n=3000, C_r=41.8)
    point["p_sc"], point["T_sc"], point["CLF"]
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

from . import units
from ._version import __version__
from .errors import ConvergenceError, CryothermalError, InputError, OperatingPointError, PropertyDomainError

if TYPE_CHECKING:
    from .model import CryothermalModel
    from .parameters import Parameters
    from .solvers.stationary import StationaryResult

#: names loaded on first use (the model imports CoolProp), so that ``import cryothermal``
#: and the command line's ``--help`` and ``--version`` start at once
_LAZY = {"STATES": ".model", "CryothermalModel": ".model", "Inputs": ".model",
         "Parameters": ".parameters", "design_case": ".parameters", "load_parameters": ".parameters",
         "StationaryResult": ".solvers.stationary", "solve_stationary": ".solvers.stationary",
         "parameter_sets": ".parameters", "parameter_set": ".parameters",
         "plot_sweep": ".plots", "plot_map": ".plots", "plot_mission": ".plots", "plot_point": ".plots",
         "to_display": ".plots"}


def __getattr__(name):
    if name == "design":  # the design package (cryothermal.design.optimise): SciPy's optimiser, loaded on use
        return importlib.import_module(".design", __name__)
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name], __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    """Every public name, the lazily loaded ones included (``dir(cryothermal)``, completion)."""
    return sorted(set(globals()) | set(__all__))


def simulate(scenario, **kwargs):
    """Run a time-domain scenario (a Scenario, a TOML file or an example's name); see
    :func:`cryothermal.simulation.simulate`."""
    from .simulation import simulate as _simulate
    return _simulate(scenario, **kwargs)


def load_scenario(path):
    """Read a scenario TOML file; see :func:`cryothermal.experiments.load_scenario`."""
    from .experiments import load_scenario as _load
    return _load(path)


def solve_point(params: Parameters | None, n: float, C_r: float, f: float | None = None,
                model: CryothermalModel | None = None) -> StationaryResult:
    """Stationary state at engine speed `n` [rpm] and load torque `C_r` [N m].

    Parameters
    ----------
    params : Parameters or None
        Parameter set; the design case if None.
    n, C_r : float or pint.Quantity
        Engine speed [rpm] and load torque [N m] (a Quantity in any unit of speed or
        torque: ``Quantity(3000, "rpm")``, ``Quantity(30, "N*m")``).
    f : float, optional
        Compressor mass flow coefficient (> 1); the parameter set's by default.
    model : CryothermalModel, optional
        A model to reuse (saves building one per call).

    Returns
    -------
    StationaryResult
        ``result.values`` maps every symbol to its SI value.
    """
    from .model import CryothermalModel
    from .parameters import design_case
    from .solvers.stationary import solve_stationary
    if model is None:
        model = CryothermalModel(params if params is not None else design_case())
    return solve_stationary(model, n, C_r, f)


__all__ = ["__version__", "ConvergenceError", "CryothermalError", "CryothermalModel", "InputError", "Inputs",
           "OperatingPointError", "Parameters", "PropertyDomainError", "STATES",
           "StationaryResult", "design_case", "load_parameters", "load_scenario", "parameter_set",
           "parameter_sets", "plot_map", "plot_mission", "plot_point", "plot_sweep", "simulate",
           "solve_point", "solve_stationary", "to_display", "units"]
