"""The paper's stationary analysis in one report: ``cryothermal report --out DIR``.

:func:`run_studies` computes, as one parallel batch, the f sweep and the
operating map of the design case and of the paper's suggested variant (f
about 1.12 with the closed loop at 2 bar, claim R9).  :func:`write_report`
writes into a directory:

============================  ==================================================
``report.html``               self-contained report (figures embedded as PNG, the
                              plant diagram as inline SVG): the claims table R1-R11,
                              every figure, the points that failed and why
``sweep_f_design.csv``        f sweep of the design case (one row per point)
``map_design.csv``            operating map of the design case
``sweep_f_variant.csv``       the same for the variant
``map_variant.csv``
``map_variant_ours.csv``      the map of our second variant (also g_sox 0.15; not the paper's)
``claims.csv``                id, kind, basis, statement, model value, verdict, holds, note
``calibration.csv``           every parameter set to meet a claim: value, range, source, claim
``co2_vle.csv``               the design points with the ideal and the real CO2-O2 equilibrium
``units.csv``                 every column of the tables: SI unit, display unit, meaning
``figures/*.png``             every figure as a PNG file (``--figure-format``), and
                              ``plant_diagram.svg``, the plant (:mod:`cryothermal.diagram`)
``report.checkpoint.jsonl``   every point as it was finished (:func:`report` and
                              ``cryothermal report``), to resume an interrupted run
============================  ==================================================

The study tables have the symbols as their one header row and numbers below
it (plain ``pandas.read_csv`` reads them); their SI units are in ``units.csv``
(:func:`cryothermal.studies.tables.read_table` reads both).  With
``table_format`` (``--format``) ``parquet`` or ``netcdf`` they are ``.parquet`` or
``.nc`` files instead, their units inside (:mod:`cryothermal.table_formats`).
A run that was interrupted, or in which points failed, still writes every
file for what was computed; the report says what is missing.  Every file is
written atomically, and a run resumed with ``resume=True`` (``--resume``)
computes only the points its checkpoint lacks.
"""

from __future__ import annotations

import functools
import threading
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from ..errors import CryothermalError, InputError
from ..io import atomic_write_text
from ..parameters import Parameters, design_case
from ..phases import mark
from ..provenance import provenance, study_times, write_provenance
from . import figures as figs
from .calibration import calibration_table
from .checkpoint import path_for as checkpoint_path
from .claims import Claim, claims_frame, evaluate_claims
from .defaults import DEFAULT_VARIANT, OUR_VARIANT_CHANGES, REPORT_F_COUNT
from .executor import Executor, ProcessExecutor, make_executor
from .report_figures import FigureError as FigureError
from .report_figures import FiguresAhead as FiguresAhead
from .report_figures import _Failed as _Failed
from .report_figures import _item_id as _item_id
from .report_figures import _items as _items
from .report_figures import _plain as _plain
from .report_figures import _raise_failed as _raise_failed
from .report_figures import _render as _render
from .report_figures import _render_safely as _render_safely
from .report_figures import _render_with as _render_with
from .report_figures import figure_items as figure_items
from .report_figures import render_figures as render_figures
from .report_html import CSS as CSS
from .report_html import _calibration_html as _calibration_html
from .report_html import _claims_html as _claims_html
from .report_html import _counts_html as _counts_html
from .report_html import _e as _e
from .report_html import _failed_html as _failed_html
from .report_html import _fig_html as _fig_html
from .report_html import _html as _html
from .report_html import _provenance_html as _provenance_html
from .report_html import _resumed as _resumed
from .report_html import _side_by_side_html as _side_by_side_html
from .report_html import _variant_html as _variant_html
from .report_html import variant_diagnosis as variant_diagnosis
from .report_html import variant_rows as variant_rows
from .sweeps import (
    F_MAX,
    F_MIN,
    SWEEP_POINTS,
    TORQUE_COUNT,
    TORQUE_MIN_FRACTION,
    plan_map,
    plan_sweep_f,
    run_plans,
)
from .tables import write_units
from .validate import StudyInputError, output_dir
from .vle_report import vle_comparison, vle_html

TABLES = ("sweep_f_design", "map_design", "sweep_f_variant", "map_variant", "map_variant_ours",
          "sweep_f_calibrated", "map_calibrated", "map_variant_calibrated")
#: stem of the report's checkpoint in its output folder (``report.checkpoint.jsonl``)
CHECKPOINT = "report"


@dataclass
class StudyResults:
    """The tables of a report run and how they were made."""

    tables: dict[str, pd.DataFrame]
    params: Parameters
    variant: Parameters | None = None
    variant_changes: dict = field(default_factory=dict)
    variant_error: str = ""
    seconds: float = 0.0
    grid: dict = field(default_factory=dict)
    calibrated: Parameters | None = None

    @property
    def interrupted(self) -> bool:
        return any(df.attrs.get("interrupted", False) for df in self.tables.values())

    def claims(self) -> list[Claim]:
        """The claims R1-R11 judged on the tables (computed once per set of tables)."""
        t = self.tables
        key = tuple((k, id(df), len(df)) for k, df in t.items())
        cached = self.__dict__.get("_claims")
        if cached is not None and cached[0] == key:
            return list(cached[1])
        t = {k: _plain(df) for k, df in t.items()}  # the claims do not read the units in attrs
        out = evaluate_claims(t.get("sweep_f_design"), t.get("map_design"), t.get("map_variant"),
                              t.get("sweep_f_variant"), t.get("map_variant_ours"),
                              params=self.params)
        self.__dict__["_claims"] = (key, tuple(out))
        return out

    def claims_calibrated(self) -> list[Claim]:
        """The claims judged on the tables of the paper-calibrated set ([] if it was not run;
        computed once per set of tables)."""
        t = self.tables
        if self.calibrated is None or "map_calibrated" not in t:
            return []
        key = (id(self.calibrated),) + tuple((k, id(df), len(df)) for k, df in t.items())
        cached = self.__dict__.get("_claims_calibrated")
        if cached is not None and cached[0] == key:
            return list(cached[1])
        t = {k: _plain(df) for k, df in t.items()}
        from .joint_calibration import FITTED_CLAIMS
        out = evaluate_claims(t.get("sweep_f_calibrated"), t.get("map_calibrated"),
                              t.get("map_variant_calibrated"), params=self.calibrated)
        for c in out:  # on this set a claim is calibrated if the fit used it, else emergent
            if c.id in FITTED_CLAIMS:
                c.kind, c.basis = "calibrated", "used by the joint fit (cryothermal calibrate)"
            elif c.kind == "calibrated":
                c.kind, c.basis = "emergent", "not used by the joint fit"
        self.__dict__["_claims_calibrated"] = (key, tuple(out))
        return out


def _check_changes(changes) -> None:
    if not isinstance(changes, Mapping) or not all(isinstance(v, Mapping) for v in changes.values()):
        raise StudyInputError("variant", f"the variant's changes must read {{section: {{key: value}}}}, "
                                         f"got {changes!r}")


def make_variant(params: Parameters, changes: Mapping | None = DEFAULT_VARIANT) -> Parameters:
    """The variant parameter set: `changes` as ``{section: {key: value}}``."""
    if not changes:
        raise StudyInputError("variant", "the variant has no changes")
    _check_changes(changes)
    try:
        return params.replace(**{k: dict(v) for k, v in changes.items()})
    except InputError as exc:
        raise StudyInputError("variant", f"the variant's parameters are invalid: {exc}") from None


def ours_changes(variant: Mapping) -> dict:
    """Our second variant: the variant's changes plus ours (g_sox), unless the variant sets them."""
    out = {k: dict(v) for k, v in variant.items()}
    for c in OUR_VARIANT_CHANGES:
        out.setdefault(c.section, {}).setdefault(c.key, c.value)
    return out


def run_studies(params: Parameters | None = None, *, variant: Mapping | None = DEFAULT_VARIANT,
                f: Sequence[float] | None = None, f_min: float = F_MIN, f_max: float = F_MAX,
                f_count: int = REPORT_F_COUNT, points: Sequence = SWEEP_POINTS,
                speeds: Sequence[float] | None = None, speed_count: int | None = None,
                torque_min_fraction: float | None = TORQUE_MIN_FRACTION, torque_count: int = TORQUE_COUNT,
                torque_fractions: Sequence[float] | None = None, torques: Sequence[float] | None = None,
                executor: Executor | str | int | None = None,
                progress: bool | str | None = None, checkpoint: str | Path | None = None,
                resume: bool = False, retry_failed: bool = False, ours: bool = True,
                on_table: Callable[[str, pd.DataFrame], None] | None = None,
                calibrated: Parameters | bool | None = True) -> StudyResults:
    """Both studies for the design case and (unless `variant` is None) the variant.

    With `calibrated` (True: the shipped paper-calibrated set,
    :func:`~cryothermal.studies.joint_calibration.load_paper_calibrated`; or a
    parameter set) both studies run for it too, on the same grids, so that the
    report can put its claims beside the design case's.

    With `ours` (and a variant) the map of our second variant is computed too
    (:func:`ours_changes`: also g_sox = 0.15; not the paper's), to show what
    R9 would take.

    The grid options are those of :func:`~cryothermal.studies.sweeps.sweep_f`
    and :func:`~cryothermal.studies.sweeps.operating_map`; the variant uses the
    same grids (its map at its own f).  If the variant's parameters are invalid
    it is skipped and the reason kept in ``variant_error``.  `checkpoint`,
    `resume` and `retry_failed` are those of :func:`~cryothermal.studies.sweeps.run_plans`:
    every point is kept in the checkpoint file as it is finished, and a resumed
    run computes only the points it lacks.  `on_table` is that of
    :func:`~cryothermal.studies.sweeps.run_plans` (e.g. :meth:`FiguresAhead.on_table`).
    """
    t0 = time.perf_counter()
    params = design_case() if params is None else params
    sweep_kw = dict(f_min=f_min, f_max=f_max, f_count=f_count, points=points)
    map_kw = dict(speed_count=speed_count, torque_min_fraction=torque_min_fraction,
                  torque_count=torque_count, torque_fractions=torque_fractions, torques=torques)
    plans = {"sweep_f_design": plan_sweep_f(params, f, case="design", **sweep_kw),
             "map_design": plan_map(params, speeds, case="design", **map_kw)}
    var, var_err = _variant_plans(plans, params, variant, ours, f, speeds, sweep_kw, map_kw)
    cal = _calibrated_plans(plans, calibrated, var, variant, f, speeds, sweep_kw, map_kw)
    mark("plans")
    tables = run_plans(plans, executor, progress, "report", checkpoint=checkpoint, resume=resume,
                       retry_failed=retry_failed, on_table=on_table)
    mark("points")
    grid = _grid(plans, params, torque_min_fraction, torque_fractions, torques)
    return StudyResults(tables, params, var, dict(variant or {}), var_err,
                        time.perf_counter() - t0, grid, cal)


def _variant_plans(plans: dict, params: Parameters, variant: Mapping | None, ours: bool, f, speeds,
                   sweep_kw: dict, map_kw: dict) -> tuple[Parameters | None, str]:
    """Add the plans of the variant (and of our second variant) to `plans`; (the variant, why not)."""
    var, var_err = None, ""
    if variant:
        _check_changes(variant)
        try:
            var = make_variant(params, variant)
        except CryothermalError as exc:
            var_err = str(exc)
        if var is not None:
            plans["sweep_f_variant"] = plan_sweep_f(var, f, case="variant", **sweep_kw)
            plans["map_variant"] = plan_map(var, speeds, case="variant", **map_kw)
            if ours and ours_changes(variant) != {k: dict(v) for k, v in variant.items()}:
                plans["map_variant_ours"] = plan_map(make_variant(params, ours_changes(variant)), speeds,
                                                     case="variant_ours", **map_kw)
    return var, var_err


def _calibrated_plans(plans: dict, calibrated: Parameters | bool | None, var: Parameters | None,
                      variant: Mapping | None, f, speeds, sweep_kw: dict, map_kw: dict) -> Parameters | None:
    """Add the plans of the paper-calibrated set to `plans`; the set (None if not run)."""
    cal = None
    if calibrated is True:
        from .joint_calibration import load_paper_calibrated
        try:
            cal = load_paper_calibrated()
        except CryothermalError:
            cal = None  # no shipped calibrated set: the report shows the design case alone
    elif calibrated:
        cal = calibrated
    if cal is not None:
        plans["sweep_f_calibrated"] = plan_sweep_f(cal, f, case="calibrated", **sweep_kw)
        plans["map_calibrated"] = plan_map(cal, speeds, case="calibrated", **map_kw)
        if var is not None:  # R9 on the calibrated set: the same variant changes applied to it
            try:
                plans["map_variant_calibrated"] = plan_map(make_variant(cal, variant), speeds,
                                                           case="variant_calibrated", **map_kw)
            except CryothermalError:
                pass  # R9 then stays not evaluable on the calibrated set
    return cal


def _grid(plans: dict, params: Parameters, torque_min_fraction: float | None,
          torque_fractions: Sequence[float] | None, torques: Sequence[float] | None) -> dict:
    """The grid of the design case's studies, as the report states it."""
    return {"f": sorted({t.f for t in plans["sweep_f_design"]}),
            "speeds": sorted({t.n for t in plans["map_design"]}),
            "torque levels": len(plans["map_design"]) // max(1, len({t.n for t in plans["map_design"]})),
            "torque_min_fraction": (float(params.engine_map.load[0]) if torque_min_fraction is None
                                    else float(torque_min_fraction))
            if torques is None and torque_fractions is None else None}


class _Aside(threading.Thread):
    """`fn()` in a thread of its own; :meth:`result` waits for it and returns or raises what it did.

    The report writes its tables and small files while the figures are drawn
    by the executor's workers: this process mostly waits for them meanwhile.
    """

    def __init__(self, fn):
        super().__init__(name="report-files", daemon=True)
        self._fn, self._out, self._exc = fn, None, None
        self.start()

    def run(self):
        try:
            self._out = self._fn()
        except BaseException as exc:  # noqa: BLE001 (handed to the caller in result())
            self._exc = exc

    def result(self):
        self.join()
        if self._exc is not None:
            raise self._exc
        return self._out


def _tables_and_side_files(out: Path, res: StudyResults, table_format: str) -> tuple[list[Claim], str]:
    """Write the study tables and units.csv, then :func:`_side_files`; returns what that returns."""
    from ..table_formats import write_table as write_in
    columns: list[str] = []
    for key, df in res.tables.items():
        write_in(df, out / f"{key}.csv", table_format)
        columns += list(df.columns)
    write_units(columns, out / "units.csv")
    mark("tables")
    return _side_files(out, res)


def _side_files(out: Path, res: StudyResults) -> tuple[list[Claim], str]:
    """Write claims.csv, calibration.csv and co2_vle.csv; (the claims, the HTML of the CO2-O2 section)."""
    claims = res.claims()
    atomic_write_text(out / "claims.csv", claims_frame(claims).to_csv(index=False, lineterminator="\n"))
    cal = res.claims_calibrated()
    if cal:
        atomic_write_text(out / "claims_calibrated.csv",
                          claims_frame(cal).to_csv(index=False, lineterminator="\n"))
    atomic_write_text(out / "calibration.csv",
                      calibration_table(res.params).to_csv(index=False, lineterminator="\n"))
    vle_df = vle_comparison(res.params)
    atomic_write_text(out / "co2_vle.csv", vle_df.to_csv(index=False, lineterminator="\n"))
    return claims, vle_html(vle_df, res.params.co2_vessel.co2_vle) + _design_points_both(out, res)


def _design_points_both(out: Path, res: StudyResults) -> str:
    """design_points_both.csv and its HTML: the design-point outputs of both sets ('' without them)."""
    if res.calibrated is None or not res.claims_calibrated():
        return ""
    from .joint_calibration import design_point_differences
    try:
        dp = design_point_differences(res.params, res.calibrated)
    except CryothermalError as exc:
        return f'<p id="design-points-both">Design points of both sets not compared: {_e(exc)}.</p>'
    atomic_write_text(out / "design_points_both.csv", dp.to_csv(index=False, lineterminator="\n"))
    rows = "".join(f"<tr><td>{_e(r.point)}</td><td>{_e(r.symbol)}</td><td>{_e(r.unit)}</td>"
                   f'<td class="num">{r.design:.4g}</td><td class="num">{r.calibrated:.4g}</td>'
                   f'<td class="num">{r.difference:+.3g}</td>'
                   f'<td class="num">{r.relative * 100:+.1f} %</td></tr>'
                   for r in dp.itertuples(index=False))
    return ('<h3 id="design-points-both">Design points: the design case and the paper-calibrated set</h3>'
            "<p>Every main output at the maximum-, average- and minimum-power points of each set (each at "
            "its own points: the fitted engine derate moves the full-load torque), SI units; also in "
            "<code>design_points_both.csv</code>.</p><table><thead><tr><th>point</th><th>symbol</th>"
            "<th>unit</th><th>design case</th><th>calibrated</th><th>difference</th><th>relative</th>"
            "</tr></thead><tbody>" + rows + "</tbody></table>")


def write_report(out_dir: str | Path, res: StudyResults, title: str | None = None,
                 executor: Executor | str | int | None = "serial", fmt: str = "png",
                 dpi: int = figs.DPI, ahead: FiguresAhead | None = None,
                 table_format: str = "csv") -> Path:
    """Write the report, the tables, the claims and the figures into `out_dir`; returns report.html.

    The figures are drawn (on `executor`, serially by default) while a
    thread of this process writes the tables, then evaluates the claims and
    writes ``claims.csv``, ``calibration.csv`` and ``co2_vle.csv``; an
    interrupt while drawing still writes the report with the figures drawn so
    far.  A figure that cannot be drawn does not stop the others: the tables,
    the claims and every figure drawn are written, then the first such error
    is raised with the figure's name in its notes (``__notes__``), and
    ``report.html`` is not written.  Every file is written atomically (:mod:`cryothermal.io`): an
    interruption leaves the old file or the new one.
    The figure files are in `fmt` (png, svg or pdf) at `dpi`.  With `ahead`
    (the :class:`FiguresAhead` given to :func:`run_studies`) the figures it
    has drawn or is drawing are not drawn again.  The study tables are written in
    `table_format` (``csv``, ``parquet`` or ``netcdf``: :mod:`cryothermal.table_formats`).
    """
    from ..table_formats import check_format
    table_format = check_format(table_format, "table_format")
    t_start = time.perf_counter()
    out = output_dir(out_dir)
    output_dir(out / "figures", "out_dir")
    items = figure_items(res)  # (copies of the tables: the thread below reads the tables themselves)
    # the workers draw from now on; the tables are on disk before any error of a figure is raised
    aside = _Aside(functools.partial(_tables_and_side_files, out, res, table_format))
    try:
        rendered, fig_interrupted, failed = _render_with(items, executor, fmt, dpi, ahead)
    except BaseException:
        aside.join()
        raise
    mark("figures")
    claims, vle_section = aside.result()
    mark("claims")
    if failed:
        figs.write_figures(rendered, out / "figures")
        _raise_failed(failed)  # the tables, the claims and the figures drawn are kept
    # the figure files (each synced to disk) are written by a thread while the page is put together
    files = _Aside(functools.partial(figs.write_figures, rendered, out / "figures"))
    try:
        from ..diagram import svg_text
        svg = svg_text()  # drawn once: the file and the page's inline copy
        atomic_write_text(out / "figures" / "plant_diagram.svg", svg)
        title = title or f"cryothermal: stationary analysis of '{res.params.case.name}'"
        prov = provenance(res.params, res.seconds + time.perf_counter() - t_start,
                          **study_times(res.tables.values()))
        write_provenance(out, res.params, prov["wall_time_s"], **study_times(res.tables.values()))
        page = _html(res, claims, rendered, title, fig_interrupted, prov, vle_section, table_format, svg)
    finally:
        files.join()
    files.result()
    path = out / "report.html"
    atomic_write_text(path, page)  # last: a report.html on disk has every file it names beside it
    mark("html")
    return path


def report(out_dir: str | Path, params: Parameters | None = None, *,
           executor: Executor | str | int | None = None, progress: bool | str | None = None,
           title: str | None = None, resume: bool = False, retry_failed: bool = False,
           **kw) -> tuple[Path, StudyResults]:
    """Run the studies (options of :func:`run_studies`) and write the report.

    One executor (a process pool on all cores by default) computes the points
    and then draws the figures; with a local pool of forked processes the
    figures of the tables complete before the last point are drawn meanwhile
    by one more process (:class:`FiguresAhead`).  Every point is kept as it is finished in
    ``out_dir/report.checkpoint.jsonl`` (:data:`CHECKPOINT`); with `resume`
    the points already there for the same parameters are reused and only the
    rest computed (`retry_failed`: the failed ones too).  Returns (path of
    report.html, results).
    """
    out = output_dir(out_dir)
    own = not isinstance(executor, Executor)
    ex = make_executor(executor)
    ahead = figures_ahead(ex)
    try:
        res = run_studies(params, executor=ex, progress=progress,
                          checkpoint=checkpoint_path(out, CHECKPOINT), resume=resume,
                          retry_failed=retry_failed, on_table=None if ahead is None else ahead.on_table, **kw)
        return write_report(out, res, title, ex, ahead=ahead), res
    finally:
        if ahead is not None:
            ahead.close()
        if own:
            ex.close()


def figures_ahead(executor: Executor, fmt: str = "png", dpi: int = figs.DPI) -> FiguresAhead | None:
    """A :class:`FiguresAhead` if `executor` is a local pool of forked processes (else None)."""
    if isinstance(executor, ProcessExecutor) and executor.start_method == "fork":
        return FiguresAhead(fmt, dpi)
    return None


__all__ = ["CHECKPOINT", "DEFAULT_VARIANT", "REPORT_F_COUNT", "FigureError", "FiguresAhead", "StudyResults",
           "figure_items",
           "figures_ahead", "make_variant",
           "render_figures", "report", "run_studies",
           "variant_diagnosis", "write_report"]
