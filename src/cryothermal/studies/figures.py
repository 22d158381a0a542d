"""Figures of the stationary studies in the manner of the paper's Figs 6-19.

Every figure is drawn from a study table (:mod:`cryothermal.studies.tables`)
with matplotlib's object interface (no pyplot, no global state), one curve per
operating point (f sweep) or per speed (map), axes in engineering units from
:data:`cryothermal.nomenclature.SYMBOLS`.  Failed points are left out of the
curves and counted in the caption.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from ..io import atomic_write_bytes, figure_png
from ..nomenclature import SYMBOLS
from .tables import counts, display, ok


@dataclass
class FigureSpec:
    """What one figure shows."""

    key: str  # file stem
    paper: str  # the paper's figure it corresponds to ("" if none)
    x: str
    y: tuple[str, ...]
    title: str


@dataclass
class RenderedFigure:
    """A figure drawn to PNG."""

    key: str
    title: str
    caption: str
    png: bytes
    case: str = ""
    section: str = ""


SWEEP_FIGURES = (
    FigureSpec("fig06_p_sc_vs_f", "Fig. 6", "f", ("p_sc",), "CO2 vessel total pressure vs f"),
    FigureSpec("fig07_condensation_T_vs_f", "Fig. 7", "f", ("T_dew", "T_cs", "T_sc"),
               "CO2 condensation temperatures vs f"),
    FigureSpec("fig08_CLF_vs_f", "Fig. 8", "f", ("CLF",), "compression loss factor vs f"),
    FigureSpec("fig08b_P_comp_vs_f", "", "f", ("P_comp",), "compressor electric power vs f"),
)

MAP_FIGURES = (
    FigureSpec("fig09_P_engine", "Fig. 9", "C_r", ("P_engine",), "engine power vs torque"),
    FigureSpec("fig10_p_pcd", "Fig. 10", "C_r", ("p_pcd",), "CO2 partial pressure in the vessel vs torque"),
    FigureSpec("fig11_T_sc", "Fig. 11", "C_r", ("T_sc",), "CO2 vessel temperature vs torque"),
    FigureSpec("fig12_m_ox", "Fig. 12", "C_r", ("m_ox",), "oxygen flow vs torque"),
    FigureSpec("fig13_T_3", "Fig. 13", "C_r", ("T_3",), "superheated O2 temperature vs torque"),
    FigureSpec("fig14_p_sc", "Fig. 14", "C_r", ("p_sc",), "CO2 vessel total pressure vs torque"),
    FigureSpec("fig15_g_eox", "Fig. 15", "C_r", ("g_eox",), "O2 mass fraction in the exhaust vs torque"),
    FigureSpec("fig16_g_iox", "Fig. 16", "C_r", ("g_iox",), "O2 mass fraction of the vent gas vs torque"),
    FigureSpec("fig17_m_de", "Fig. 17", "C_r", ("m_de",), "compressor delivered flow vs torque"),
    FigureSpec("fig18_P_comp", "Fig. 18", "C_r", ("P_comp",), "compressor electric power vs torque"),
    FigureSpec("fig19_CLF", "Fig. 19", "C_r", ("CLF",), "compression loss factor vs torque"),
)

#: line styles of the several quantities on one figure
_STYLES = ("-", "--", ":", "-.")
_MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*")
#: colours of the curves when there are only a few (f sweep: one per operating point)
_FEW = ("tab:blue", "tab:red", "tab:green")


def axis_label(symbol: str) -> str:
    s = SYMBOLS.get(symbol)
    if s is None:
        return symbol
    unit = s.display if s.display != "-" else "-"
    return f"{symbol} [{unit}]"


def _new():
    # fixed margins: a layout engine would double the drawing time
    fig = Figure(figsize=(6.4, 4.3))
    fig.subplots_adjust(left=0.13, right=0.97, bottom=0.11, top=0.92)
    return fig, fig.add_subplot()


def _png(fig: Figure) -> bytes:
    return figure_png(fig, 100)


def _curves(ax, df: pd.DataFrame, x: str, ys: tuple[str, ...], group: str, sort_key=None,
            linestyles=None, label_suffix: str = "", names: dict | None = None) -> int:
    """Draw one curve per group (and per y); return the number of points drawn."""
    good = ok(df)
    groups = list(dict.fromkeys(df[group])) if len(df) else []
    if sort_key is not None:
        groups.sort(key=sort_key)
    import matplotlib
    cmap = matplotlib.colormaps["viridis"]
    drawn = 0
    for gi, g in enumerate(groups):
        if len(groups) <= len(_FEW):
            colour = _FEW[gi]
        else:
            colour = cmap(0.9 * gi / (len(groups) - 1))
        sub = good[good[group] == g].sort_values(x)
        for yi, y in enumerate(ys):
            if y not in sub.columns or len(sub) == 0:
                continue
            ls = (linestyles or _STYLES)[yi % len(_STYLES)]
            name = (names or {}).get(g, g)
            lab = f"{name}{label_suffix}" if len(ys) == 1 else f"{y}, {name}{label_suffix}"
            ax.plot(display(sub, x), display(sub, y), ls, color=colour,
                    marker=_MARKERS[gi % len(_MARKERS)], markersize=3.5, linewidth=1.4, label=lab)
            _mark_below(ax, sub, x, y, colour)
            drawn += int(np.isfinite(display(sub, y)).sum())
    return drawn


#: legend text of the points below the mission's minimum continuous power
BELOW_LABEL = "below 2.5 kW useful (hollow)"


def _mark_below(ax, sub: pd.DataFrame, x: str, y: str, colour) -> None:
    """Hollow rings on the points below the mission's minimum continuous power (``below_min_power``)."""
    if "below_min_power" not in sub.columns:
        return
    low = sub["below_min_power"].to_numpy(float) > 0
    if not low.any():
        return
    seen = BELOW_LABEL in ax.get_legend_handles_labels()[1]
    ax.plot(display(sub, x)[low], display(sub, y)[low], linestyle="none", marker="o", markersize=7,
            markerfacecolor="white", markeredgecolor=colour, markeredgewidth=1.2, zorder=3,
            label=None if seen else BELOW_LABEL)


def draw(df: pd.DataFrame, spec: FigureSpec, group: str = "point", case: str = "") -> RenderedFigure:
    """Draw one figure of a study table."""
    fig, ax = _new()
    sort_key, names = None, None
    if spec.x == "C_r" and "n" in df.columns and len(df):
        speeds = df.groupby(group)["n"].first()
        sort_key = speeds.get
    elif {"n", "C_r"} <= set(df.columns) and len(df):
        first = df.groupby(group)[["n", "C_r"]].first()
        names = {g: f"{str(g).replace('_', ' ')} ({r.n:g} rpm, {r.C_r:.3g} N m)" for g, r in first.iterrows()}
    _curves(ax, df, spec.x, spec.y, group, sort_key, names=names)
    ax.set_xlabel(axis_label(spec.x))
    ax.set_ylabel(", ".join(spec.y) + " [" + (SYMBOLS[spec.y[0]].display if spec.y[0] in SYMBOLS else "")
                  + "]")
    ax.grid(True, alpha=0.3)
    head = f"{spec.paper}: " if spec.paper else ""
    ax.set_title(f"{head}{spec.title}" + (f" ({case})" if case else ""), fontsize=9)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, ncol=2 if len(spec.y) * df[group].nunique() > 6 else 1)
    else:
        ax.text(0.5, 0.5, "no solved point", ha="center", va="center", transform=ax.transAxes)
    c = counts(df)
    cap = _caption(spec, c)
    if "below_min_power" in df.columns and (ok(df)["below_min_power"] > 0).any():
        cap += (" Hollow rings: points below the mission's minimum continuous power (2.5 kW useful, "
                "paper Table 1), computed and kept.")
    key = spec.key + (f"_{case}" if case else "")
    return RenderedFigure(key, f"{head}{spec.title}", cap, _png(fig), case)


def _caption(spec: FigureSpec, c: dict) -> str:
    parts = []
    for y in spec.y:
        s = SYMBOLS.get(y)
        if s:
            parts.append(f"{y}: {s.meaning}")
    text = "; ".join(parts) + "."
    if len(spec.y) > 1:
        text += " Line styles: " + ", ".join(f"{y} {n}" for y, n in zip(spec.y, ("solid", "dashed", "dotted",
                                                                                  "dash-dot"))) + "."
    missing = c["failed"] + c["interrupted"]
    if missing:
        text += (f" {c['ok']} solved points shown; {c['failed']} failed and {c['interrupted']} not "
                 f"computed are left out (see the table of failed points).")
    return text


def compare(design: pd.DataFrame, variant: pd.DataFrame, y: str = "CLF",
            key: str = "figR9_CLF_design_vs_variant", label: str = "variant") -> RenderedFigure:
    """One quantity of two maps against torque: design solid, variant dashed, per speed."""
    fig, ax = _new()
    for df, ls, suffix in ((design, ("-",), " design"), (variant, ("--",), f" {label}")):
        if df is not None and len(df):
            sk = df.groupby("point")["n"].first().get
            _curves(ax, df, "C_r", (y,), "point", sk, linestyles=ls, label_suffix=suffix)
    ax.set_xlabel(axis_label("C_r"))
    ax.set_ylabel(axis_label(y))
    ax.grid(True, alpha=0.3)
    ax.set_title(f"{y} of the {label} (dashed) against the design case (solid)", fontsize=9)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=6, ncol=2)
    cap = (f"{y}: {SYMBOLS[y].meaning}. Design case solid, {label} dashed, one colour per speed.")
    nv = counts(variant)
    if nv["ok"] == 0:
        cap += " The variant has no solved point."
    return RenderedFigure(key, f"{y}: {label} against design case", cap, _png(fig), "comparison")


def sweep_figures(df: pd.DataFrame, case: str = "") -> list[RenderedFigure]:
    return [draw(df, s, "point", case) for s in SWEEP_FIGURES]


def map_figures(df: pd.DataFrame, case: str = "") -> list[RenderedFigure]:
    return [draw(df, s, "point", case) for s in MAP_FIGURES]


def write_figures(figures: list[RenderedFigure], folder: str | Path) -> list[Path]:
    """Write every figure as ``folder/<key>.png``, each atomically (:mod:`cryothermal.io`)."""
    return [atomic_write_bytes(Path(folder) / f"{f.key}.png", f.png) for f in figures]


_SPECS = {s.key: s for s in SWEEP_FIGURES + MAP_FIGURES}


def render_item(item: tuple) -> RenderedFigure:
    """Draw one figure from a picklable description (for executors).

    ``("draw", table, spec key, case, section)`` or
    ``("compare", design table, variant table, symbol, section)``.
    """
    kind = item[0]
    if kind == "draw":
        _, df, key, case, section = item
        f = draw(df, _SPECS[key], "point", case)
    elif kind == "compare":
        _, dm, vm, y, section = item
        if section == "comparison_ours":
            f = compare(dm, vm, y, key=f"figR9_{y}_design_vs_ours", label="our variant")
        else:
            f = compare(dm, vm, y)
    else:
        raise ValueError(f"unknown figure item '{kind}'")
    f.section = section
    return f


# --------------------------------------------------------------------------------- runs in time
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
        from ..simulation.result import unit_of
        return unit_of(col), 1.0, 0.0
    return s.display, s.scale, s.offset


def plot_run(res, folder: str | Path) -> list[Path]:
    """PNG plots of the main variables of a run (matplotlib, Agg canvas).

    Parameters
    ----------
    res : cryothermal.simulation.SimulationResult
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

__all__ = ["MAP_FIGURES", "PLOTS", "SWEEP_FIGURES", "FigureSpec", "RenderedFigure", "axis_label",
           "compare", "draw", "map_figures", "plot_run", "render_item", "sweep_figures", "write_figures"]
