"""A mission in time: its legs turned into a scenario and run by :func:`cryothermal.simulation.simulate`.

:func:`mission_scenario` puts every leg's useful power on the operating line
(:mod:`.operating`) and writes the speed set point, the load torque and the
sea-water temperature as tables with a ramp between legs; the LOX valve is
represented by its time average (over hours the on/off switching every few
seconds adds nothing but run time).  The loaded LOX becomes the LOX vessel's
``M_lox0``, so the run stops at the ``lox_exhausted`` limit when it has all
evaporated; the fuel loaded is checked against the fuel burnt along the time
series (the plant has no fuel-tank state).  The CO2 vessel is sized from the
run, so its capacity limit is lifted.  A leg of zero useful power stops the
plant: the legs between stops are run one stretch at a time, each from its
stationary state (the start-up transient of the engine is not modelled), and
during a stop the LOX boils off through the heat leak and is vented.

:func:`run_mission` returns a :class:`MissionResult`: the simulation, the
inventories against time, the energies and why the mission ended early.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass, replace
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
        Each leg's operating point (None for a leg with the plant stopped).
    sims : list of SimulationResult
        One run per stretch of legs with the plant running (time series, balances, events).
    data : pandas.DataFrame
        The plant's time series of every run, on the mission's time [s] (the
        quadrature columns such as ``M_fuel`` count from the start of each run).
    inventories : pandas.DataFrame
        Against the mission's time [s]: ``M_fuel_left, M_fuel_burnt, M_lox_left, M_ox_evap,
        M_lox_leak, M_lox_vented, M_co2_stored, M_H2O`` [kg], ``E_useful, E_engine, E_comp`` [J],
        ``P_demand, P_useful, P_comp`` [W].
    status : str
        ``"completed"`` or ``"ended early"``.
    reason : str
        Why it ended early ("" if completed).
    t_end : float
        When the mission ended [s].
    params : Parameters
    wall_time : float
        [s]
    """

    mission: Mission
    points: list
    sims: list
    data: pd.DataFrame
    inventories: pd.DataFrame
    status: str
    reason: str
    t_end: float
    params: Parameters | None = None
    wall_time: float = 0.0

    @property
    def final(self) -> pd.Series:
        """The inventories and energies at the end."""
        return self.inventories.iloc[-1]

    @property
    def fluids(self):
        """The property backend the runs used."""
        return self.sims[0].model.fl if self.sims and self.sims[0].model is not None else None

    def __repr__(self) -> str:
        from ..result_views import bounded
        f = self.final if len(self.inventories) else {}
        E = f.get("E_useful", float("nan")) / 3.6e6
        why = f" ({self.reason})" if self.reason else ""
        return bounded(f"<MissionResult {self.mission.name!r}: {self.status}{why} at "
                       f"{self.t_end / 3600:.4g} h of {self.mission.duration / 3600:.4g} h; useful "
                       f"energy {E:.4g} kWh of {self.mission.E_useful / 3.6e6:.4g} kWh, fuel left "
                       f"{f.get('M_fuel_left', float('nan')):.4g} kg, LOX left "
                       f"{f.get('M_lox_left', float('nan')):.4g} kg; {len(self.sims)} "
                       f"run{'' if len(self.sims) == 1 else 's'}>")

    def summary_table(self) -> pd.DataFrame:
        """:meth:`summary` in display units (kWh, kW, kg, h, bar, degC): a tidy table
        ``quantity, value, unit, meaning``."""
        from ..result_views import quantity_frame
        from .report import COLUMNS
        units = {**COLUMNS, **SUMMARY_UNITS}
        items = []
        for k, v in self.summary().items():
            unit, meaning = units.get(k, ("", ""))
            if k == "m_boiloff_idle":  # kg/s of a slow boil-off: per day reads better
                items.append((k, v * 86400.0, "kg/day", meaning))
            elif k == "balance_worst":
                items.append((k, 100.0 * v, "%", meaning))
            else:
                items.append((k, v, unit, meaning))
        return quantity_frame(items)

    def _repr_html_(self) -> str:
        from ..result_views import frame_html
        return frame_html(self.summary_table(), repr(self).strip("<>"))

    def summary(self) -> dict:
        """Plain numbers of the run (SI)."""
        f, data = self.final, self.data
        d = {k: float(f[k]) for k in self.inventories.columns}
        d.update(status=self.status, reason=self.reason, t_end=self.t_end, duration=self.mission.duration,
                 E_demand=self.mission.E_useful, wall_time=self.wall_time,
                 m_boiloff_idle=boil_off_rate(self.params, max(leg.T_e for leg in self.mission.legs),
                                              self.fluids),
                 p_sc_max=float(data["p_sc"].max()), T_sc_min=float(data["T_sc"].min()),
                 balance_worst=max((abs(v["relative"]) for sim in self.sims for k, v in sim.balances.items()
                                    if "defect" not in k), default=float("nan")))
        return d


#: units and meanings of the :meth:`MissionResult.summary` entries that are not table columns
SUMMARY_UNITS = {
    "status": ("", "completed or ended early"), "reason": ("", "why it ended early"),
    "t_end": ("s", "when the mission ended"), "duration": ("s", "length of the legs"),
    "E_demand": ("J", "useful energy the legs ask for"), "wall_time": ("s", "wall-clock time of the runs"),
    "m_boiloff_idle": ("kg/s", "LOX boiled off with the plant stopped, at the warmest leg's sea water"),
    "p_sc_max": ("Pa", "highest CO2 vessel pressure"), "T_sc_min": ("K", "lowest CO2 vessel temperature"),
    "balance_worst": ("-", "worst relative error of the runs' conservation checks"),
}


def boil_off_rate(params: Parameters, T_e: float, fl=None) -> float:
    """LOX boiled off by the heat leak with the plant stopped [kg/s]: ``UA (T_e - T_so) / h_fg``
    at the LOX vessel's set pressure (the vapour is vented, none is drawn by the engine).
    `fl` is the property backend (default: a new one)."""
    from ..plant.heat_leaks import heat_leak
    from ..properties.fluids import default_fluids
    fl = fl or default_fluids()
    p_so = params.setpoints.p_so
    liq, vap = fl.saturation_p("O2", p_so, "liquid"), fl.saturation_p("O2", p_so, "vapour")
    return heat_leak(params.lox_vessel.UA_leak, T_e, liq.T) / (vap.h - liq.h)


def _inventories(m: Mission, data: pd.DataFrame, eta_gen: float, base: dict) -> pd.DataFrame:
    """Inventories of one run of the plant, on the mission's time, counted from `base`."""
    t = data.index.to_numpy(float)
    inv = pd.DataFrame(index=pd.Index(t + base["t"], name="t"))
    inv["M_fuel_burnt"] = base["fuel"] + data["M_fuel"].to_numpy()
    inv["M_fuel_left"] = m.M_fuel0 - inv["M_fuel_burnt"]
    inv["M_ox_evap"] = base["evap"] + data["M_ox_evap"].to_numpy()
    # liquid O2 the heat leak into the LOX vessel evaporates (Q_ox_s / h_fg, trapezoid between rows):
    # drawn by the engine while it runs; with the plant stopped it is vented (M_lox_vented)
    leak = (data["Q_ox_s"] / data["h_fg_so"]).to_numpy()
    inv["M_lox_leak"] = base["leak"] + np.concatenate([[0.0], np.cumsum(0.5 * (leak[1:] + leak[:-1])
                                                                         * np.diff(t))])
    inv["M_lox_vented"] = base["vented"]
    inv["M_lox_left"] = m.M_lox0 - inv["M_ox_evap"] - inv["M_lox_vented"]
    inv["M_co2_stored"] = base["co2"] + data["M_lcd"].to_numpy()
    inv["M_H2O"] = base["h2o"] + data["M_H2O"].to_numpy()
    inv["E_engine"] = base["E_engine"] + data["E_engine"].to_numpy()
    inv["E_comp"] = base["E_comp"] + data["E_comp"].to_numpy()
    inv["E_useful"] = eta_gen * inv["E_engine"] - inv["E_comp"]
    inv["P_demand"] = demand(replace(m, legs=base["legs"]), t)
    inv["P_useful"] = data["P_useful"].to_numpy()
    inv["P_comp"] = data["P_comp"].to_numpy()
    return inv


def _idle(m: Mission, leg, last: pd.Series, rate: float, t0: float) -> pd.DataFrame:
    """Two rows for a leg with the plant stopped: the LOX boils off and is vented."""
    rows = pd.DataFrame([last, last], index=pd.Index([t0, t0 + leg.duration], name="t"))
    rows.iloc[1, rows.columns.get_loc("M_lox_vented")] += rate * leg.duration
    rows.iloc[1, rows.columns.get_loc("M_lox_left")] -= rate * leg.duration
    rows[["P_demand", "P_useful", "P_comp"]] = 0.0
    return rows


def _stretches(m: Mission) -> list[tuple]:
    """The legs in stretches: ``("run", [legs...])`` of running legs, ``("idle", leg)``."""
    out: list = []
    for leg in m.legs:
        if leg.P_useful == 0.0:
            out.append(("idle", leg))
        elif out and out[-1][0] == "run":
            out[-1][1].append(leg)
        else:
            out.append(("run", [leg]))
    return out


def _ran_out(inv: pd.DataFrame, col: str) -> float | None:
    """Time [s] the inventory `col` reaches zero (linear between rows), None if it lasts."""
    left = inv[col].to_numpy()
    if left[-1] > 0.0:
        return None
    t = inv.index.to_numpy(float)
    k = int(np.argmax(left <= 0.0))
    return float(np.interp(0.0, [left[k], left[k - 1]], [t[k], t[k - 1]])) if k > 0 else float(t[0])


#: the folder in a mission's output folder holding its runs' chunks and restart states
PARTS = "mission.parts"


def parts_folder(out_dir: str | Path) -> Path:
    """Where a mission written to `out_dir` keeps its runs as they are computed."""
    return Path(out_dir) / PARTS


def run_mission(mission: Mission | str | Path, *, progress: bool | None = None,
                out_dir: str | Path | None = None, resume: bool = False) -> MissionResult:
    """Run a mission in time (see the module docstring).

    Each stretch of legs with the plant running is one scenario run from its
    stationary state; a leg of zero power stops the plant: its LOX boils off
    and is vented (:func:`boil_off_rate`), the other inventories hold.

    Parameters
    ----------
    mission : Mission, str or Path
        The mission, a TOML file or the name of a shipped mission.
    progress : bool, optional
        Progress bar on standard error (default: only on a terminal).
    out_dir : str or Path, optional
        The mission's output folder: each run of the plant streams its rows there as it is
        computed, in chunks with the state to restart from (``DIR/mission.parts/run-NN``,
        see :mod:`cryothermal.simulation.stream`), so a kill loses at most the rows since
        the last chunk.  The chunks stay until the caller has written the mission's files
        (:func:`finish_parts`).
    resume : bool
        With `out_dir`: go on from the chunks an interrupted run of the same mission left
        there (a finished run is read back, the interrupted one continued from its last
        chunk, the others computed); else start afresh.
    """
    wall = time.perf_counter()
    m = mission if isinstance(mission, Mission) else load_mission(mission)
    params = load_parameters(m.parameters)
    parts = _open_parts(out_dir, resume)
    running = [leg for leg in m.legs if leg.P_useful > 0.0]
    pts = iter(leg_points(replace(m, legs=tuple(running)), params) if running else [])
    points = [None if leg.P_useful == 0.0 else next(pts) for leg in m.legs]
    base = dict(t=0.0, fuel=0.0, evap=0.0, leak=0.0, vented=0.0, co2=m.M_co2_0, h2o=0.0,
                E_engine=0.0, E_comp=0.0)
    pieces, datas, sims, k = [], [], [], 0
    status, reason = "completed", ""
    for kind, what in _stretches(m):
        if kind == "idle":
            last = pieces[-1].iloc[-1] if pieces else _start_row(m, base)
            fl = sims[0].model.fl if sims else None
            pieces.append(_idle(m, what, last, boil_off_rate(params, what.T_e, fl), base["t"]))
            base.update(t=base["t"] + what.duration, vented=float(pieces[-1]["M_lox_vented"].iloc[-1]))
            k += 1
            continue
        lox_left = float(m.M_lox0 - base["evap"] - base["vented"])
        if lox_left <= 0.0:
            break
        sub = replace(m, legs=tuple(what), M_lox0=lox_left)
        sc = mission_scenario(sub, params, points[k:k + len(what)])
        sim = _simulate_stretch(sc, parts, len(sims) + 1, progress, resume)
        k += len(what)
        sims.append(sim)
        datas.append(sim.data.set_axis(sim.data.index + base["t"], axis=0))
        piece = _inventories(m, sim.data, params.mission.eta_gen, {**base, "legs": sub.legs})
        pieces.append(piece)
        _carry_over(base, piece)
        if sim.status != "completed":
            status, reason = "ended early", sim.message
            break
    inv, status, reason, t_end = _exhausted(m, pd.concat(pieces), status, reason)
    data = pd.concat(datas) if datas else pd.DataFrame()
    return MissionResult(m, points, sims, data, inv, status, reason, t_end, params,
                         time.perf_counter() - wall)


def _open_parts(out_dir: str | Path | None, resume: bool) -> Path | None:
    """The folder of the mission's runs (None without `out_dir`), its old chunks removed unless
    the mission is resumed."""
    parts = None if out_dir is None else parts_folder(out_dir)
    if parts is not None and os.path.lexists(parts):
        check_parts_folder_like(parts)
        if not resume:
            finish_parts(out_dir)
    return parts


def _simulate_stretch(sc, parts: Path | None, number: int, progress: bool | None, resume: bool):
    """The scenario of one stretch of running legs, simulated (streamed to run `number` of
    `parts`, kept there for the mission's files, when there is a parts folder)."""
    from ..simulation import simulate
    if parts is None:
        sim = simulate(sc, progress=progress)
    else:
        run_dir = parts / f"run-{number:02d}"
        if os.path.lexists(run_dir):
            check_parts_folder_like(run_dir)
        sim = simulate(sc, progress=progress, out_dir=run_dir, resume=resume, plots=False, write=False)
    return sim


def _carry_over(base: dict, piece: pd.DataFrame) -> None:
    """Update the inventories `base` the next stretch starts from to the end of `piece`."""
    last = piece.iloc[-1]
    base.update(t=float(piece.index[-1]), fuel=float(last["M_fuel_burnt"]), evap=float(last["M_ox_evap"]),
                leak=float(last["M_lox_leak"]), co2=float(last["M_co2_stored"]),
                h2o=float(last["M_H2O"]), E_engine=float(last["E_engine"]), E_comp=float(last["E_comp"]))


def _exhausted(m: Mission, inv: pd.DataFrame, status: str, reason: str):
    """The mission cut where the fuel (or, unless a run already stopped it, the LOX) ran out:
    ``(inventories, status, reason, t_end)``."""
    t_end = float(inv.index[-1])
    checks = [("M_fuel_left", f"the fuel is exhausted at t = {{:.6g}} s: the {m.M_fuel0:g} kg loaded "
                              f"([inventories] M_fuel0) have been burnt")]
    if not reason:
        # a run stops itself at the lox_exhausted limit; this finds the LOX boiled off while stopped
        checks.append(("M_lox_left", f"the LOX is exhausted at t = {{:.6g}} s: the {m.M_lox0:g} kg "
                                     f"loaded have been used or boiled off while the plant was stopped"))
    for col, why in checks:
        t_out = _ran_out(inv, col)
        if t_out is not None and t_out <= t_end:
            status, t_end, reason = "ended early", t_out, why.format(t_out)
            inv = inv[inv.index <= t_out]
    return inv, status, reason, t_end


def finish_parts(out_dir: str | Path) -> None:
    """Remove the chunks of a mission's runs in `out_dir` (its files are written)."""
    import shutil

    from ..simulation.stream import check_parts_folder
    d = parts_folder(out_dir)
    if os.path.lexists(d):
        check_parts_folder_like(d)
        for run_dir in sorted(d.glob("run-*")):
            check_parts_folder(run_dir)
        shutil.rmtree(d, ignore_errors=True)


def check_parts_folder_like(d: Path) -> None:
    """Refuse a link or a file in place of the runs' folder `d` (never followed)."""
    import stat

    from ..errors import InputError
    st = os.lstat(d)
    if stat.S_ISLNK(st.st_mode) or not stat.S_ISDIR(st.st_mode):
        raise InputError(f"'{d}' is not a real folder (a link or a file); remove it or choose another "
                         f"output folder")


def _start_row(m: Mission, base: dict) -> pd.Series:
    """The inventories at the start (a mission that begins with the plant stopped)."""
    return pd.Series({"M_fuel_burnt": 0.0, "M_fuel_left": m.M_fuel0, "M_ox_evap": 0.0, "M_lox_leak": 0.0,
                      "M_lox_vented": 0.0, "M_lox_left": m.M_lox0, "M_co2_stored": m.M_co2_0, "M_H2O": 0.0,
                      "E_engine": 0.0, "E_comp": 0.0, "E_useful": 0.0, "P_demand": 0.0, "P_useful": 0.0,
                      "P_comp": 0.0})


def demand(m: Mission, t: np.ndarray) -> np.ndarray:
    """Useful power the profile of running legs `m.legs` asks for at times `t` [W] (ramps linear)."""
    sig = _table(m, [leg.P_useful for leg in m.legs])
    return np.array([sig.value(float(v)) for v in t])
