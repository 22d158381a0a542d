"""Figures and the HTML page of a mission (the study report's figure and page helpers)."""

from __future__ import annotations

import html

import numpy as np

from ..studies.figures import DPI, RenderedFigure, _new, _rendered
from ..studies.report import _fig_html
from .claim import ALTERNATIVES, E_ATMOSPHERE, E_DEPTH


def _fig(key: str, title: str, caption: str, draw, left: float | None = None) -> RenderedFigure:
    fig, ax = _new()
    if left is not None:
        fig.subplots_adjust(left=left)
    draw(ax)
    ax.grid(True, alpha=0.3)
    ax.set_title(title, fontsize=10)
    return _rendered(fig, key, title, caption, "mission", "png", DPI)


def _comparison(ax, ev: dict) -> None:
    """This system (both ratings, each material), the paper's R12 and the alternatives' ranges."""
    mats = list(ev["systems"])
    names, lo, hi = [], [], []
    for m in mats:
        for k in ("atmosphere", "depth"):
            s = ev["systems"][m][k]
            names.append(f"cryothermal {m}, {s['rating']}")
            lo.append(s["e_system"])
            hi.append(s["e_system"])
    names += ["paper R12, atmosphere", "paper R12, 6000 m"] + [a[0] for a in ALTERNATIVES]
    lo += [E_ATMOSPHERE, E_DEPTH] + [a[1] for a in ALTERNATIVES]
    hi += [E_ATMOSPHERE, E_DEPTH] + [a[2] for a in ALTERNATIVES]
    y = np.arange(len(names))
    n_model = 2 * len(mats)
    colours = ["tab:blue"] * n_model + ["k", "k"] + ["tab:gray"] * len(ALTERNATIVES)
    ax.barh(y, np.array(hi) - np.array(lo) + 4.0, left=np.array(lo) - 2.0, color=colours)
    ax.set_yticks(y, names, fontsize=6)
    ax.set_xlabel("specific energy [Wh/kg]")


def draw_power(ax, inv) -> None:
    """Useful power asked and delivered, and the compressor's, against mission time."""
    t_h = inv.index.to_numpy(float) / 3600.0
    ax.plot(t_h, inv["P_demand"] / 1e3, "k--", label="asked (profile)")
    ax.plot(t_h, inv["P_useful"] / 1e3, "tab:blue", label="delivered (P_useful)")
    ax.plot(t_h, inv["P_comp"] / 1e3, "tab:red", label="compressor P_comp")
    ax.set_xlabel("time [h]")
    ax.set_ylabel("power [kW]")
    ax.legend(fontsize=8)


#: the inventories the mission figures show: column, legend
INVENTORIES = (("M_fuel_left", "fuel left"), ("M_lox_left", "LOX left"), ("M_ox_evap", "LOX evaporated"),
               ("M_lox_vented", "LOX boiled off, stopped"), ("M_co2_stored", "CO2 stored"),
               ("M_H2O", "water drained"))


def draw_inventories(ax, inv) -> None:
    """Fuel and LOX left, LOX used, CO2 and water stored against mission time."""
    t_h = inv.index.to_numpy(float) / 3600.0
    for col, lab in INVENTORIES:
        ax.plot(t_h, inv[col], label=lab)
    ax.set_xlabel("time [h]")
    ax.set_ylabel("mass [kg]")
    ax.legend(fontsize=8)


def render(res, ev: dict) -> list[RenderedFigure]:
    """Power profile, inventories, mass breakdown, specific energy against depth, comparison."""
    inv = res.inventories

    def power(ax):
        draw_power(ax, inv)

    def inventories(ax):
        draw_inventories(ax, inv)

    mats = list(ev["systems"])

    def breakdown(ax):
        labels, bottoms = [], None
        cases = [(m, k) for m in mats for k in ("atmosphere", "depth")]
        items = list(dict.fromkeys(i for m, k in cases for i in ev["systems"][m][k]["masses"]))
        x = np.arange(len(cases))
        bottoms = np.zeros(len(cases))
        import matplotlib
        colours = matplotlib.colormaps["tab20"]
        for j, item in enumerate(items):
            v = np.array([ev["systems"][m][k]["masses"].get(item, 0.0) for m, k in cases])
            ax.bar(x, v, bottom=bottoms, label=item, color=colours(j % 20))
            bottoms += v
        labels = [f"{m}\n{ev['systems'][m][k]['rating']}" for m, k in cases]
        ax.set_xticks(x, labels, fontsize=7)
        ax.set_ylabel("mass [kg]")
        ax.set_ylim(0.0, 1.45 * bottoms.max())
        ax.legend(fontsize=6, ncol=3, loc="upper left")

    def curve(ax):
        for m, rows in ev["curve"].items():
            ax.plot([r["depth_rating"] for r in rows], [r["e_system"] for r in rows], "o-", label=m)
        ax.axhline(E_DEPTH, color="k", ls=":", label="paper, 6000 m")
        ax.set_xlabel("depth rating [m]")
        ax.set_ylabel("specific energy [Wh/kg]")
        ax.legend(fontsize=8)

    return [
        _fig("mission_power", "Useful power: asked and delivered", "Useful power is the generator's "
             "output less the compressor's.", power),
        _fig("mission_inventories", "Inventories against time", "Fuel and LOX left, LOX evaporated, "
             "liquid CO2 stored (heel included), water drained.", inventories),
        _fig("mission_masses", "Mass breakdown", "Per vessel material, rated for the atmosphere and for "
             "the mission's depth.", breakdown),
        _fig("mission_specific_energy_depth", "Specific energy against depth rating",
             "Vessels rated for the depth (b).", curve),
        _fig("mission_comparison", "Specific energy: this system, the paper, the alternatives",
             "Blue: this model; black: the paper's R12; grey: the cited ranges of the alternatives "
             "(the comparison table gives the sources).", lambda ax: _comparison(ax, ev), left=0.42),
    ]


def _table_html(df) -> str:
    return df.to_html(index=False, float_format=lambda v: f"{v:.4g}", border=0)


def report_html(res, ev: dict, tabs: dict, figs: list[RenderedFigure]) -> str:
    """The self-contained page of a mission."""
    e = html.escape
    m, f, c = res.mission, res.final, ev["claim"]
    head = (f"<h1>{e(m.name)}</h1><p>{e(m.description)}</p>"
            f"<p>Status: <b>{e(res.status)}</b> at t = {res.t_end / 3600:.3g} h of {m.duration / 3600:.3g} h"
            f"{(': ' + e(res.reason)) if res.reason else ''}. Useful energy delivered "
            f"{f['E_useful'] / 3.6e6:.1f} kWh of {m.E_useful / 3.6e6:.1f} kWh asked; run time "
            f"{res.wall_time:.1f} s.</p>")
    claim = (f"<h2>Claim R12</h2><p>{e(c.statement)}</p><p>Model: {e(c.value)}. Verdict: "
             f"<b>{e(c.verdict)}</b> ({e(c.kind)}). {e(c.note)}</p>")
    body = "".join(_fig_html(x) for x in figs)
    masses = tabs["masses"]
    tot = masses[masses["item"] == "total"]
    return ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>" + e(m.name) + "</title>"
            "<style>body{font-family:sans-serif;max-width:60em;margin:auto}img{max-width:100%}"
            "table{border-collapse:collapse;font-size:85%}td,th{padding:2px 6px}</style></head><body>"
            + head + claim + "<h2>System masses</h2>" + _table_html(tot)
            + "<h2>Comparison</h2>" + _table_html(tabs["comparison"])
            + "<h2>Vessels</h2>" + _table_html(tabs["vessels"]) + "<h2>Figures</h2>" + body
            + "</body></html>")
