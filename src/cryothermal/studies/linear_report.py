"""The linear-analysis report: one self-contained HTML page with its figures and CSV tables.

Sections: the linear plant at the maximum-power point (modes, loop margins,
Bode diagram); the linear map study (:mod:`cryothermal.studies.linear_map`:
modes and margins against speed and torque, points below the margin targets,
the SIMC gain schedule and its margins); a scenario with the scheduled gains
(a torque step at the minimum-power point, the design gains against the
schedule's, LOX valve averaged); the normalised parameter sensitivities at the
three design points (tornado figures).
"""

from __future__ import annotations

import html
import time
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from ..analysis.loops import GM_TARGET_DB, PM_TARGET_DEG, format_loops, loops
from ..analysis.modes import format_modes, modes
from ..analysis.outputs import bode_figure, write_files
from ..analysis.sensitivity import sensitivities, tornado_figure
from ..io import atomic_write_bytes, atomic_write_text, figure_png, write_table_with_units
from ..parameters import Parameters, design_case
from ..solvers import solve_stationary
from ..solvers.dynamic import PlantODE, Schedule, integrate
from .design_points import operating_range
from .executor import OK, model_for
from .figures import RenderedFigure
from .linear_map import flagged, linear_map, margin_figure, mode_figure
from .report import CSS, _fig_html
from .validate import output_dir

DESIGN_POINTS = ("min_power", "average_power", "max_power")
SCHEDULE_COLUMNS = ("n", "C_r", "Kp_n", "Ki_n", "Kp_ox", "Ki_ox", "Kp_c", "sched_pm_g_r", "sched_pm_x_OCV",
                    "sched_pm_V_c", "sched_flag_g_r", "sched_flag_x_OCV", "sched_flag_V_c")


def _fig(key: str, title: str, caption: str, fig: Figure) -> RenderedFigure:
    return RenderedFigure(key, title, caption, figure_png(fig), "design case", "linear")


def schedule_scenario(params: Parameters, gains: dict, n: float, C_r: float, step: float = 0.1,
                      duration: float = 20.0) -> Figure:
    """A torque step (+`step` of C_r at 1 s) with the design gains and with `gains`: speed and O2."""
    fig = Figure(figsize=(8.0, 3.4))
    a1, a2 = fig.subplots(1, 2)
    for label, p in (("design gains", params), ("SIMC schedule", params.replace(controllers=gains))):
        model = model_for(p)
        point = solve_stationary(model, n, C_r)
        sch = Schedule(point.inputs, [(1.0, {"C_r": C_r * (1.0 + step)})])
        tr = integrate(PlantODE(model, sch, lox_valve="average"), point.x, 0.0, duration, method="bdf",
                       rtol=1e-6, output_interval=0.05)
        a1.plot(tr.t, tr.state("n"), label=label)
        a2.plot(tr.t, tr.state("g_sox") * 100.0, label=label)
    a1.set_ylabel("engine speed n [rpm]")
    a2.set_ylabel("O2 mass fraction g_sox [%]")
    for a in (a1, a2):
        a.set_xlabel("time [s]")
        a.grid(True, lw=0.3)
    a1.legend(fontsize=7)
    fig.suptitle(f"load step {C_r:.1f} -> {C_r * (1 + step):.1f} N m at {n:.0f} rpm (LOX valve averaged)",
                 fontsize=9)
    fig.tight_layout()
    return fig


def _table_html(df: pd.DataFrame, floatfmt: str = "{:.4g}") -> str:
    return df.to_html(index=False, float_format=lambda v: floatfmt.format(v), border=0)


def linear_report(out_dir: str | Path, params: Parameters | None = None, *, speeds=None,
                  torque_count: int = 4, executor=None, progress=None, resume: bool = False,
                  retry_failed: bool = False, table_format: str = "csv") -> Path:
    """Compute the linear analysis and write ``linear_report.html`` with its files to `out_dir`.

    The tables are written in `table_format` (``csv``, ``parquet`` or ``netcdf``:
    :mod:`cryothermal.table_formats`).
    """
    from ..table_formats import check_format
    from ..table_formats import write_table as write_in
    fmt = check_format(table_format, "table_format")
    t0 = time.perf_counter()
    params = design_case() if params is None else params
    out = output_dir(out_dir)  # checked (a folder, writable, no links) before any computing
    dp = operating_range(params)
    model = model_for(params)
    figs, text = [], []
    # ---- the maximum-power point
    d = dp["max_power"]
    ls = loops(model, solve_stationary(model, d["n"], d["C_r"]))
    ms = modes(ls.closed.sys)
    write_files(ls.closed, ms, ls, out / "max_power", fmt)
    figs.append(_fig("bode_max_power", "Loop transfer functions at the maximum-power point",
                     "Each loop cut at its actuator, the other four closed; LOX loop averaged.",
                     bode_figure(ls)))
    text.append(("max-power point: modes", format_modes(ms)))
    text.append(("max-power point: loops", format_loops(ls)))
    # ---- the map
    df = linear_map(params, speeds, torque_count=torque_count, executor=executor, progress=progress,
                    checkpoint=out / "linear_map.checkpoint.jsonl", resume=resume, retry_failed=retry_failed)
    write_in(df.drop(columns=[c for c in df.columns if c.startswith("tau_c_")]), out / "linear_map.csv", fmt)
    bad = flagged(df)
    write_table_with_units(out / "flagged.csv", bad, ["rpm", "N m", "-", "dB", "dB", "deg"], fmt)
    ok = df[df["status"] == OK]
    sched = ok[list(SCHEDULE_COLUMNS)]
    write_table_with_units(out / "gain_schedule.csv", sched, [
        "rpm", "N m", "1/rpm", "1/(rpm s)", "-", "1/s", "V/Pa", "deg", "deg", "deg", "-", "-", "-"], fmt)
    figs.append(_fig("map_modes", "Slowest and least-damped modes over the map", "One curve per speed.",
                     mode_figure(df)))
    figs.append(_fig("map_margins", "Loop margins over the map (design gains)",
                     f"Phase margin and lower gain margin; targets {PM_TARGET_DEG:g} deg, "
                     f"{GM_TARGET_DB:g} dB (dashed); red crosses: below target.", margin_figure(df)))
    figs.append(_fig("map_margins_schedule", "Loop margins over the map with the SIMC gain schedule",
                     "As above with the scheduled gains.", margin_figure(df, "sched_")))
    # ---- scenario with the scheduled gains at the minimum-power point
    d = dp["min_power"]
    row = ok.iloc[int(np.argmin((ok["n"] - d["n"]) ** 2 + (ok["C_r"] - d["C_r"]) ** 2))]
    gains = {k: float(row[k]) for k in ("Kp_n", "Ki_n", "Kp_ox", "Ki_ox", "Kp_c")} | {"Kd_ox": 0.0}
    toml = "\n".join(["# torque step at the minimum-power point with the SIMC gains of the nearest map",
                      "# point of the schedule (cryothermal simulate this file)", "[scenario]",
                      'name = "SIMC gain schedule: torque step at minimum power"', "duration = 20.0", "",
                      "[inputs]", f"n_set = {d['n']:.6g}",
                      f"C_r = {{ initial = {d['C_r']:.6g}, steps = [[1.0, {1.1 * d['C_r']:.6g}]] }}", "",
                      "[control]", 'lox_valve = "average"', "", "[overrides.controllers]"]
                     + [f"{k} = {v:.6g}" for k, v in gains.items()] + [""])
    atomic_write_text(out / "gain_schedule_scenario.toml", toml)
    figs.append(_fig("schedule_scenario", "A torque step with the design gains and the SIMC schedule",
                     "Gains of the schedule's map point nearest the minimum-power point "
                     "(gain_schedule_scenario.toml).", schedule_scenario(params, gains, d["n"], d["C_r"])))
    # ---- sensitivities
    for key in DESIGN_POINTS:
        d = dp[key]
        s = sensitivities(model, solve_stationary(model, d["n"], d["C_r"]))
        write_table_with_units(out / f"sensitivities_{key}.csv", s,
                               ["-", "-", "SI"] + ["-"] * (len(s.columns) - 3), fmt)
        figs.append(_fig(f"tornado_{key}", f"Parameter sensitivities at the {key} point",
                         f"n = {d['n']:.0f} rpm, C_r = {d['C_r']:.1f} N m; normalised d ln y / d ln p, "
                         "the 12 largest per output.", tornado_figure(s)))
    for f in figs:
        atomic_write_bytes(out / "figures" / f"{f.key}.png", f.png)
    page = _html(figs, text, bad, sched, time.perf_counter() - t0)
    return atomic_write_text(out / "linear_report.html", page)


def _html(figs, text, bad: pd.DataFrame, sched: pd.DataFrame, seconds: float) -> str:
    e = html.escape
    parts = [f"<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>Linear analysis"
             f"</title><style>{CSS}</style></head><body><h1>Linear analysis of the Cryo-thermal plant</h1>",
             f"<p>Computed in {seconds:.0f} s. The LOX on/off valve is represented by its averaged model "
             "throughout. Matrices, modes and margins of the maximum-power point are in "
             "<code>max_power/</code>.</p>"]
    for head, body in text:
        parts.append(f"<h2>{e(head)}</h2><pre>{e(body)}</pre>")
    parts.append('<div class="figs">' + "".join(_fig_html(f) for f in figs) + "</div>")
    parts.append(f"<h2>Points below the margin targets ({GM_TARGET_DB:g} dB, {PM_TARGET_DEG:g} deg)</h2>")
    parts.append(_table_html(bad) if len(bad) else "<p>None.</p>")
    parts.append("<h2>SIMC gain schedule</h2>" + _table_html(sched))
    parts.append("</body></html>")
    return "\n".join(parts)


__all__ = ["linear_report", "schedule_scenario"]
