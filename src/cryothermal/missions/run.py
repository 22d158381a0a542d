"""A mission in time: its legs turned into a scenario and run by :func:`cryothermal.simulation.simulate`.

:func:`mission_scenario` puts every leg's useful power on the operating line
(:mod:`.operating`) and writes the speed set point, the load torque and the
sea-water temperature as tables with a ramp between legs; the LOX valve is
represented by its time average (over hours the on/off switching every few
seconds adds nothing but run time).  The loaded LOX becomes the LOX vessel's
``M_lox0``, so the run stops at the ``lox_exhausted`` limit when it has all
evaporated; the fuel loaded is checked against the fuel burnt along the time
series (the plant has no fuel-tank state).  The CO2 vessel is sized from the
run, so its capacity limit is lifted.

:func:`run_mission` returns a :class:`MissionResult`: the simulation, the
inventories against time, the energies and why the mission ended early.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from ..experiments.scenario import Scenario
from ..experiments.signals import Signal
from ..model import CryothermalModel
from ..parameters import Parameters, load_parameters
from .mission import Mission, load_mission
from .operating import operating_point

#: CO2 vessel capacity used during a mission run [kg]: the vessel is sized from the run's
#: result, so its capacity must not stop the run (the limit would be M_l + 1e6 kg)
CO2_UNLIMITED = 1.0e6


def leg_points(m: Mission, params: Parameters) -> list[dict]:
    """The operating point (n, C_r, stationary values) of each leg, computed once per power."""
    f = params.case.f
    cache: dict = {}
    out = []
    for leg in m.legs:
        key = (round(leg.P_useful, 6), leg.T_e)
        if key not in cache:
            p = params.replace(environment={"T_e": leg.T_e})
            cache[key] = operating_point(CryothermalModel(p), leg.P_useful, f, m.rule, m.speeds)
        out.append(cache[key])
    return out


def _table(m: Mission, values: list[float]) -> Signal:
    """A leg-wise constant value with a linear ramp of ``m.ramp`` at the start of each leg."""
    rows = [(0.0, values[0])]
    t = 0.0
    for k, leg in enumerate(m.legs):
        if k > 0 and values[k] != values[k - 1]:
            rows.append((t + min(m.ramp, 0.5 * leg.duration), values[k]))
        t += leg.duration
        if k + 1 < len(m.legs) and values[k + 1] != values[k]:
            rows.append((t, values[k]))
    rows = [r for k, r in enumerate(rows) if k == 0 or r[0] > rows[k - 1][0]]
    return Signal.from_table(rows)


def mission_scenario(m: Mission, params: Parameters | None = None,
                     points: list[dict] | None = None) -> Scenario:
    """The mission as a :class:`~cryothermal.experiments.Scenario` (see the module docstring)."""
    params = params or load_parameters(m.parameters)
    points = points or leg_points(m, params)
    inputs = {"n_set": _table(m, [p["n"] for p in points]),
              "C_r": _table(m, [p["C_r"] for p in points]),
              "T_e": _table(m, [leg.T_e for leg in m.legs])}
    overrides = {"lox_vessel": {"M_lox0": m.M_lox0},
                 "co2_vessel": {"M_max": params.co2_vessel.M_l + CO2_UNLIMITED}}
    return Scenario(name=m.name, duration=m.duration, inputs=inputs, description=m.description,
                    overrides=overrides, parameters=m.parameters, lox_valve="average",
                    solver=m.solver, plots=False, limits=dict(m.limits), source=m.source)


@dataclass
class MissionResult:
    """A mission run.

    Attributes
    ----------
    mission : Mission
    points : list of dict
        Each leg's operating point.
    sim : SimulationResult
        The run (time series, balances, events).
    inventories : pandas.DataFrame
        Against time [s]: ``M_fuel_left, M_fuel_burnt, M_lox_left, M_ox_evap, M_lox_leak,
        M_co2_stored, M_H2O`` [kg], ``E_useful, E_engine, E_comp`` [J], ``P_demand, P_useful`` [W].
    status : str
        ``"completed"`` or ``"ended early"``.
    reason : str
        Why it ended early ("" if completed).
    t_end : float
        When the mission ended [s].
    wall_time : float
        [s]
    """

    mission: Mission
    points: list
    sim: object
    inventories: pd.DataFrame
    status: str
    reason: str
    t_end: float
    wall_time: float = 0.0
    extra: dict = field(default_factory=dict)

    @property
    def final(self) -> pd.Series:
        """The inventories and energies at the end."""
        return self.inventories.iloc[-1]

    def summary(self) -> dict:
        """Plain numbers of the run (SI)."""
        f = self.final
        d = {k: float(f[k]) for k in self.inventories.columns}
        data = self.sim.data
        # the dewar's boil-off rate if the plant stopped (heat leak at the last state) [kg/s]
        d["m_boiloff_idle"] = float(data["Q_ox_s"].iloc[-1] / data["h_fg_so"].iloc[-1])
        d.update(status=self.status, reason=self.reason, t_end=self.t_end, duration=self.mission.duration,
                 E_demand=self.mission.E_useful, wall_time=self.wall_time,
                 p_sc_max=float(self.sim.data["p_sc"].max()), T_sc_min=float(self.sim.data["T_sc"].min()),
                 balance_worst=max((abs(v["relative"]) for k, v in self.sim.balances.items()
                                    if "defect" not in k), default=float("nan")))
        return d


def demand(m: Mission, t: np.ndarray) -> np.ndarray:
    """Useful power the profile asks for at times `t` [W] (ramps linear in power)."""
    sig = _table(m, [leg.P_useful for leg in m.legs])
    return np.array([sig.value(float(v)) for v in t])


def _inventories(m: Mission, data: pd.DataFrame, eta_gen: float) -> pd.DataFrame:
    t = data.index.to_numpy(float)
    inv = pd.DataFrame(index=pd.Index(t, name="t"))
    inv["M_fuel_burnt"] = data["M_fuel"].to_numpy()
    inv["M_fuel_left"] = m.M_fuel0 - inv["M_fuel_burnt"]
    inv["M_ox_evap"] = data["M_ox_evap"].to_numpy()
    inv["M_lox_left"] = m.M_lox0 - inv["M_ox_evap"]
    # liquid O2 the heat leak into the LOX vessel evaporates (Q_ox_s / h_fg, trapezoid between rows):
    # used by the engine while it runs; the boil-off of a stopped plant would be vented
    leak = (data["Q_ox_s"] / data["h_fg_so"]).to_numpy()
    inv["M_lox_leak"] = np.concatenate([[0.0], np.cumsum(0.5 * (leak[1:] + leak[:-1]) * np.diff(t))])
    inv["M_co2_stored"] = m.M_co2_0 + data["M_lcd"].to_numpy()
    inv["M_H2O"] = data["M_H2O"].to_numpy()
    inv["E_engine"] = data["E_engine"].to_numpy()
    inv["E_comp"] = data["E_comp"].to_numpy()
    inv["E_useful"] = eta_gen * inv["E_engine"] - inv["E_comp"]
    inv["P_demand"] = demand(m, t)
    inv["P_useful"] = data["P_useful"].to_numpy()
    return inv


def _fuel_out(m: Mission, inv: pd.DataFrame) -> float | None:
    """Time [s] the loaded fuel is burnt (linear between rows), None if it lasts."""
    left = inv["M_fuel_left"].to_numpy()
    if left[-1] > 0.0:
        return None
    t = inv.index.to_numpy(float)
    k = int(np.argmax(left <= 0.0))
    return float(np.interp(0.0, [left[k], left[k - 1]], [t[k], t[k - 1]]))


def run_mission(mission: Mission | str | Path, *, progress: bool | None = None) -> MissionResult:
    """Run a mission in time (see the module docstring).

    Parameters
    ----------
    mission : Mission, str or Path
        The mission, a TOML file or the name of a shipped mission.
    progress : bool, optional
        Progress bar on standard error (default: only on a terminal).
    """
    from ..simulation import simulate
    wall = time.perf_counter()
    m = mission if isinstance(mission, Mission) else load_mission(mission)
    params = load_parameters(m.parameters)
    points = leg_points(m, params)
    sim = simulate(mission_scenario(m, params, points), progress=progress)
    inv = _inventories(m, sim.data, params.mission.eta_gen)
    status, reason, t_end = "completed", "", float(inv.index[-1])
    t_fuel = _fuel_out(m, inv)
    if sim.status != "completed":
        status, reason = "ended early", sim.message
    if t_fuel is not None and t_fuel <= t_end:
        status, t_end = "ended early", t_fuel
        reason = (f"the fuel is exhausted at t = {t_fuel:.6g} s: the {m.M_fuel0:g} kg loaded "
                  f"([inventories] M_fuel0) have been burnt")
        inv = inv[inv.index <= t_fuel]
    return MissionResult(m, points, sim, inv, status, reason, t_end, time.perf_counter() - wall)
