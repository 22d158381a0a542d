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

import json
import math
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from .errors import CryothermalError, OperatingPointError
from .experiments import INPUTS, Scenario, load_scenario
from .io import atomic_write_bytes, atomic_write_text, figure_png
from .model import STATE_UNITS, STATES, CryothermalModel, Inputs
from .nomenclature import SYMBOLS
from .parameters import Parameters
from .progress import ProgressBar
from .solvers.dynamic import QUAD_NAMES, QUADRATURES, PlantODE, SimulationStopped, Trajectory, integrate
from .solvers.stationary import StationaryResult, solve_stationary

#: units and meanings of the columns that are not in :data:`cryothermal.nomenclature.SYMBOLS`
EXTRA_COLUMNS = {
    "t": ("s", "time since the start"),
    "vlox_state": ("-", "LOX valve state: 1 open, 0 shut (NaN with the averaged valve)"),
    "g_sox_set": ("-", "set point of the O2 mass fraction at the engine inlet"),
    "p_c_set": ("Pa", "set point of the closed-loop pressure"),
    "p_so_set": ("Pa", "set point (band centre) of the LOX vessel pressure"),
    **{q[0]: (q[2], q[3]) for q in QUADRATURES},
    **{f"d{s}_dt": ("1/s" if u == "-" else f"{u}/s", f"time derivative of the state {s}")
       for s, u in zip(STATES, STATE_UNITS)},
}
#: columns that lead the time series, in this order (the states first)
LEADING = STATES + ("n_set", "C_r", "C_m", "g_r", "P_engine", "P_useful", "P_comp", "CLF", "m_fuel",
                    "m_ox", "m_de", "f", "m_i", "m_lcd", "x_OCV", "x_VI", "V_c", "vlox", "vlox_state",
                    "T_3", "T_ex", "p_pcd", "p_sc_set", "g_iox", "g_deox", "T_e")


class SimulationProgress(ProgressBar):
    """The progress bar over simulated time: ``bar(t)`` moves it to time `t` [s]."""

    def __init__(self, t_end: float, enabled: bool | None = None, stream=None):
        super().__init__(t_end, "simulate", None if enabled is None else bool(enabled), stream)

    def __call__(self, t: float) -> None:
        self.set(t, f"t = {t:.5g} / {self.total:.5g} s")


def unit_of(col: str) -> str:
    """SI unit of a time-series column."""
    if col in EXTRA_COLUMNS:
        return EXTRA_COLUMNS[col][0]
    s = SYMBOLS.get(col)
    return s.unit if s else ""


def meaning_of(col: str) -> str:
    """Meaning of a time-series column."""
    if col in EXTRA_COLUMNS:
        return EXTRA_COLUMNS[col][1]
    s = SYMBOLS.get(col)
    return s.meaning if s else ""


# ---------------------------------------------------------------------------------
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

    def at(self, t: float, left: bool = False) -> Inputs:
        """Inputs at time `t` [s] (the values before a jump if `left`)."""
        s = self.signals
        return replace(self.base, n_set=s["n_set"].value(t, left), C_r=s["C_r"].value(t, left),
                       T_e=s["T_e"].value(t, left), g_sox_set=s["g_sox_set"].value(t, left),
                       p_c_set=s["p_c_set"].value(t, left), p_so_set=s["p_so_set"].value(t, left),
                       dn_set_dt=s["n_set"].slope(t, left), dT_e_dt=s["T_e"].slope(t, left))

    def breakpoints(self) -> list[float]:
        return list(self._bp)


def params_at(params: Parameters, schedule: ScenarioSchedule, t: float, left: bool = False) -> Parameters:
    """The parameter set with the environment and set points of the inputs at time `t`."""
    s = schedule.signals
    return params.replace(environment={"T_e": s["T_e"].value(t, left)},
                          setpoints={"g_sox": s["g_sox_set"].value(t, left),
                                     "p_c": s["p_c_set"].value(t, left),
                                     "p_so": s["p_so_set"].value(t, left)})


def stationary_fixed_vent(model: CryothermalModel, n: float, C_r: float, y_iox_set: float,
                          x0_VI: float, f_guess: float) -> StationaryResult:
    """Stationary state with the vent loop's set point and bias held constant.

    With ``vent_law = "fixed"`` the flow coefficient is an outcome: the
    stationary state is the one at the f whose vent opening satisfies the P
    law with the given constants, ``x_VI = x0_VI + Kp_sc (p_sc - p_pcd / (1 -
    y_iox_set))``.  It is found by a root search on f, one stationary solution
    per trial.

    Parameters
    ----------
    model : CryothermalModel
        The plant (set points and environment of the point).
    n, C_r : float
        Speed [rpm] and load torque [N m].
    y_iox_set, x0_VI : float
        The vent loop's constants [-].
    f_guess : float
        Where to start the search [-].
    """
    Kp = model.p.controllers.Kp_sc
    cache: dict = {}

    def resid(f):
        r = solve_stationary(model, n, C_r, f)
        cache[f] = r
        law = x0_VI + Kp * (r["p_sc"] - r["p_pcd"] / (1.0 - y_iox_set))
        return r["x_VI"] - min(max(law, 0.0), 1.0)

    a = f_guess
    ra = resid(a)
    if ra == 0.0:
        return cache[a]
    step = 0.05
    for _ in range(40):
        b = a + (step if ra < 0 else -step)
        b = max(b, 1.0 + 1e-3)
        try:
            rb = resid(b)
        except CryothermalError:
            step /= 2.0
            continue
        if ra * rb <= 0.0:
            f_star = brentq(resid, min(a, b), max(a, b), xtol=1e-12, rtol=1e-12)
            return cache.get(f_star) or solve_stationary(model, n, C_r, f_star)
        a, ra = b, rb
        step *= 1.6
    raise OperatingPointError(f"no stationary state with the fixed vent-loop constants at n = {n:g} rpm, "
                              f"C_r = {C_r:g} N m (no flow coefficient f satisfies the P law)")


# ---------------------------------------------------------------------------------
# ---------------------------------------------------------------------------------
@dataclass
class SimulationResult:
    """A finished (or stopped) run.

    Attributes
    ----------
    scenario : Scenario
        What was run.
    data : pandas.DataFrame
        The time series, one row per output time (index ``t`` [s]; a
        discontinuity gives two rows at one time), one column per symbol, SI
        units (speeds in rpm): the 12 states, the auxiliaries, the inventories.
    start : StationaryResult
        The stationary state the run started from.
    end : StationaryResult or None
        The stationary solution computed directly for the inputs at the end
        (None if there is none; `end_note` says why).
    end_note : str
        How `end` was computed, or why it is missing.
    status : str
        ``"completed"`` or ``"stopped"``.
    message : str
        Why the run stopped ("" if completed).
    trajectory : Trajectory
        The integrator's raw output (states and quadratures, events, counts).
    balances : dict
        Conservation checks (see :func:`inventory_balances`).
    wall_time : float
        Wall-clock time of the run [s].
    params : Parameters or None
        The parameter set of the run (overrides applied, environment and set
        points of the start).
    model : CryothermalModel or None
        The model the run used.
    """

    scenario: Scenario
    data: pd.DataFrame
    start: StationaryResult
    end: StationaryResult | None
    end_note: str
    status: str
    message: str
    trajectory: Trajectory
    balances: dict = field(default_factory=dict)
    wall_time: float = 0.0
    params: Parameters | None = None
    model: CryothermalModel | None = None

    @property
    def units(self) -> dict[str, str]:
        """SI unit of every column."""
        return {c: unit_of(c) for c in ["t"] + list(self.data.columns)}

    def to_xarray(self):
        """The time series as an :class:`xarray.Dataset` (see :mod:`cryothermal.xarray_io`)."""
        from .xarray_io import timeseries_to_xarray
        return timeseries_to_xarray(self)

    @property
    def final(self) -> pd.Series:
        """The last row of the time series."""
        return self.data.iloc[-1]

    def stationary_table(self) -> pd.DataFrame:
        """Stationary state before (the start) and after (direct solution for the final
        inputs), beside the simulated end state; SI units."""
        rows = []
        last = self.final
        names = [c for c in self.data.columns if c in self.start.values]
        for k in names:
            st = self.start.values.get(k)
            if not isinstance(st, (int, float)):
                continue
            en = self.end.values.get(k) if self.end is not None else math.nan
            sim = float(last[k])
            rel = (sim - en) / max(abs(en), 1e-30) if en is not None and math.isfinite(en) else math.nan
            rows.append({"symbol": k, "unit": unit_of(k), "start": float(st), "end_simulated": sim,
                         "end_stationary": float(en) if en is not None else math.nan,
                         "relative_difference": rel, "meaning": meaning_of(k)})
        return pd.DataFrame(rows)

    def settling_error(self) -> dict[str, float]:
        """Relative difference of each state at the end from the direct stationary solution."""
        if self.end is None:
            return {}
        x = self.trajectory.y[-1, :len(STATES)]
        return {s: float((x[k] - self.end.x[k]) / max(abs(self.end.x[k]), 1e-3))
                for k, s in enumerate(STATES)}

    def summary(self) -> dict:
        """What the run did, as plain data (written to ``summary.json``)."""
        tr = self.trajectory
        ev = {}
        for e in tr.events:
            ev[e.kind] = ev.get(e.kind, 0) + 1
        settle = self.settling_error()
        return {
            "scenario": self.scenario.name, "source": self.scenario.source,
            "description": self.scenario.description,
            "status": self.status, "message": self.message,
            "t_start": 0.0, "t_end": float(self.data.index[-1]), "duration": self.scenario.duration,
            "method": self.scenario.solver.method, "lox_valve": self.scenario.lox_valve,
            "vent_law": self.scenario.vent_law,
            "events": ev, "first_events": [[e.t, e.kind] for e in tr.events[:20]],
            "stats": {k: (int(v) if isinstance(v, (int, np.integer)) else
                          float(v) if isinstance(v, (float, np.floating)) else v)
                      for k, v in tr.stats.items()},
            "wall_time": self.wall_time,
            "end_stationary": self.end_note,
            "settling_error_max": max((abs(v) for v in settle.values()), default=None),
            "balances": self.balances,
        }

    def write(self, out_dir: str | Path, plots: bool | None = None) -> list[Path]:
        """Write the results into `out_dir` (created if needed).

        Files
        -----
        ``timeseries.csv``
            One row per output time, column ``t`` [s] then one column per
            symbol, SI units (speeds in rpm).
        ``units.csv``
            ``symbol, unit, meaning`` of every column of ``timeseries.csv``.
        ``stationary.csv``
            ``symbol, unit, start, end_simulated, end_stationary,
            relative_difference, meaning``: the stationary state the run started
            from, the simulated end state and the stationary solution for the
            final inputs.
        ``events.csv``
            ``t, kind``: LOX valve switches and the stop, if any.
        ``summary.json``
            Status, message, counts, wall time, conservation checks.
        ``plots/*.png``
            Engine, gas loop, CO2 vessel, LOX vessel and inventories over time.

        Returns
        -------
        list of Path
            The files written.
        """
        out = Path(out_dir)
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise CryothermalError(f"cannot create the output directory '{out}': {exc}") from None
        files = []
        ts = out / "timeseries.csv"
        atomic_write_text(ts, self.data.to_csv(index=True, index_label="t", float_format="%.10g"))
        files.append(ts)
        un = out / "units.csv"
        atomic_write_text(un, pd.DataFrame([{"symbol": c, "unit": unit_of(c), "meaning": meaning_of(c)}
                                            for c in ["t"] + list(self.data.columns)]).to_csv(index=False))
        files.append(un)
        st = out / "stationary.csv"
        atomic_write_text(st, self.stationary_table().to_csv(index=False, float_format="%.10g"))
        files.append(st)
        ev = out / "events.csv"
        atomic_write_text(ev, pd.DataFrame([{"t": e.t, "kind": e.kind} for e in self.trajectory.events],
                                           columns=["t", "kind"]).to_csv(index=False, float_format="%.10g"))
        files.append(ev)
        sm = out / "summary.json"
        atomic_write_text(sm, json.dumps(self.summary(), indent=1, default=float))
        files.append(sm)
        if self.scenario.plots if plots is None else plots:
            files += plot_run(self, out / "plots")
        return files


# ---------------------------------------------------------------------------------
#: the plots: file -> panels of (title, [(column, label)], display unit of the first column)
PLOTS = {
    "engine": [
        ("engine speed", [("n", "n"), ("n_set", "n_set")]),
        ("torque", [("C_r", "C_r (load)"), ("C_m", "C_m (engine)")]),
        ("fuel rack", [("g_r", "g_r")]),
        ("power", [("P_engine", "P_engine"), ("P_useful", "P_useful"), ("P_comp", "P_comp")]),
    ],
    "gas_loop": [
        ("O2 at the engine inlet", [("g_sox", "g_sox"), ("g_sox_set", "set point")]),
        ("closed-loop and OMM pressure", [("p_c", "p_c"), ("p_c_set", "p_c set point"), ("p_b", "p_b")]),
        ("compressor speed", [("n_c", "n_c")]),
        ("flows", [("m_de", "m_de"), ("m_ox", "m_ox"), ("m_i", "m_i"), ("m_lcd", "m_lcd")]),
        ("valve openings", [("x_OCV", "x_OCV"), ("x_VI", "x_VI")]),
        ("flow coefficient", [("f", "f")]),
    ],
    "co2_vessel": [
        ("CO2 vessel pressure", [("p_sc", "p_sc"), ("p_sc_set", "set point"), ("p_pcd", "p_pcd")]),
        ("CO2 vessel temperature", [("T_sc", "T_sc"), ("T_cs", "T_cs (OSH outlet)")]),
        ("vent gas O2", [("g_iox", "g_iox"), ("g_deox", "g_deox")]),
        ("O2 temperature after the OSH", [("T_3", "T_3")]),
    ],
    "lox_vessel": [
        ("LOX vessel pressure", [("p_so", "p_so"), ("p_so_set", "set point")]),
        ("LOX valve", [("vlox", "vlox")]),
        ("O2 flows", [("m_ox", "m_ox (to the OMM)"), ("m_ox_evap", "m_ox_evap (boiled off)")]),
        ("evaporator duty", [("Q_ev", "Q_ev")]),
    ],
    "inventories": [
        ("since the start", [("M_ox_evap", "LOX used"), ("M_lcd", "CO2 stored"), ("M_H2O", "water drained"),
                             ("M_fuel", "fuel burnt")]),
        ("energy since the start", [("E_engine", "engine work"), ("E_comp", "compressor energy")]),
    ],
}
_DISPLAY_ALIAS = {"g_sox_set": "g_sox", "p_c_set": "p_c", "p_so_set": "p_so", "n_set": "n"}
_EXTRA_DISPLAY = {"M_ox_evap": ("kg", 1.0, 0.0), "M_lcd": ("kg", 1.0, 0.0), "M_H2O": ("kg", 1.0, 0.0),
                  "M_fuel": ("kg", 1.0, 0.0), "E_engine": ("kWh", 1.0 / 3.6e6, 0.0),
                  "E_comp": ("kWh", 1.0 / 3.6e6, 0.0), "P_useful": ("kW", 1e-3, 0.0)}


def _display(col: str) -> tuple[str, float, float]:
    """Engineering unit, scale and offset of a column for plots."""
    if col in _EXTRA_DISPLAY:
        return _EXTRA_DISPLAY[col]
    s = SYMBOLS.get(_DISPLAY_ALIAS.get(col, col))
    if s is None:
        return unit_of(col), 1.0, 0.0
    return s.display, s.scale, s.offset


def plot_run(res: SimulationResult, folder: str | Path) -> list[Path]:
    """PNG plots of the main variables of a run (matplotlib, Agg canvas).

    Parameters
    ----------
    res : SimulationResult
        The run.
    folder : str or Path
        Where to write (created if needed).

    Returns
    -------
    list of Path
        The files written: ``engine.png``, ``gas_loop.png``, ``co2_vessel.png``,
        ``lox_vessel.png``, ``inventories.png``.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    df = res.data
    t = df.index.to_numpy(float)
    span = t[-1] - t[0] if len(t) > 1 else 1.0
    t_unit, t_div = ("h", 3600.0) if span > 7200 else (("min", 60.0) if span > 600 else ("s", 1.0))
    files = []
    for name, panels in PLOTS.items():
        panels = [(title, [(c, lab) for c, lab in cols if c in df.columns]) for title, cols in panels]
        panels = [p for p in panels if p[1]]
        ncol = 2
        nrow = (len(panels) + 1) // 2
        fig = Figure(figsize=(11, 2.9 * nrow))
        FigureCanvasAgg(fig)
        axes = fig.subplots(nrow, ncol, squeeze=False, sharex=True)
        for ax, (title, cols) in zip(axes.flat, panels):
            unit, sc, off = _display(cols[0][0])
            for c, lab in cols:
                u2, sc2, off2 = _display(c)
                style = "--" if "set" in lab else "-"
                ax.plot(t / t_div, df[c].to_numpy(float) * sc2 + off2, style, lw=1.2, label=lab)
            if name == "lox_vessel" and title == "LOX vessel pressure" and res.params is not None:
                half = 0.5 * res.params.controllers.dp_so_band
                for sgn in (-1.0, 1.0):
                    ax.plot(t / t_div, (df["p_so_set"].to_numpy(float) + sgn * half) * sc + off, ":",
                            color="grey", lw=1.0, label="band" if sgn > 0 else None)
            ax.set_title(title, fontsize=10)
            ax.set_ylabel(unit)
            ax.grid(True, alpha=0.3)
            if len(cols) > 1:
                ax.legend(fontsize=8)
        for ax in axes.flat[len(panels):]:
            ax.set_visible(False)
        for ax in axes[-1]:
            ax.set_xlabel(f"t [{t_unit}]")
        status = "" if res.status == "completed" else f" - stopped at t = {t[-1]:.4g} s"
        fig.suptitle(f"{res.scenario.name}{status}", fontsize=11)
        fig.subplots_adjust(left=0.08, right=0.98, bottom=0.5 / nrow / 2.9 + 0.06 / nrow,
                            top=1.0 - 0.7 / (2.9 * nrow), hspace=0.4, wspace=0.18)
        path = folder / f"{name}.png"
        atomic_write_bytes(path, figure_png(fig, 90))
        files.append(path)
    return files


# ---------------------------------------------------------------------------------
def inventory_balances(model: CryothermalModel, traj: Trajectory, data: pd.DataFrame) -> dict:
    """Conservation checks over a run: inventories against the integrals of the flows.

    For each gas volume, the change of its inventory computed from the state
    at the end and at the start (:meth:`CryothermalModel.inventories`) is
    compared with the integral of its net inflow; plant-wide, the O2 fed from
    the LOX vessel, the CO2 stored and the water drained are compared with
    what the fuel burnt forms and the gas inventories took up.  Each error is
    given relative to the gross amount that passed (the scale).

    Returns
    -------
    dict
        ``{check: {"error": kg, "scale": kg, "relative": -}}``.
    """
    fu = model.fuel
    if len(data) < 2:
        return {}
    u = {}
    inv = []
    for k in (0, len(traj.t) - 1):
        row = data.iloc[k]
        aux = {"g_deox": float(row["g_deox"]), "M_ws": float(row["M_ws"])}
        inv.append(model.inventories(traj.y[k, :len(STATES)], aux))
    d = {k: inv[1][k] - inv[0][k] for k in inv[0]}
    q = dict(zip(QUAD_NAMES, traj.y[-1, len(STATES):] - traj.y[0, len(STATES):]))
    t = data.index.to_numpy(float)

    def integral(col):
        v = data[col].to_numpy(float)
        return float(np.sum(0.5 * (v[1:] + v[:-1]) * np.diff(t)))

    m_s, m_e1, m_de, m_ox = (integral(c) for c in ("m_s", "m_e1", "m_de", "m_ox"))
    checks = {
        "OMM gas": (d["M_b"] - q["I_b"], m_s),
        "OMM O2": (d["M_box"] - q["I_box"], m_s),
        "separator gas": (d["M_ws"] - q["I_ws"], m_e1),
        "CO2 vessel O2": (d["M_vox"] - q["I_vox"], m_de),
        "CO2 vessel CO2 vapour": (d["M_vcd"] - q["I_vcd"], m_de),
        "LOX vessel vapour": (d["M_oxg"] - q["I_oxg"], m_ox),
        "LOX used (O2)": (q["M_ox_evap"] - d["M_oxg"] - fu.a_O2 * q["M_fuel"] - d["O2_gas"]
                          + q["I_ws_defect"], q["M_ox_evap"]),
        "CO2 stored": (fu.b_CO2 * q["M_fuel"] - q["M_lcd"] - d["CO2_gas"] - q["I_ws_defect"],
                       fu.b_CO2 * q["M_fuel"]),
        "water drained": (q["M_H2O"] - fu.c_H2O * q["M_fuel"], fu.c_H2O * q["M_fuel"]),
        "total mass": (q["M_fuel"] + q["M_ox_evap"] - d["M_oxg"] - q["M_lcd"] - q["M_H2O"]
                       - (d["M_b"] + d["M_ws"] + d["M_vox"] + d["M_vcd"]), q["M_fuel"] + q["M_ox_evap"]),
    }
    u = {k: {"error": float(e), "scale": float(s), "relative": float(e / s) if s > 0 else math.nan}
         for k, (e, s) in checks.items()}
    u["separator composition defect"] = {"error": float(q["I_ws_defect"]), "scale": float(m_e1),
                                         "relative": float(q["I_ws_defect"] / m_e1) if m_e1 else math.nan}
    return u


def _frame(ode: PlantODE, traj: Trajectory, params: Parameters) -> pd.DataFrame:
    """The time series: auxiliaries at every row (captured or evaluated), quadratures."""
    rows = []
    ode.progress = None
    for k, t in enumerate(traj.t):
        aux = traj.aux[k] if traj.aux and traj.aux[k] is not None else None
        valve = bool(traj.valve[k] == 1.0) if np.isfinite(traj.valve[k]) else True
        if aux is None:
            aux = ode.evaluate(float(t), traj.y[k], valve, bool(traj.left[k]))
        u = ode.schedule.at(float(t), bool(traj.left[k]))
        row = {s: float(traj.y[k, j]) for j, s in enumerate(STATES)}
        row.update({f"d{s}_dt": float(aux["dxdt"][j]) for j, s in enumerate(STATES)})
        for key, v in aux.items():
            if key in row or key in ("dxdt", "dydt", "balances"):
                continue
            if isinstance(v, (int, float, np.floating)):
                row[key] = float(v)
        row.update(g_sox_set=u.g_sox_set, p_c_set=u.p_c_set, p_so_set=u.p_so_set,
                   vlox_state=float(traj.valve[k]))
        row["P_useful"] = row["P_engine"] * params.mission.eta_gen - row["P_comp"]
        for j, name in enumerate(QUAD_NAMES):
            row[name] = float(traj.y[k, len(STATES) + j] - traj.y[0, len(STATES) + j])
        rows.append(row)
    df = pd.DataFrame(rows, index=pd.Index(traj.t, name="t"))
    lead = [c for c in LEADING if c in df.columns]
    rates = [f"d{s}_dt" for s in STATES]
    rest = [c for c in df.columns if c not in lead and c not in QUAD_NAMES and c not in rates]
    return df[lead + rest + list(QUAD_NAMES) + rates]


def simulate(scenario: Scenario | str | Path, *, progress: bool | None = None,
             model: CryothermalModel | None = None, **solver) -> SimulationResult:
    """Run a scenario.

    Parameters
    ----------
    scenario : Scenario, str or Path
        The scenario, a TOML file, or the name of a shipped example.
    progress : bool, optional
        Draw a progress bar on standard error; by default only if it is a terminal.
    model : CryothermalModel, optional
        A model to reuse for its property backend (its parameters are not used:
        the scenario's are).
    **solver
        Overrides of the scenario's solver options (``method``, ``rtol``,
        ``max_step``, ``time_steps``, ``output_interval``).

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
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    if solver:
        scenario = scenario.replace(solver=solver)
    params = scenario.validate()
    f = scenario.f if scenario.f is not None else params.case.f
    fluids = model.fl if model is not None else None
    dummy = ScenarioSchedule(scenario, params, None)
    p0 = params_at(params, dummy, 0.0)
    model = CryothermalModel(p0, fluids)
    s0 = dummy.signals
    n0, C0 = s0["n_set"].value(0.0), s0["C_r"].value(0.0)
    try:
        start = solve_stationary(model, n0, C0, f)
    except CryothermalError as exc:
        raise type(exc)(f"{scenario.source or scenario.name}: no stationary state to start from at "
                        f"n_set = {n0:g} rpm, C_r = {C0:g} N m: {exc}") from None
    base = replace(start.inputs, f_set=f if scenario.vent_law == "scheduled" else None)
    schedule = ScenarioSchedule(scenario, params, base)
    T = scenario.duration
    bar = SimulationProgress(T, progress)
    ode = PlantODE(model, schedule, scenario.lox_valve, progress=bar, limits=scenario.limits)
    so = scenario.solver
    out_int = so.output_interval or _default_interval(T)
    kw = dict(valve0=scenario.lox_valve_initial == "open", output_interval=out_int)
    if so.method in ("rk4", "milne"):
        kw["time_steps"] = so.time_steps
    else:
        kw.update(rtol=so.rtol, max_step=so.max_step)
    try:
        traj = integrate(ode, start.x, 0.0, T, method=so.method, **kw)
    finally:
        bar.close()
    data = _frame(ode, traj, params)
    t_last = float(traj.t[-1])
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
    res = SimulationResult(scenario, data, start, end, note, traj.status, traj.message, traj,
                           params=p0, model=model)
    res.balances = inventory_balances(model, traj, data)
    res.wall_time = time.perf_counter() - wall
    return res


def _default_interval(T: float) -> float:
    """About 500 rows, at a round interval [s]."""
    raw = T / 500.0
    mag = 10.0 ** math.floor(math.log10(raw))
    for m in (1.0, 2.0, 5.0, 10.0):
        if raw <= m * mag:
            return m * mag
    return 10.0 * mag


__all__ = ["EXTRA_COLUMNS", "PLOTS", "SimulationProgress", "ScenarioSchedule", "SimulationResult",
           "SimulationStopped", "inventory_balances", "meaning_of", "params_at", "plot_run", "simulate",
           "stationary_fixed_vent", "unit_of"]
