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
from ..phases import mark
from .figure_basics import _LINKS as _LINKS
from .figure_basics import DPI, FORMATS, _chem, axis_label, figure_bytes, label_words
from .figure_basics import _is_symbol as _is_symbol
from .run_plots import _DISPLAY_ALIAS as _DISPLAY_ALIAS
from .run_plots import _EXTRA_DISPLAY as _EXTRA_DISPLAY
from .run_plots import PLOTS, markers, plot_run, run_figures
from .run_plots import _display as _display
from .run_plots import _panel as _panel
from .run_plots import _time_axis as _time_axis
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
    """A figure drawn to PNG (for the report) and, if asked, to SVG or PDF (for the file)."""

    key: str
    title: str
    caption: str
    png: bytes
    case: str = ""
    section: str = ""
    #: the figure file's format and bytes (``png`` reuses `png`)
    fmt: str = "png"
    data: bytes = b""

    def file_bytes(self) -> bytes:
        """The bytes of ``<key>.<fmt>``."""
        return self.data if self.fmt != "png" and self.data else self.png


SWEEP_FIGURES = (
    FigureSpec("fig06_p_sc_vs_f", "Fig. 6", "f", ("p_sc",), "CO2 vessel total pressure vs f"),
    FigureSpec("fig07_condensation_T_vs_f", "Fig. 7", "f", ("T_dew", "T_cs", "T_sc"),
               "CO2 condensation temperatures vs f"),
    FigureSpec("fig08_CLF_vs_f", "Fig. 8", "f", ("CLF",), "compression loss factor vs f"),
    FigureSpec("fig08b_P_comp_vs_f", "", "f", ("P_comp",),
               "compressor electric power vs f (not a figure of the paper)"),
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


def _new():
    # fixed margins: a layout engine would double the drawing time
    fig = Figure(figsize=(6.4, 4.3))
    fig.subplots_adjust(left=0.13, right=0.97, bottom=0.12, top=0.91)
    return fig, fig.add_subplot()


def _rendered(fig: Figure, key: str, title: str, caption: str, case: str, fmt: str, dpi: int):
    png = figure_png(fig, dpi)
    data = figure_bytes(fig, fmt, dpi) if fmt != "png" else b""
    return RenderedFigure(key, title, caption, png, case, fmt=fmt, data=data)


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


def legend_entries(ax) -> tuple[list, list]:
    """The legend's handles and labels of `ax`, the curves first and the note on the hollow
    points (:data:`BELOW_LABEL`) last, so that it does not split the list of speeds."""
    handles, labels = ax.get_legend_handles_labels()
    if BELOW_LABEL in labels:
        k = labels.index(BELOW_LABEL)
        handles.append(handles.pop(k))
        labels.append(labels.pop(k))
    return handles, labels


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


def draw_figure(df: pd.DataFrame, spec: FigureSpec, group: str = "point", case: str = "") -> Figure:
    """One figure of a study table as a matplotlib :class:`~matplotlib.figure.Figure`.

    Parameters
    ----------
    df : pandas.DataFrame
        A study table (:mod:`cryothermal.studies.tables`), SI units.
    spec : FigureSpec
        What to draw.
    group : str
        Column whose values make one curve each.
    case : str
        Case name shown in the title.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (not written anywhere).
    """
    fig, ax = _new()
    sort_key, names = None, None
    if spec.x == "C_r" and "n" in df.columns and len(df):
        speeds = df.groupby(group)["n"].first()
        sort_key = speeds.get
    elif {"n", "C_r"} <= set(df.columns) and len(df):
        first = df.groupby(group)[["n", "C_r"]].first()
        names = {g: f"{str(g).replace('_', ' ')} ({r.n:g} rpm, {r.C_r:.3g} N·m)" for g, r in first.iterrows()}
    _curves(ax, df, spec.x, spec.y, group, sort_key, names=names)
    ax.set_xlabel(axis_label(spec.x))
    ax.set_ylabel(axis_label(spec.y[0]) if len(spec.y) == 1 else
                  _chem(spec.title.split(" vs ")[0]) + " " + ", ".join(spec.y)
                  + f" [{axis_label(spec.y[0]).rsplit('[', 1)[1]}")
    ax.grid(True, alpha=0.3)
    head = f"{spec.paper}: " if spec.paper else ""
    ax.set_title(_chem(f"{head}{spec.title}") + (f" ({case})" if case else ""), fontsize=10)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(*legend_entries(ax), fontsize=8, ncol=2 if len(spec.y) * df[group].nunique() > 6 else 1,
                  framealpha=0.85)
    else:
        ax.text(0.5, 0.5, "no solved point", ha="center", va="center", transform=ax.transAxes)
    return fig


def draw(df: pd.DataFrame, spec: FigureSpec, group: str = "point", case: str = "",
         fmt: str = "png", dpi: int = DPI) -> RenderedFigure:
    """Draw one figure of a study table, rendered to PNG (and `fmt`) at `dpi`."""
    fig = draw_figure(df, spec, group, case)
    cap = _caption(spec, counts(df))
    if "below_min_power" in df.columns and (ok(df)["below_min_power"] > 0).any():
        cap += (" Hollow rings: points below the mission's minimum continuous power (2.5 kW useful, "
                "paper Table 1), computed and kept.")
    key = spec.key + (f"_{case}" if case else "")
    head = f"{spec.paper}: " if spec.paper else ""
    return _rendered(fig, key, _chem(f"{head}{spec.title}"), cap, case, fmt, dpi)


def plot(df: pd.DataFrame, y: str = "CLF", x: str | None = None, group: str = "point",
         case: str = "") -> Figure:
    """A figure of one quantity of a study table (the paper's figure when there is one).

    Parameters
    ----------
    df : pandas.DataFrame
        A table of :func:`cryothermal.studies.sweeps.sweep_f` or ``operating_map``.
    y : str
        Symbol to plot.
    x : str, optional
        Abscissa: ``f`` for an f sweep, ``C_r`` for a map (default: whichever varies).
    group, case : str
        As in :func:`draw_figure`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    if x is None:
        x = "f" if "f" in df.columns and df["f"].nunique() > 1 and df[group].nunique() <= 3 else "C_r"
    spec = next((s for s in SWEEP_FIGURES + MAP_FIGURES if s.x == x and s.y == (y,)), None)
    if spec is None:
        m = SYMBOLS[y].meaning if y in SYMBOLS else y
        spec = FigureSpec(y, "", x, (y,), f"{m} vs {x}")
    return draw_figure(df, spec, group, case)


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
            key: str = "figR9_CLF_design_vs_variant", label: str = "variant",
            fmt: str = "png", dpi: int = DPI) -> RenderedFigure:
    """One quantity of two maps against torque, as small multiples (:func:`compare_figure`),
    rendered with its title and caption."""
    fig = compare_figure(design, variant, y, label)
    cap = (f"{y}: {SYMBOLS[y].meaning}. One panel per engine speed (shared axes): design case "
           f"solid, {label} dashed.")
    nv = counts(variant)
    if nv["ok"] == 0:
        cap += " The variant has no solved point."
    return _rendered(fig, key, f"R9: {y}, {label} against design case", cap, "comparison", fmt, dpi)


def compare_figure(design: pd.DataFrame, variant: pd.DataFrame, y: str = "CLF",
                   label: str = "variant") -> Figure:
    """One quantity of two maps against torque, as small multiples: one panel per speed
    (shared axes), the design case solid and the variant dashed in each.

    Parameters
    ----------
    design, variant : pandas.DataFrame
        Operating maps (:func:`cryothermal.studies.sweeps.operating_map`), SI.
    y : str
        The symbol to compare.
    label : str
        The variant's name in the legend.

    Returns
    -------
    matplotlib.figure.Figure
    """
    frames = [(df, ls, name) for df, ls, name in ((design, "-", "design case"), (variant, "--", label))
              if df is not None and len(df)]
    speeds = sorted({float(n) for df, _, _ in frames for n in ok(df)["n"]})
    ncol = min(3, max(1, len(speeds)))
    nrow = max(1, -(-len(speeds) // ncol))
    fig = Figure(figsize=(3.0 * ncol + 0.6, 2.3 * nrow + 0.9))
    fig.subplots_adjust(left=0.09 if ncol > 1 else 0.16, right=0.98, bottom=0.62 / (2.3 * nrow + 0.9),
                        top=1 - 0.55 / (2.3 * nrow + 0.9), wspace=0.08, hspace=0.32)
    axes = fig.subplots(nrow, ncol, sharex=True, sharey=True, squeeze=False)
    colours = ("tab:blue", "tab:orange")
    for k, ax in enumerate(axes.flat):
        if k >= len(speeds):
            ax.set_visible(False)
            continue
        n = speeds[k]
        for (df, ls, name), colour in zip(frames, colours):
            sub = ok(df)
            sub = sub[np.isclose(sub["n"].to_numpy(float), n)].sort_values("C_r")
            if len(sub):
                ax.plot(display(sub, "C_r"), display(sub, y), ls, color=colour, marker="o",
                        markersize=3, linewidth=1.4, label=name)
                _mark_below(ax, sub, "C_r", y, colour)
        ax.set_title(f"n = {n:g} rpm", fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.tick_params(labelsize=8)
    for ax in axes[-1]:
        ax.set_xlabel(axis_label("C_r"), fontsize=8)
    for row in axes:
        row[0].set_ylabel(axis_label(y), fontsize=8)
    seen: dict = {}
    for ax in axes.flat:   # every entry once, whichever panel has it (hollow points: not all)
        for h, lab in zip(*legend_entries(ax)):
            seen.setdefault(lab, h)
    labels = sorted(seen, key=lambda t: t == BELOW_LABEL)
    handles = [seen[lab] for lab in labels]
    if handles:
        fig.legend(handles, labels, loc="upper center", ncol=len(handles), fontsize=8, frameon=False)
    return fig


def sweep_figures(df: pd.DataFrame, case: str = "") -> list[RenderedFigure]:
    """The f-sweep figures (paper Figs 6-8) of a sweep table."""
    return [draw(df, s, "point", case) for s in SWEEP_FIGURES]


def map_figures(df: pd.DataFrame, case: str = "") -> list[RenderedFigure]:
    """The map figures (paper Figs 9-19) of a map table."""
    return [draw(df, s, "point", case) for s in MAP_FIGURES]


def write_figures(figures: list[RenderedFigure], folder: str | Path) -> list[Path]:
    """Write every figure as ``folder/<key>.<fmt>``, each atomically (:mod:`cryothermal.io`)."""
    return [atomic_write_bytes(Path(folder) / f"{f.key}.{f.fmt}", f.file_bytes()) for f in figures]


_SPECS = {s.key: s for s in SWEEP_FIGURES + MAP_FIGURES}


def item_key(item: tuple) -> str:
    """The file stem of the figure a :func:`render_item` description draws (``fig09_P_engine_design``).

    Parameters
    ----------
    item : tuple
        As :func:`render_item` takes it.

    Returns
    -------
    str
        The name of the figure's file without its suffix.
    """
    kind = item[0]
    if kind == "draw":
        return item[2] + (f"_{item[3]}" if item[3] else "")
    if kind == "compare":
        # as render_item names them (compare's default key for the paper's variant)
        if item[4] == "comparison_ours":
            return f"figR9_{item[3]}_design_vs_ours"
        return "figR9_CLF_design_vs_variant"
    return f"<unknown figure item '{kind}'>"


def render_item(item: tuple, fmt: str = "png", dpi: int = DPI) -> RenderedFigure:
    """Draw one figure from a picklable description (for executors).

    ``("draw", table, spec key, case, section)`` or
    ``("compare", design table, variant table, symbol, section)``; rendered to
    PNG and `fmt` at `dpi`.
    """
    kind = item[0]
    if kind == "draw":
        _, df, key, case, section = item
        f = draw(df, _SPECS[key], "point", case, fmt, dpi)
    elif kind == "compare":
        _, dm, vm, y, section = item
        if section == "comparison_ours":
            f = compare(dm, vm, y, key=f"figR9_{y}_design_vs_ours", label="our variant", fmt=fmt, dpi=dpi)
        else:
            f = compare(dm, vm, y, fmt=fmt, dpi=dpi)
    else:
        raise ValueError(f"unknown figure item '{kind}'")
    f.section = section
    mark("figure")
    return f


__all__ = ["DPI", "FORMATS", "MAP_FIGURES", "PLOTS", "SWEEP_FIGURES", "FigureSpec", "RenderedFigure",
           "axis_label", "compare", "compare_figure", "draw", "draw_figure", "figure_bytes", "item_key",
           "label_words",
           "map_figures", "markers", "plot", "plot_run", "render_item", "run_figures", "sweep_figures",
           "write_figures"]
