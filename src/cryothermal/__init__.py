"""cryothermal: the Cryo-thermal closed-cycle Diesel plant, stationary and in time.

Quick use::

    import cryothermal as ct
    params = ct.design_case()
    point = ct.solve_point(params, n=3000, C_r=41.8)
    point["p_sc"], point["T_sc"], point["CLF"]
"""

from __future__ import annotations

from .errors import ConvergenceError, CryothermalError, InputError, OperatingPointError, PropertyDomainError
from .model import STATES, CryothermalModel, Inputs
from .parameters import Parameters, design_case, load_parameters
from .solvers import StationaryResult, solve_stationary

__version__ = "0.1.0"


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
    n, C_r : float
        Engine speed [rpm] and load torque [N m].
    f : float, optional
        Compressor mass flow coefficient (> 1); the parameter set's by default.
    model : CryothermalModel, optional
        A model to reuse (saves building one per call).

    Returns
    -------
    StationaryResult
        ``result.values`` maps every symbol to its SI value.
    """
    if model is None:
        model = CryothermalModel(params if params is not None else design_case())
    return solve_stationary(model, n, C_r, f)


__all__ = ["ConvergenceError", "CryothermalError", "CryothermalModel", "InputError", "Inputs",
           "OperatingPointError", "Parameters", "PropertyDomainError", "STATES",
           "StationaryResult", "design_case", "load_parameters", "load_scenario", "simulate",
           "solve_point", "solve_stationary"]
