"""The time plots of a simulation run (:func:`run_figures`, :func:`plot_run`): a file per part
of the plant, panels of the run's columns in engineering units, the input steps and the plant
events marked (:mod:`cryothermal.studies.figures` keeps their names)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from ..io import atomic_write_bytes
from ..nomenclature import SYMBOLS
from .figure_basics import DPI, _chem, axis_label, figure_bytes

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
        # apart: T_sc moves by tenths of a kelvin where T_cs moves by kelvins
        ("CO2 vessel temperature", [("T_sc", "T_sc")]),
        ("CO2 condensation in the OSH", [("T_cs", "T_cs (OSH hot outlet)")]),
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
        from ..simulation.result import unit_of
        return unit_of(col), 1.0, 0.0
    return s.display, s.scale, s.offset


def _time_axis(t: np.ndarray) -> tuple[str, float]:
    span = t[-1] - t[0] if len(t) > 1 else 1.0
    return ("h", 3600.0) if span > 7200 else (("min", 60.0) if span > 600 else ("s", 1.0))


def markers(res) -> list[tuple[float, str]]:
    """Times [s] and names of the input steps and the plant events of a run (valve switches left out)."""
    from ..events import VALVE_EVENTS
    out = [(t, "input change") for t in res.scenario.breakpoints() if t > 0.0]
    out += [(e.t, e.kind) for e in res.trajectory.events if e.kind not in VALVE_EVENTS]
    return out


def _panel(ax, df, t, t_div, cols, res, name, title) -> None:
    unit, sc, off = _display(cols[0][0])
    for c, lab in cols:
        _, sc2, off2 = _display(c)
        style = "--" if "set" in lab else "-"
        ax.plot(t / t_div, df[c].to_numpy(float) * sc2 + off2, style, lw=1.2, label=_chem(lab))
    if name == "lox_vessel" and title == "LOX vessel pressure" and res.params is not None:
        half = 0.5 * res.params.controllers.dp_so_band
        for sgn in (-1.0, 1.0):
            ax.plot(t / t_div, (df["p_so_set"].to_numpy(float) + sgn * half) * sc + off, ":",
                    color="grey", lw=1.0, label="band" if sgn > 0 else None)
    from ..result_views import pretty_unit
    first = cols[0][0]
    ax.set_title(_chem(title), fontsize=10)
    ax.set_ylabel(axis_label(_DISPLAY_ALIAS.get(first, first), unit) if len(cols) == 1
                  else f"{_chem(title)} [{pretty_unit(unit)}]", fontsize=9)
    ax.grid(True, alpha=0.3)
    if len(cols) > 1:
        ax.legend(fontsize=8, framealpha=0.85)


def run_figures(res, names=None, t_window: tuple[float, float] | None = None) -> dict[str, Figure]:
    """The time plots of a run as matplotlib Figures, by name (see :data:`PLOTS`).

    Parameters
    ----------
    res : cryothermal.simulation.SimulationResult
        The run.
    names : iterable of str, optional
        Which plots (default: all of :data:`PLOTS`).
    t_window : (float, float), optional
        Time window to show [s] (default: the whole run).

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        Dotted vertical lines mark the input steps and the plant events.
    """
    df = res.data
    if t_window is not None:
        lo, hi = (float(v) for v in t_window)
        if not hi > lo:
            from ..errors import InputError
            raise InputError(f"time window ({lo:g}, {hi:g}) s: the end must be after the start")
        df = df[(df.index >= lo) & (df.index <= hi)]
    t = df.index.to_numpy(float)
    t_unit, t_div = _time_axis(t)
    marks = [(tm, k) for tm, k in markers(res) if len(t) and t[0] <= tm <= t[-1]]
    out = {}
    for name in (names or PLOTS):
        if name not in PLOTS:
            from ..errors import InputError
            raise InputError(f"unknown plot {name!r}; plots are {', '.join(PLOTS)}")
        panels = [(title, [(c, lab) for c, lab in cols if c in df.columns]) for title, cols in PLOTS[name]]
        panels = [p for p in panels if p[1]]
        nrow = (len(panels) + 1) // 2
        fig = Figure(figsize=(11, 2.9 * nrow))
        axes = fig.subplots(nrow, 2, squeeze=False, sharex=True)
        for ax, (title, cols) in zip(axes.flat, panels):
            _panel(ax, df, t, t_div, cols, res, name, title)
            for tm, _ in marks:
                ax.axvline(tm / t_div, color="0.4", ls=":", lw=0.9)
        for ax in axes.flat[len(panels):]:
            ax.set_visible(False)
        for ax in axes[-1]:
            ax.set_xlabel(f"time t [{t_unit}]")
        status = "" if res.status == "completed" else f" - stopped at t = {res.data.index[-1]:.4g} s"
        kinds = sorted({k for _, k in marks})
        note = f" (dotted lines: {', '.join(kinds)})" if kinds else ""
        fig.suptitle(f"{res.scenario.name}{status}{note}", fontsize=11)
        fig.subplots_adjust(left=0.08, right=0.98, bottom=0.5 / nrow / 2.9 + 0.06 / nrow,
                            top=1.0 - 0.7 / (2.9 * nrow), hspace=0.4, wspace=0.18)
        out[name] = fig
    return out


def plot_run(res, folder: str | Path, fmt: str = "png", dpi: int = DPI,
             t_window: tuple[float, float] | None = None) -> list[Path]:
    """Write the time plots of a run (:func:`run_figures`) into `folder`.

    Parameters
    ----------
    res : cryothermal.simulation.SimulationResult
        The run.
    folder : str or Path
        Where to write (created if needed).
    fmt : str
        ``png``, ``svg`` or ``pdf``.
    dpi : int
        Resolution of raster output [dots per inch].
    t_window : (float, float), optional
        Time window [s].

    Returns
    -------
    list of Path
        The files written: ``engine``, ``gas_loop``, ``co2_vessel``,
        ``lox_vessel``, ``inventories`` with the suffix of `fmt`.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    return [atomic_write_bytes(folder / f"{name}.{fmt}", figure_bytes(fig, fmt, dpi))
            for name, fig in run_figures(res, t_window=t_window).items()]
