"""Time-domain simulation of a scenario: model + scenario + integrator, and its outputs.

:func:`simulate` runs a :class:`~cryothermal.experiments.Scenario` (or a TOML
file, or the name of a shipped example):

1. the parameter set with the scenario's overrides, its environment and set
   points taken from the inputs at ``t = 0``;
2. the initial state: the stationary solution for the inputs at ``t = 0``
   (:func:`~cryothermal.solvers.solve_stationary`), with the controller
   states and biases that make it stationary;
3. the integration (:mod:`cryothermal.solvers.dynamic`) with the scenario's
   method and options;
4. the auxiliaries at every output row, the inventories, and the stationary
   solution computed directly for the inputs at the end, to compare with.

The result holds the time series as a pandas DataFrame (SI, speeds in rpm,
one column per symbol) and writes it with its units, the stationary states
and PNG plots (:meth:`SimulationResult.write`).
"""

from __future__ import annotations

import math
import time
from dataclasses import replace
from pathlib import Path

import pandas as pd

from ..errors import CryothermalError
from ..experiments import INPUTS, Scenario, load_scenario
from ..model import CryothermalModel, Inputs
from ..parameters import Parameters
from ..progress import ProgressBar
from ..solvers.dynamic import QUADRATURES, PlantODE, integrate
from ..solvers.integrators import FIXED_STEP
from ..solvers.integrators.common import Event
from ..solvers.stationary import solve_stationary, stationary_fixed_vent
from ..states import N_STATES
from .result import SimulationResult, frame_row, inventory_balances, order_columns, split_jumps
from .stream import SeriesStream, fingerprint, load_restart


class SimulationProgress(ProgressBar):
    """The progress bar over simulated time: ``bar(t)`` moves it to time `t` [s]."""

    def __init__(self, t_end: float, enabled: bool | str | None = None, stream=None):
        super().__init__(t_end, "simulate", enabled, stream)

    def __call__(self, t: float) -> None:
        self.set(t, f"t = {t:.5g} / {self.total:.5g} s")



class ScenarioSchedule:
    """The scenario's inputs as :class:`~cryothermal.model.Inputs` over time.

    Parameters
    ----------
    scenario : Scenario
        The run.
    params : Parameters
        Parameter set (defaults of the inputs the scenario does not give).
    base : Inputs
        Inputs with the controller biases of the initial stationary state.
    """

    def __init__(self, scenario: Scenario, params: Parameters, base: Inputs):
        self.signals = {k: scenario.signal(k, params) for k in INPUTS}
        self.base = base
        self._bp = scenario.breakpoints()
        self._last: tuple = (None, None)     # ((t, left), Inputs) of the last call of at()

    def at(self, t: float, left: bool = False) -> Inputs:
        """Inputs at time `t` [s] (the values before a jump if `left`)."""
        if (t, left) == self._last[0]:     # asked again at one t (Jacobian columns, events, rows)
            return self._last[1]
        s = self.signals
        u = replace(self.base, n_set=s["n_set"].value(t, left), C_r=s["C_r"].value(t, left),
                    T_e=s["T_e"].value(t, left), g_sox_set=s["g_sox_set"].value(t, left),
                    p_c_set=s["p_c_set"].value(t, left), p_so_set=s["p_so_set"].value(t, left),
                    dn_set_dt=s["n_set"].slope(t, left), dT_e_dt=s["T_e"].slope(t, left))
        self._last = ((t, left), u)
        return u

    def breakpoints(self) -> list[float]:
        return list(self._bp)


def params_at(params: Parameters, schedule: ScenarioSchedule, t: float, left: bool = False) -> Parameters:
    """The parameter set with the environment and set points of the inputs at time `t`."""
    s = schedule.signals
    return params.replace(environment={"T_e": s["T_e"].value(t, left)},
                          setpoints={"g_sox": s["g_sox_set"].value(t, left),
                                     "p_c": s["p_c_set"].value(t, left),
                                     "p_so": s["p_so_set"].value(t, left)})



def simulate(scenario: Scenario | str | Path, *, progress: bool | str | None = None,
             model: CryothermalModel | None = None, out_dir: str | Path | None = None,
             resume: bool = False, plots: bool | dict | None = None, duration=None,
             write: bool = True,
             **solver) -> SimulationResult:
    """Run a scenario.

    Parameters
    ----------
    scenario : Scenario, str or Path
        The scenario, a TOML file, or the name of a shipped example.
    progress : bool or str, optional
        Draw a progress bar on standard error (``True``/``"always"``, ``False``/``"never"``);
        by default (``None``/``"auto"``) only if it is a terminal.
    model : CryothermalModel, optional
        A model to reuse for its property backend (its parameters are not used:
        the scenario's are).
    out_dir : str or Path, optional
        Output folder: the time series is written there in chunks as it is
        computed, with the state to restart from (:mod:`.stream`), and every
        output file at the end (:meth:`SimulationResult.write`).
    resume : bool
        With `out_dir`: go on from the last chunk an earlier, interrupted run
        of the same scenario and parameters left there (else start afresh).
    plots : bool or dict, optional
        With `out_dir`: write the plots (default: the scenario's choice); a
        dict gives the options of :func:`cryothermal.studies.figures.plot_run`.
    duration : float or pint.Quantity, optional
        Simulated time [s] instead of the scenario's (a Quantity in any unit of time).
    write : bool
        With `out_dir`: write the output files at the end and remove the chunks (default).
        False keeps the chunks and the restart state at the end instead, for a caller that
        writes its own outputs (a mission): run again with `resume`, the run is then read
        back from them without integrating again.
    **solver
        Overrides of the scenario's solver options (``method``, ``rtol``,
        ``max_step``, ``time_steps``, ``output_interval``; numbers in s, or Quantities).

    Returns
    -------
    SimulationResult
        Also when the run stopped early (``status == "stopped"``, ``message``
        says why): the data up to that time are in it.

    Raises
    ------
    InputError
        Invalid scenario, or a start outside what the plant can do.
    """
    wall = time.perf_counter()
    scenario = _scenario_with(scenario, duration, solver)
    params = scenario.validate()
    f = scenario.f if scenario.f is not None else params.case.f
    p0, model, stream, restart, start = _start(scenario, params, model, f, out_dir, resume)
    base = replace(start.inputs, f_set=f if scenario.vent_law == "scheduled" else None)
    schedule = ScenarioSchedule(scenario, params, base)
    T = scenario.duration
    bar = SimulationProgress(T, progress)
    ode = PlantODE(model, schedule, scenario.lox_valve, progress=bar, limits=scenario.limits)
    ode.row_sink = lambda rec, k: _stream_row(stream, ode, params, rec, k)
    traj, t0 = _integrate(ode, scenario, start, restart, stream, bar)
    data, balances = _run_data(stream, model, traj, restart, t0)
    data, jumps = split_jumps(data)
    end, note = _end_stationary(scenario, params, schedule, model, base, f, float(traj.t[-1]))
    res = SimulationResult(scenario, data, start, end, note, traj.status, traj.message, traj,
                           params=p0, model=model, jumps=jumps)
    res.balances = balances
    res.wall_time = time.perf_counter() - wall
    if out_dir is not None and write:
        res.files = res.write(out_dir, plots)
        stream.finish()
    return res


def _scenario_with(scenario: Scenario | str | Path, duration, solver: dict) -> Scenario:
    """The scenario (loaded if a file or an example's name) with the duration and solver options
    given to :func:`simulate` on top of its own."""
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    if duration is not None:
        scenario = scenario.replace(duration=duration)
    if solver:
        scenario = scenario.replace(solver=solver)
    return scenario


def _start(scenario: Scenario, params: Parameters, model: CryothermalModel | None, f: float,
           out_dir, resume: bool):
    """The run's parameters and model at t = 0, its stream of rows and the saved run to resume
    (:func:`_open_stream`), and the stationary state it starts from.

    Returns
    -------
    tuple
        ``(p0, model, stream, restart, start)``.
    """
    fluids = model.fl if model is not None else None
    dummy = ScenarioSchedule(scenario, params, None)
    p0 = params_at(params, dummy, 0.0)
    model = CryothermalModel(p0, fluids)
    # the restart state checked (and the folder's old chunks removed) before any computing
    stream, restart = _open_stream(out_dir, resume, scenario, params, N_STATES + len(QUADRATURES),
                                   scenario.duration)
    s0 = dummy.signals
    n0, C0 = s0["n_set"].value(0.0), s0["C_r"].value(0.0)
    try:
        start = solve_stationary(model, n0, C0, f)
    except CryothermalError as exc:
        raise type(exc)(f"{scenario.source or scenario.name}: no stationary state to start from at "
                        f"n_set = {n0:g} rpm, C_r = {C0:g} N m: {exc}") from None
    return p0, model, stream, restart, start


def _integrate(ode: PlantODE, scenario: Scenario, start, restart, stream: SeriesStream, bar):
    """Integrate from the stationary start (or the restart state) to the scenario's end, the
    rows computed so far saved if it is interrupted or crashes: ``(trajectory, t0)``."""
    T = scenario.duration
    so = scenario.solver
    out_int = so.output_interval or _default_interval(T)
    kw = dict(valve0=scenario.lox_valve_initial == "open", output_interval=out_int)
    if so.method in FIXED_STEP:
        kw["time_steps"] = so.time_steps
    else:
        kw.update(rtol=so.rtol, max_step=so.max_step)
    y0, t0 = start.x, 0.0
    if restart is not None:
        y0, t0 = restart[0]["y"], float(restart[0]["t"])
        kw["valve0"] = bool(restart[0]["valve"])
    try:
        traj = integrate(ode, y0, t0, T, method=so.method, **kw)
    except BaseException:
        stream.save()  # an interrupt or a crash: keep every row computed so far
        raise
    finally:
        bar.close()
    return traj, t0


def _run_data(stream: SeriesStream, model: CryothermalModel, traj, restart, t0: float):
    """The run's rows (the resumed run's saved ones first) and the inventory balances of the
    part integrated now: ``(data, balances)``."""
    data = order_columns(stream.frame())
    balances = inventory_balances(model, traj, data.iloc[len(data) - len(traj.t):])
    if restart is not None:
        saved = restart[1].reindex(columns=data.columns)
        data = pd.concat([saved, data.iloc[1:]])  # the first row again is the restart's
        traj.events[:0] = [Event(float(t), str(k)) for t, k in restart[0]["events"]]
        traj.stats["resumed_at"] = t0
    return data, balances


def _open_stream(out_dir, resume: bool, scenario: Scenario, params: Parameters, n_y: int, t_end: float):
    """The stream of a run's rows, and the saved run to resume (or None).

    Without an output folder the rows are kept in memory only.
    """
    if out_dir is None:
        return SeriesStream(None), None
    from ..studies.executor import params_key
    key = fingerprint(scenario, params_key(params))
    stream = SeriesStream(out_dir, key)
    restart = load_restart(out_dir, key, n_y, t_end) if resume else None
    if restart is None:
        stream.start_fresh()
    else:
        # the rows already on disk stay; the stream goes on numbering its chunks after them
        stream.n_parts = int(restart[0]["parts"])
        stream.n_rows = int(restart[0]["rows"])
    return stream, restart


def _stream_row(stream: SeriesStream, ode: PlantODE, params: Parameters, rec, k: int) -> None:
    """Hand row `k` of the recorder to the stream, with the run's state at it.

    A row whose auxiliaries were not captured is evaluated (``PlantODE.auxiliaries``: the
    compiled right-hand side on the tables) with the stream's own warm start, so that
    evaluating rows never changes the integration.
    """
    t = rec.t[k]
    run_warm, n_eval = ode.warm, ode.n_eval
    ode.warm = stream.warm
    try:
        row = frame_row(ode, params, t, rec.y[k], rec.valve[k], rec.left[k], rec.aux[k])
        stream.warm = ode.warm
    finally:
        ode.warm, ode.n_eval = run_warm, n_eval
    state = {"t": t, "y": rec.y[k].tolist(), "valve": bool(rec.valve[k] != 0.0),
             "events": [[e.t, e.kind] for e in rec.events]}
    stream.add(t, row, state)


def _end_stationary(scenario: Scenario, params: Parameters, schedule: ScenarioSchedule,
                    model: CryothermalModel, base: Inputs, f: float, t_last: float):
    """The stationary solution for the inputs at the end of a run, and how it was found."""
    end, note = None, ""
    try:
        p_end = params_at(params, schedule, t_last, left=True)
        m_end = CryothermalModel(p_end, model.fl)
        u_end = schedule.at(t_last, left=True)
        if scenario.vent_law == "scheduled":
            end = solve_stationary(m_end, u_end.n_set, u_end.C_r, f)
            note = (f"stationary solution for the inputs at t = {t_last:g} s (n_set = {u_end.n_set:g} rpm, "
                    f"C_r = {u_end.C_r:g} N m, f = {f:g})")
        else:
            end = stationary_fixed_vent(m_end, u_end.n_set, u_end.C_r, base.y_iox_set, base.x0_VI, f)
            # the vent loop's set point and bias there are the fixed constants of the start
            a = m_end.evaluate(end.x, replace(end.inputs, y_iox_set=base.y_iox_set, x0_VI=base.x0_VI),
                               m_ox_guess=end["m_ox"])
            end.values.update({k: a[k] for k in ("p_sc_set", "y_iox_set", "x0_VI")})
            note = (f"stationary solution for the inputs at t = {t_last:g} s with the vent loop's "
                    f"constants of the start (f = {end['f']:.6g} there)")
    except CryothermalError as exc:
        note = f"no stationary solution for the inputs at t = {t_last:g} s: {exc}"
    return end, note


def _default_interval(T: float) -> float:
    """About 500 rows, at a round interval [s]."""
    raw = T / 500.0
    mag = 10.0 ** math.floor(math.log10(raw))
    for m in (1.0, 2.0, 5.0, 10.0):
        if raw <= m * mag:
            return m * mag
    return 10.0 * mag
