"""The report of a design run: HTML page, CSV tables and figures.

:func:`write_design` writes into a folder:

=========================  =================================================================
``report.html``            self-contained page (figures embedded)
``design.csv``             the best design's variables against the design case and bounds
``masses.csv``             mass breakdown of the best design and of the design case [kg]
``constraints.csv``        every constraint's margin (best, design case), which are active
``legs.csv``               each leg's operating point of the best design (SI)
``sensitivity.csv``        finite-difference sensitivity of the optimum's mass
``pareto.csv``             the Pareto front (if asked)
``verification.csv``       quasi-static against the time-domain re-flight
``comparison.csv``         specific energy against the paper and the alternatives (sources)
``evaluations.csv``        every design evaluated: variables, mass, volume, feasibility
``design_params.toml``     the best design as a parameter set (``--params``)
``design_mission.toml``    the mission with the design's loads, naming that parameter set
``summary.json``           the headline figures
``figures/*.png``
=========================  =================================================================
"""

from __future__ import annotations

import html
import json
from pathlib import Path

import numpy as np
import pandas as pd

from ..io import atomic_write_bytes, atomic_write_text
from ..missions.claim import ALTERNATIVES, E_ATMOSPHERE, E_DEPTH


def _fig(key: str, title: str, caption: str, draw, figure: bool = False):
    """A rendered figure for the report, or (`figure`) the matplotlib Figure itself."""
    from ..studies.figures import DPI, _new, _rendered
    fig, ax = _new()
    draw(ax)
    ax.grid(True, alpha=0.3)
    ax.set_title(title, fontsize=10)
    return fig if figure else _rendered(fig, key, title, caption, "design", "png", DPI)


def comparison_table(res) -> pd.DataFrame:
    """Specific energy [Wh/kg] and mass [kg] for the mission's useful energy: this design, the
    design case, the paper's R12 and the alternatives of :data:`cryothermal.missions.claim.ALTERNATIVES`."""
    E = res.problem.mission.E_useful / 3600.0
    rows = [{"system": f"cryothermal, best design ({res.rating})", "e_low": res.best["e_system"],
             "e_high": res.best["e_system"], "source": "this design (quasi-static mission)"},
            {"system": f"cryothermal, paper's design case ({res.rating})", "e_low": res.baseline["e_system"],
             "e_high": res.baseline["e_system"], "source": "this model, the design case's plant"},
            {"system": "paper R12, atmosphere", "e_low": E_ATMOSPHERE, "e_high": E_ATMOSPHERE,
             "source": "paper, introduction"},
            {"system": "paper R12, 6000 m", "e_low": E_DEPTH, "e_high": E_DEPTH,
             "source": "paper, introduction"}]
    rows += [{"system": f"{a[0]} ({a[3]})", "e_low": a[1], "e_high": a[2], "source": a[4]}
             for a in ALTERNATIVES]
    df = pd.DataFrame(rows)
    df["M_low"] = E / df["e_high"]
    df["M_high"] = E / df["e_low"]
    return df


def evaluations_table(res) -> pd.DataFrame:
    """Every design evaluated: its variables, mass, volume, specific energy, feasibility."""
    rows = []
    for ev in res.evaluations:
        rows.append({**ev["values"], "M_system": ev.get("M_system"), "V_system": ev.get("V_system"),
                     "e_system": ev.get("e_system"), "feasible": bool(ev.get("feasible")),
                     "violation": ev.get("violation")})
    return pd.DataFrame(rows)


def tables(res) -> dict[str, pd.DataFrame]:
    """Every CSV table of the report (SI)."""
    out = {"design": res.design_table(), "masses": res.mass_table(), "constraints": res.constraint_table(),
           "legs": pd.DataFrame(res.best["legs"]), "sensitivity": res.sensitivity,
           "comparison": comparison_table(res), "evaluations": evaluations_table(res)}
    if res.pareto_rows:
        out["pareto"] = res.pareto
    if res.verification:
        out["verification"] = pd.DataFrame(res.verification["rows"])
    return out


def figure_masses(res, figure: bool = False):
    """Mass breakdown of the best design against the design case's (a Figure's rendering)."""
    df = res.mass_table()
    df = df[df["item"] != "total"]

    def draw(ax):
        y = np.arange(len(df))
        ax.barh(y - 0.2, df["design_case"], 0.4, label=f"design case {res.baseline['M_system']:.0f} kg")
        ax.barh(y + 0.2, df["best"], 0.4, label=f"best design {res.best['M_system']:.0f} kg")
        ax.set_yticks(y, df["item"], fontsize=6)
        ax.set_xlabel("mass [kg]")
        ax.legend(fontsize=7)
    return _fig("masses", f"Mass breakdown, rated for {res.rating}",
                "Each item of the energy system: the paper's design case and the best design, same mission.",
                draw, figure)


def figure_pareto(res, figure: bool = False):
    """The Pareto front: least mass at each level of the sweep."""
    df = res.pareto
    kind = df["kind"].iloc[0]
    x = df["depth_rating"] if kind == "depth" else df["E_useful"] / 3.6e6

    def draw(ax):
        ok = df["feasible"].astype(bool)
        ax.plot(x[ok], df["M_system"][ok], "o-", label="least mass (feasible)")
        if (~ok).any():
            ax.plot(x[~ok], [np.nan if not np.isfinite(v) else v for v in df["M_system"][~ok]], "x",
                    label="no feasible design found")
        for xi, m, mat in zip(x[ok], df["M_system"][ok], df["material"][ok]):
            ax.annotate(str(mat), (xi, m), fontsize=6, textcoords="offset points", xytext=(3, 3))
        ax.set_xlabel("depth rating [m] (0: inside a pressure hull)" if kind == "depth"
                      else "useful energy [kWh]")
        ax.set_ylabel("energy system mass [kg]")
        ax.legend(fontsize=7)
    what = "depth rating" if kind == "depth" else "useful energy"
    return _fig("pareto", f"Pareto front: mass against {what}",
                "Epsilon-constraint sweep: one least-mass run of differential evolution per level.",
                draw, figure)


def figure_sensitivity(res, figure: bool = False):
    """Change of the optimum's mass for a step of each variable (2 % of its range)."""
    df = res.sensitivity
    if df.empty:
        return None
    df = df.assign(lab=df["variable"] + " -> " + df["perturbed"].astype(str).str.slice(0, 9))

    def draw(ax):
        y = np.arange(len(df))
        colours = ["tab:blue" if f else "tab:red" for f in df["feasible"]]
        ax.barh(y, df["dM"], color=colours)
        ax.set_yticks(y, df["lab"], fontsize=5)
        ax.set_xlabel("change of the system mass [kg] (red: the step violates a constraint)")
    return _fig("sensitivity", "Sensitivity of the optimum's mass",
                "Each free variable moved by 2 % of its range (1 for an integer; every other material), "
                "the others held at the optimum.", draw, figure)


def figure_convergence(res, figure: bool = False):
    """Mass of every feasible design in the order evaluated, with the running best."""
    evs = res.evaluations

    def draw(ax):
        k = [i for i, ev in enumerate(evs) if ev.get("feasible")]
        M = [evs[i]["M_system"] for i in k]
        ax.plot(k, M, ".", ms=2, label="feasible designs")
        ax.plot(k, np.minimum.accumulate(M) if M else [], "-", label="best so far")
        ax.axhline(res.baseline["M_system"], color="k", ls="--", lw=0.8, label="design case")
        ax.set_xlabel("evaluation")
        ax.set_ylabel("energy system mass [kg]")
        ax.legend(fontsize=7)
    return _fig("convergence", "Differential evolution: the designs evaluated",
                "Every feasible design in the order computed; the dashed line is the paper's design case.",
                draw, figure)


def _table_html(df: pd.DataFrame) -> str:
    return df.to_html(index=False, float_format=lambda v: f"{v:.4g}", border=0)


def report_html(res, tabs: dict, figs: list) -> str:
    """The self-contained page of a design run."""
    from ..studies.report import _fig_html
    e = html.escape
    m = res.problem.mission
    v = res.verification
    ver = ("" if not v else "<h2>Verification: the mission re-flown in time</h2>"
           f"<p>Run: <b>{e(v['status'])}</b>"
           f"{(': ' + e(v['reason'])) if v['reason'] else ''}; {v['wall_time']:.0f} s; fuel left "
           f"{v['fuel_left']:.1f} kg, LOX left {v['lox_left']:.1f} kg; events {e(str(v['events']))}.</p>"
           + _table_html(tabs["verification"]))
    par = "" if "pareto" not in tabs else "<h2>Pareto front</h2>" + _table_html(tabs["pareto"])
    act = tabs["constraints"]
    return ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>design: " + e(m.name) + "</title>"
            "<style>body{font-family:sans-serif;max-width:64em;margin:auto}img{max-width:100%}"
            "table{border-collapse:collapse;font-size:80%}td,th{padding:2px 6px}</style></head><body>"
            f"<h1>Design: {e(m.name)}</h1><pre>{e(res.summary())}</pre>"
            "<h2>Best design against the paper's design case</h2>" + _table_html(tabs["design"])
            + "<h2>Masses</h2>" + _table_html(tabs["masses"])
            + "<h2>Constraints</h2><p>Active: " + e(", ".join(act[act["active"]]["constraint"]) or "none")
            + "</p>" + _table_html(act) + ver + par
            + "<h2>Sensitivity</h2>" + _table_html(tabs["sensitivity"])
            + "<h2>Against the paper and the alternatives (same mission)</h2><p>Alternatives: pack or system "
              "figures of the cited reviews; their mass for this mission is the useful energy over them, "
              "their depth rating is not modelled (batteries are usually oil-compensated).</p>"
            + _table_html(tabs["comparison"]) + "<h2>Figures</h2>" + "".join(_fig_html(f) for f in figs)
            + "</body></html>")


def summary_data(res) -> dict:
    """The headline figures as plain data."""
    b, c = res.best, res.baseline
    out = {"mission": res.problem.mission.name, "rating": res.rating, "objective": res.problem.objective,
           "best": {"M_system": b["M_system"], "V_system": b["V_system"], "e_system": b["e_system"],
                    "values": b["values"], "margins": b["margins"]},
           "design_case": {"M_system": c["M_system"], "V_system": c["V_system"], "e_system": c["e_system"],
                           "message": c.get("message")},
           "run": res.run, "params_file": Path(res.params_file).name if res.params_file else None}
    if res.verification:
        out["verification"] = {k: res.verification[k] for k in ("status", "reason", "wall_time")}
    return json.loads(json.dumps(out, default=str).replace("NaN", "null").replace("Infinity", "null"))


def write_design(res, out_dir: str | Path, fmt: str = "csv") -> list[Path]:
    """Write the report, tables (in `fmt`, :data:`cryothermal.table_formats.FORMATS`) and
    figures of a design run (see the module docstring)."""
    from ..table_formats import write_table
    out = Path(out_dir)
    (out / "figures").mkdir(parents=True, exist_ok=True)
    tabs = tables(res)
    files = [write_table(df, out / f"{name}.csv", fmt) for name, df in tabs.items()]
    figs = [f for f in (figure_masses(res), figure_sensitivity(res), figure_convergence(res),
                        figure_pareto(res) if res.pareto_rows else None) if f is not None]
    files += [atomic_write_bytes(out / "figures" / f"{f.key}.png", f.png) for f in figs]
    files.append(atomic_write_text(out / "summary.json", json.dumps(summary_data(res), indent=2)))
    files.append(atomic_write_text(out / "report.html", report_html(res, tabs, figs)))
    for f in (res.params_file, res.mission_file):
        if f and Path(f).parent.resolve() != out.resolve():
            files.append(atomic_write_bytes(out / Path(f).name, Path(f).read_bytes()))
    return files
