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


__all__ = ["MAP_FIGURES", "SWEEP_FIGURES", "FigureSpec", "RenderedFigure", "axis_label", "compare",
           "draw", "map_figures", "render_item", "sweep_figures", "write_figures"]
