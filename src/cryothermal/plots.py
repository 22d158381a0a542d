"""Plots of every result for notebooks and scripts: sweeps, maps, missions, a point's OSH.

Each function returns a matplotlib :class:`~matplotlib.figure.Figure` (drawn
with the object interface: no pyplot state, nothing shown or written) with the
quantity's meaning, symbol and display unit in every axis label, from
:data:`cryothermal.nomenclature.SYMBOLS`.  The study figures are the report's
(:mod:`cryothermal.studies.figures`, the paper's Figs 6-19 style: one curve per
operating point or per speed); several quantities make small multiples.
:func:`to_display` converts a result or a table to display units.

Quick use::

    import cryothermal as ct
    from cryothermal.studies import operating_map
    df = operating_map(ct.design_case())
    ct.plot_map(df, "CLF")                  # Fig. 19
    ct.plot_map(df, ["T_sc", "p_sc", "CLF", "P_comp"])
    ct.to_display(df)                       # bar, degC, g/s, kW, %
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from .errors import InputError
from .nomenclature import SYMBOLS

#: the quantities of the default small multiples
SWEEP_DEFAULT = ("p_sc", "T_sc", "CLF", "P_comp")
MAP_DEFAULT = ("P_engine", "T_sc", "p_sc", "CLF")


def to_display(obj, units: dict | None = None, labels: bool = False):
    """A result or a table in display units (bar, degC, g/s, kW, %, kWh).

    Parameters
    ----------
    obj : pandas.DataFrame, pandas.Series or a result
        A study table (SI, ``attrs["units"]``), a run's or a mission's result
        (their time series ``.data``), a stationary point (its values).
    units : dict, optional
        SI unit of each column, when the table has no ``attrs["units"]``.
    labels : bool
        Head each numeric column (a Series: each entry) with its display unit,
        ``p_sc [bar]``, for a table to read (default: the names as they are).

    Returns
    -------
    pandas.DataFrame or pandas.Series
        A converted copy; ``attrs["units"]`` holds the display units
        (:func:`cryothermal.units.display`).
    """
    out = _to_display(obj, units)
    if not labels:
        return out
    shown_units = out.attrs.get("units", {})

    def head(name):
        u = shown_units.get(name, "")
        return f"{name} [{u}]" if u else name
    named = out.rename(index=head) if isinstance(out, pd.Series) else out.rename(columns=head)
    named.attrs = dict(out.attrs)
    return named


def _to_display(obj, units: dict | None):
    from . import units as _units
    if isinstance(obj, (pd.DataFrame, pd.Series)):
        return _units.display(obj, units)
    if hasattr(obj, "to_series") and hasattr(obj, "values"):  # a stationary point
        return _units.display(obj.to_series(), units)
    data = getattr(obj, "data", None)
    if isinstance(data, pd.DataFrame):  # a run or a mission
        from .simulation.result import unit_of
        u = units or {c: unit_of(c) for c in data.columns}
        out = _units.display(data, u)
        out.index = out.index / 3600.0 if out.index.max() > 7200 else out.index
        out.index.name = "t [h]" if data.index.max() > 7200 else "t [s]"
        return out
    raise InputError(f"to_display: needs a DataFrame, a Series or a result, got {type(obj).__name__}")


def shown(fig: Figure) -> Figure:
    """`fig`, displayable in a Jupyter notebook: there, the PNG formatter of matplotlib's Figures
    is registered with IPython (what ``%matplotlib inline`` does), so that a Figure made
    without pyplot shows as an image rather than as ``<Figure size ...>``.  Elsewhere, nothing."""
    from .progress import in_notebook
    if not in_notebook():
        return fig
    try:
        import IPython
        from IPython.core.pylabtools import print_figure
        fmt = IPython.get_ipython().display_formatter.formatters["image/png"]
        try:
            fmt.lookup_by_type(Figure)
        except KeyError:
            fmt.for_type(Figure, lambda f: print_figure(f, "png", bbox_inches="tight"))
    except Exception:  # noqa: BLE001 (an IPython without these: the figure is still returned)
        pass
    return fig


def _symbols(y, default: Sequence[str], df: pd.DataFrame) -> list[str]:
    ys = [y] if isinstance(y, str) else list(default if y is None else y)
    if not ys:
        raise InputError("plot: give at least one quantity to plot")
    for k in ys:
        if k not in df.columns:
            from .text import suggest
            known = [c for c in df.columns if c in SYMBOLS]
            raise InputError(f"plot: '{k}' is not a column of the table{suggest(k, known)}")
    return ys


def _check_table(df, what: str) -> None:
    if not isinstance(df, pd.DataFrame):
        raise InputError(f"{what}: needs a study table (pandas DataFrame), got {type(df).__name__}")
    if not {"status", "point"} <= set(df.columns):
        raise InputError(f"{what}: the table has no 'status' and 'point' columns; give a table of "
                         f"cryothermal.studies (sweep_f, operating_map) or read_table")


def _multiples(df: pd.DataFrame, ys: list[str], x: str, title: str, sort_key=None,
               names: dict | None = None) -> Figure:
    """Small multiples: one panel per quantity, the curves of :func:`studies.figures._curves`."""
    from .studies.figures import _chem, _curves, axis_label
    ncol = 1 if len(ys) == 1 else 2
    nrow = (len(ys) + ncol - 1) // ncol
    fig = Figure(figsize=(5.6 * ncol, 3.5 * nrow + 0.6))
    axes = fig.subplots(nrow, ncol, squeeze=False, sharex=True)
    for ax, y in zip(axes.flat, ys):
        _curves(ax, df, x, (y,), "point", sort_key, names=names)
        ax.set_ylabel(axis_label(y), fontsize=9)
        ax.grid(True, alpha=0.3)
    for ax in axes.flat[len(ys):]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel(axis_label(x), fontsize=9)
    if nrow > 1:  # the last row's empty panel leaves the axis label to the one above it
        for j in range(len(ys), nrow * ncol):
            axes[-2][j % ncol].set_xlabel(axis_label(x), fontsize=9)
            axes[-2][j % ncol].xaxis.set_tick_params(labelbottom=True)
    from .studies.figures import legend_entries
    handles, labels = legend_entries(axes.flat[0])
    if handles:
        fig.legend(handles, labels, loc="upper center", ncol=min(len(labels), 4), fontsize=8,
                   frameon=False, bbox_to_anchor=(0.5, 1.0 - 0.35 / fig.get_figheight()))
    fig.suptitle(_chem(title), fontsize=11, y=1.0 - 0.08 / fig.get_figheight())
    top = 1.0 - (0.55 + 0.22 * ((len(labels) + 3) // 4)) / fig.get_figheight()
    fig.subplots_adjust(left=0.1 if ncol == 2 else 0.14, right=0.98, bottom=0.55 / fig.get_figheight(),
                        top=top, hspace=0.12, wspace=0.28)
    return fig


def plot_sweep(df: pd.DataFrame, y: str | Sequence[str] | None = None, case: str = "") -> Figure:
    """Quantities of an f sweep against the compressor flow coefficient f, one curve per point.

    Parameters
    ----------
    df : pandas.DataFrame
        A table of :func:`cryothermal.studies.sweeps.sweep_f` (SI).
    y : str or sequence of str, optional
        One symbol (the paper's figure when there is one: ``p_sc`` Fig. 6,
        ``CLF`` Fig. 8) or several (small multiples); default
        :data:`SWEEP_DEFAULT`.
    case : str
        Case name for the title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from .studies.figures import plot
    _check_table(df, "plot_sweep")
    ys = _symbols(y, SWEEP_DEFAULT, df)
    if len(ys) == 1:
        return shown(plot(df, ys[0], x="f", case=case))
    first = df.groupby("point")[["n", "C_r"]].first() if len(df) else pd.DataFrame()
    names = {g: f"{str(g).replace('_', ' ')} ({r.n:g} rpm, {r.C_r:.3g} N·m)" for g, r in first.iterrows()}
    head = "f sweep" + (f" ({case})" if case else "")
    return shown(_multiples(df, ys, "f", head, names=names))


def plot_map(df: pd.DataFrame, y: str | Sequence[str] | None = None, case: str = "") -> Figure:
    """Quantities of an operating map against the load torque, one curve per engine speed.

    The paper's figure style (Figs 9-19): torque on the abscissa, a curve and a
    marker per speed, the points below the mission's minimum power hollow.

    Parameters
    ----------
    df : pandas.DataFrame
        A table of :func:`cryothermal.studies.sweeps.operating_map` (SI).
    y : str or sequence of str, optional
        One symbol (``CLF`` is Fig. 19, ``T_sc`` Fig. 11, ...) or several (small
        multiples); default :data:`MAP_DEFAULT`.
    case : str
        Case name for the title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from .studies.figures import plot
    _check_table(df, "plot_map")
    ys = _symbols(y, MAP_DEFAULT, df)
    if len(ys) == 1:
        return shown(plot(df, ys[0], x="C_r", case=case))
    sort_key = df.groupby("point")["n"].first().get if len(df) else None
    head = "operating map" + (f" ({case})" if case else "")
    return shown(_multiples(df, ys, "C_r", head, sort_key=sort_key))


def plot_mission(res) -> Figure:
    """A mission run: useful power asked and delivered, inventories, the CO2 vessel.

    Parameters
    ----------
    res : cryothermal.missions.MissionResult
        The run (:func:`cryothermal.missions.run_mission`).

    Returns
    -------
    matplotlib.figure.Figure
        Three panels against mission time [h]: power [kW], masses [kg], CO2
        vessel pressure [bar] and temperature [°C].
    """
    from .missions.figures import draw_inventories, draw_power
    from .studies.figures import _chem, axis_label
    inv = getattr(res, "inventories", None)
    if not isinstance(inv, pd.DataFrame):
        raise InputError(f"plot_mission: needs a mission result (run_mission), got {type(res).__name__}")
    fig = Figure(figsize=(8.0, 8.4))
    ax_p, ax_m, ax_c = fig.subplots(3, 1, sharex=True)
    draw_power(ax_p, inv)
    ax_p.set_ylabel("useful power P_useful, compressor P_comp [kW]", fontsize=9)
    draw_inventories(ax_m, inv)
    for line in ax_m.get_lines():
        line.set_label(_chem(line.get_label()))
    ax_m.legend(fontsize=7, ncol=2, loc="center left")
    ax_m.set_ylabel("mass M [kg]", fontsize=9)
    data = res.data
    t_h = data.index.to_numpy(float) / 3600.0
    s_p, s_t = SYMBOLS["p_sc"], SYMBOLS["T_sc"]
    ax_c.plot(t_h, s_p.to_display(data["p_sc"].to_numpy(float)), color="tab:purple", lw=1.2)
    ax_c.set_ylabel(axis_label("p_sc"), fontsize=9, color="tab:purple")
    ax_t = ax_c.twinx()
    ax_t.plot(t_h, s_t.to_display(data["T_sc"].to_numpy(float)), color="tab:cyan", lw=1.2)
    ax_t.set_ylabel(axis_label("T_sc"), fontsize=9, color="tab:cyan")
    for ax in (ax_p, ax_m):
        ax.set_xlabel("")
    ax_c.set_xlabel("mission time t [h]")
    for ax in (ax_p, ax_m, ax_c):
        ax.grid(True, alpha=0.3)
    stop = "" if res.status == "completed" else f" - {res.status}: {res.reason}"
    fig.suptitle(_chem(f"{res.mission.name}{stop}"), fontsize=11)
    fig.subplots_adjust(left=0.1, right=0.9, bottom=0.06, top=0.94, hspace=0.12)
    return shown(fig)


def osh_duty(point) -> np.ndarray:
    """Heat the O2 has taken up at each OSH node of a point's profile, from the cold end [W].

    ``m_ox (h_O2(T_cold) - h_O2,v(p_so))``: the O2 enters as saturated vapour at
    the LOX vessel's pressure; the last node's value is the OSH duty ``Q_osh``.
    """
    from CoolProp.CoolProp import PropsSI
    v = point.values
    Tc = np.asarray(point.profiles["T_cold"], float)
    p = float(v["p_so"])
    T_sat = PropsSI("T", "P", p, "Q", 1, "Oxygen")
    h_v = PropsSI("H", "P", p, "Q", 1, "Oxygen")
    h = np.array([h_v if T <= T_sat * (1.0 + 1e-5) else PropsSI("H", "T", float(T), "P", p, "Oxygen")
                  for T in Tc])
    return float(v["m_ox"]) * (h - h_v)


#: CO2's triple point [K] (Span and Wagner 1996: 216.592 K): a wall below it grows frost
T_TRIPLE_CO2 = 216.592


def plot_point(point) -> Figure:
    """The OSH temperature profile of a stationary point: compressed gas, wall and O2 against
    the heat transferred from the cold end.

    Parameters
    ----------
    point : cryothermal.StationaryResult
        A point of :func:`cryothermal.solve_stationary` (its ``profiles``).

    Returns
    -------
    matplotlib.figure.Figure
        The hot stream (CO2-O2 gas, condensing below its dew point), its wall
        and the O2 vapour [°C] against the heat taken up by the O2 [W]; the
        dew point, the outlet T_cs and CO2's triple point marked.
    """
    from .result_views import point_repr, pretty_unit
    from .studies.figures import _chem
    prof = getattr(point, "profiles", None)
    if not prof or "T_hot" not in prof:
        raise InputError(f"plot_point: needs a stationary point with OSH profiles (solve_stationary), "
                         f"got {type(point).__name__}")
    Q = osh_duty(point)
    c = SYMBOLS["T_1"]
    fig = Figure(figsize=(7.0, 4.6))
    ax = fig.add_subplot()
    ax.plot(Q, c.to_display(prof["T_hot"]), "-o", color="tab:red", ms=3, lw=1.4,
            label=_chem("compressed gas (CO2 + O2), condensing"))
    if len(prof.get("T_wall", ())) == len(Q):
        ax.plot(Q, c.to_display(prof["T_wall"]), "--", color="tab:orange", lw=1.2,
                label="hot-side wall")
    ax.plot(Q, c.to_display(prof["T_cold"]), "-s", color="tab:blue", ms=3, lw=1.4,
            label=_chem("O2 vapour from the LOX vessel"))
    v = point.values
    if "T_dew" in v:
        ax.axhline(c.to_display(v["T_dew"]), ls=":", color="0.3", lw=0.9,
                   label=f"dew point T_dew = {c.to_display(v['T_dew']):.1f} °C (condensation starts)")
    ax.axhline(c.to_display(T_TRIPLE_CO2), ls=":", color="tab:cyan", lw=0.9,
               label=_chem("CO2 triple point (a wall below it grows frost)"))
    ax.set_xlabel(f"heat taken up by the O₂ from its inlet Q [{pretty_unit(SYMBOLS['Q_osh'].display)}]")
    ax.set_ylabel(f"temperature T [{pretty_unit(c.display)}]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7.5, loc="lower right", framealpha=0.9)
    head = point_repr(v).strip("<>").split(":")[0].replace("StationaryResult ", "")
    ax.set_title(_chem(f"OSH temperature profile at {head}"), fontsize=10)
    fig.subplots_adjust(left=0.11, right=0.97, bottom=0.12, top=0.91)
    return shown(fig)


__all__ = ["MAP_DEFAULT", "SWEEP_DEFAULT", "osh_duty", "shown", "plot_map", "plot_mission", "plot_point",
           "plot_sweep", "to_display"]
