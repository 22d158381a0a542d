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

import base64
import functools
import html
import multiprocessing as mp
import os
import threading
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path

import pandas as pd

from .._version import __version__
from ..errors import CryothermalError, InputError
from ..io import atomic_write_text
from ..parameters import Parameters, design_case
from ..phases import mark
from ..provenance import provenance, study_times, write_provenance
from . import figures as figs
from .calibration import calibration_table
from .checkpoint import path_for as checkpoint_path
from .claims import Claim, claims_frame, evaluate_claims, headline, headline_both
from .defaults import DEFAULT_VARIANT, OUR_VARIANT_CHANGES, PAPER_VARIANT_CHANGES, REPORT_F_COUNT
from .executor import Executor, ProcessExecutor, make_executor
from .report_parts import diagram_html, files_html, note_html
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
from .tables import counts, write_units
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
    mark("plans")
    tables = run_plans(plans, executor, progress, "report", checkpoint=checkpoint, resume=resume,
                       retry_failed=retry_failed, on_table=on_table)
    mark("points")
    grid = {"f": sorted({t.f for t in plans["sweep_f_design"]}),
            "speeds": sorted({t.n for t in plans["map_design"]}),
            "torque levels": len(plans["map_design"]) // max(1, len({t.n for t in plans["map_design"]})),
            "torque_min_fraction": (float(params.engine_map.load[0]) if torque_min_fraction is None
                                    else float(torque_min_fraction))
            if torques is None and torque_fractions is None else None}
    return StudyResults(tables, params, var, dict(variant or {}), var_err,
                        time.perf_counter() - t0, grid, cal)


# ----------------------------------------------------------------------------- HTML
CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",Helvetica,Arial,sans-serif;margin:1.5em auto;
max-width:1100px;color:#222;line-height:1.4;padding:0 1em}
h1{font-size:1.5em}h2{font-size:1.25em;border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.6em}
table{border-collapse:collapse;margin:.6em 0;font-size:.88em}
th,td{border:1px solid #ccc;padding:.3em .5em;vertical-align:top;text-align:left}
th{background:#f0f0f0}
td.verdict{font-weight:bold;white-space:nowrap}
tr.holds td.verdict{background:#dff3df}
tr.partly td.verdict{background:#fdeecb}
tr.not-reproduced td.verdict{background:#f8dcdc}
tr.not-evaluable td.verdict{background:#e8e8e8;color:#555}
td.num{text-align:right;white-space:nowrap}
.warning{background:#fff3cd;border:1px solid #e0c060;padding:.6em}
.figs{display:flex;flex-wrap:wrap;gap:1em}
figure{margin:0;width:520px}figure img{width:100%;border:1px solid #ddd}
figcaption{font-size:.8em;color:#444}
code{background:#f4f4f4;padding:0 .2em}
ul.note{margin:0;padding-left:1.1em}ul.note ul{margin:.1em 0 .3em;padding-left:1.1em}
ul.note li{margin:.1em 0}ul.note li.warning{padding:.1em .3em}
figure.wide{width:100%}
#claims td:nth-child(6){min-width:30em}#claims td.verdict{width:1%}
"""


def _e(x) -> str:
    return html.escape(str(x), quote=True)


def _fig_html(f: figs.RenderedFigure) -> str:
    b64 = base64.b64encode(f.png).decode("ascii")
    # the comparisons are small multiples (a panel per speed): they take the page's width
    wide = ' class="wide"' if f.section in ("comparison", "comparison_ours") else ""
    return (f'<figure id="{_e(f.key)}"{wide}><img src="data:image/png;base64,{b64}" alt="{_e(f.title)}">'
            f'<figcaption><b>{_e(f.title)}</b> ({_e(f.case)}). {_e(f.caption)} '
            f'File: <code>figures/{_e(f.key)}.{_e(f.fmt)}</code></figcaption></figure>')


def _claims_html(claims: Sequence[Claim]) -> str:
    rows = []
    for c in claims:
        cls = c.verdict.replace(" ", "-")
        kind = _e(c.kind) + (f'<br><small>{_e(c.basis)}</small>' if c.basis else "")
        note = note_html(c)
        rows.append(f'<tr class="{cls}" id="claim-{_e(c.id)}"><td>{_e(c.id)}</td><td>{_e(c.statement)}</td>'
                    f'<td>{_e(c.value)}</td><td class="verdict">{_e(c.verdict)}</td><td>{kind}</td>'
                    f'<td>{note}</td></tr>')
    return ('<table id="claims"><thead><tr><th>claim</th><th>the paper</th><th>the model</th>'
            '<th>verdict</th><th>kind</th><th>note</th></tr></thead><tbody>' + "".join(rows)
            + "</tbody></table>")


def _side_by_side_html(design: Sequence[Claim], calibrated: Sequence[Claim]) -> str:
    """The claims of the design case and of the paper-calibrated set, side by side."""
    from .joint_calibration import FITTED_CLAIMS
    cal = {c.id: c for c in calibrated}
    rows = []
    for c in design:
        k = cal.get(c.id)
        role = "used to fit" if c.id in FITTED_CLAIMS else "held out (emergent)"
        rows.append(f'<tr id="calibrated-{_e(c.id)}"><td>{_e(c.id)}</td><td class="verdict">{_e(c.verdict)}'
                    f'</td><td>{_e(c.value)}</td><td>{_e(role)}</td><td class="verdict">'
                    f'{_e(k.verdict if k else "not computed")}</td><td>{_e(k.value if k else "")}</td>'
                    f'<td>{note_html(k) if k else ""}</td></tr>')
    return ('<h3 id="section-claims-calibrated">The claims with the paper-calibrated set</h3><p>The same '
            'grids computed with <code>paper_calibrated.toml</code> (the unknown parameters fitted jointly '
            'to R1, R2, R8, R10 and Table 1 by <code>cryothermal calibrate</code>); the claims not used to '
            'fit are the emergent ones there; for R9 the same variant changes are applied to the '
            'calibrated set. Also in <code>claims_calibrated.csv</code>.</p>'
            '<table id="claims-both"><thead><tr><th>claim</th>'
            '<th>design case</th><th>design value</th><th>in the fit</th><th>calibrated</th>'
            '<th>calibrated value</th><th>calibrated note</th></tr></thead><tbody>' + "".join(rows)
            + "</tbody></table>")


def _calibration_html(params: Parameters) -> str:
    rows = []
    for r in calibration_table(params).itertuples():
        unit = "" if r.unit == "-" else f" {r.unit}"
        val = "table" if pd.isna(r.value) else f"{r.value:.4g}{unit}"
        rng = "" if pd.isna(r.range_lo) else f"{r.range_lo:.4g}-{r.range_hi:.4g}{unit}"
        rows.append(f"<tr><td><code>{_e(r.parameter)}</code></td><td class=\"num\">{_e(val)}</td>"
                    f"<td class=\"num\">{_e(rng)}</td><td>{_e(r.source)}</td><td>{_e(r.set_for)}</td></tr>")
    return ('<table id="calibration"><thead><tr><th>parameter</th><th>value</th><th>plausible range</th>'
            '<th>source of the range</th><th>set for</th></tr></thead><tbody>' + "".join(rows)
            + "</tbody></table>")


def variant_rows(changes: Mapping) -> list[tuple[str, str, str]]:
    """(change, whose, why) of each change of the variant, from the one list in defaults.py."""
    known = {(c.section, c.key, c.value): c for c in OUR_VARIANT_CHANGES}
    rows = []
    for sec, d in changes.items():
        for key, v in d.items():
            c = known.get((sec, key, v))
            if c is not None:
                rows.append((c.label(), c.origin, c.why))
            else:
                rows.append((f"{sec}.{key}={v:g}", "given", "set with --variant"))
    return rows


def _variant_html(res: StudyResults) -> str:
    if not res.variant_changes:
        return "<p>Variant (claim R9): not computed.</p>"
    rows = "".join(f"<tr><td><code>{_e(a)}</code></td><td>{_e(b)}</td><td>{_e(c)}</td></tr>"
                   for a, b, c in variant_rows(res.variant_changes))
    txt = ('<p>Variant (claim R9), the same grids. Its changes to the parameter set (paper: the paper says '
           'so; needed: not in the paper, but the plant cannot run without it):</p>'
           '<table id="variant-changes"><thead><tr><th>change</th><th>whose</th><th>why</th></tr></thead>'
           f"<tbody>{rows}</tbody></table>")
    if "map_variant_ours" in res.tables:
        extra = [c for c in OUR_VARIANT_CHANGES if c not in PAPER_VARIANT_CHANGES]
        txt += ("<p>Our second variant, <b>not the paper's</b>, to show what R9 would take: the same and "
                + "; ".join(f"<code>{_e(c.label())}</code> ({_e(c.why)})" for c in extra)
                + ". Its map only.</p>")
    return txt


def _failed_html(tables: Mapping[str, pd.DataFrame], limit: int = 300) -> str:
    bad = [df[df["status"] != "ok"] for df in tables.values() if len(df)]
    bad = pd.concat(bad) if bad else pd.DataFrame()
    if len(bad) == 0:
        return '<p id="failed-points">Every point solved.</p>'
    rows = []
    for _, r in bad.head(limit).iterrows():
        rows.append("<tr>" + "".join(f"<td>{_e(v)}</td>" for v in (
            r["case"], r["study"], r["point"], f"{r['n']:g}", f"{r['C_r']:.4g}", f"{r['f_set']:.4g}",
            r["status"], r["error"])) + "</tr>")
    more = f"<p>... and {len(bad) - limit} more (see the CSV tables).</p>" if len(bad) > limit else ""
    return ('<table id="failed-points"><thead><tr><th>case</th><th>study</th><th>point</th>'
            '<th>n [rpm]</th><th>C_r [N m]</th><th>f</th><th>status</th><th>reason</th></tr></thead>'
            "<tbody>" + "".join(rows) + "</tbody></table>" + more)


def _counts_html(tables: Mapping[str, pd.DataFrame], suffix: str = ".csv") -> str:
    rows = []
    for k, df in tables.items():
        c = counts(df)
        rows.append(f"<tr><td><code>{_e(k)}{_e(suffix)}</code></td><td>{len(df)}</td><td>{c['ok']}</td>"
                    f"<td>{c['failed']}</td><td>{c['interrupted']}</td></tr>")
    return ('<table id="point-counts"><thead><tr><th>table</th><th>points</th><th>solved</th>'
            '<th>failed</th><th>not computed</th></tr></thead><tbody>' + "".join(rows) + "</tbody></table>")


def variant_diagnosis(res: StudyResults) -> str:
    """Why the variant does not solve, from its parameters and its failed points ('' if it does)."""
    if res.variant_error:
        return res.variant_error
    if res.variant is None:
        return ""
    vt = [res.tables.get("sweep_f_variant"), res.tables.get("map_variant")]
    vt = [d for d in vt if d is not None and len(d)]
    if not vt:
        return ""
    allv = pd.concat(vt)
    c = counts(allv)
    if c["ok"] > 0 or c["failed"] == 0:
        return ""
    reason = allv[allv["status"] == "failed"]["error"].value_counts().index[0]
    sp = res.variant.setpoints
    text = f"The variant does not solve at any point; the solver's reason: {reason}."
    if sp.p_c >= sp.p_so:
        text += (f" With the closed loop at p_c = {sp.p_c / 1e5:.3g} bar and the LOX vessel held at "
                 f"p_so = {sp.p_so / 1e5:.3g} bar, the oxygen mixing manifold (at about p_c) is at a "
                 f"higher pressure than the oxygen supply, so no O2 can flow through the OCV into it: "
                 f"the variant also needs the LOX vessel pressure set above the loop pressure plus the "
                 f"OSH and valve pressure drops (e.g. a changed setpoints.p_so), which the paper does "
                 f"not state.")
    return text


def _resumed(res: StudyResults) -> str:
    st = next(iter(res.tables.values())).attrs.get("checkpoint") if res.tables else None
    if not st or not st.get("reused"):
        return ""
    return f" ({st['reused']} of {st['total']} points reused from the checkpoint of an earlier run)"


def _provenance_html(prov: dict) -> str:
    """The report's provenance line: versions, parameter fingerprint, command line, times."""
    v = ", ".join(f"{k} {x}" for k, x in prov["versions"].items())
    return (f'<p id="provenance" class="note">Provenance: {_e(v)}; parameter fingerprint '
            f'<code>{_e(prov.get("params_key", ""))}</code>; command <code>{_e(prov["command"])}</code>; '
            f'this run took {prov["wall_time_s"]:.1f} s of wall time, its points '
            f'{prov["points_seconds"]:.1f} s of computing in all '
            f'({prov["points_reused"]} reused from the checkpoint of an earlier run); also in '
            f'<code>provenance.json</code>.</p>')


def _html(res: StudyResults, claims: Sequence[Claim], figures: Sequence[figs.RenderedFigure],
          title: str, figures_interrupted: bool = False, prov: dict | None = None,
          vle_section: str = "", table_format: str = "csv", diagram_svg: str | None = None) -> str:
    from ..table_formats import SUFFIXES
    p = res.params
    src = Path(p.source).name if p.source else "design case"
    now = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
    prov = prov or provenance(p, res.seconds, **study_times(res.tables.values()))
    parts = [f"<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>{_e(title)}</title>"
             f"<style>{CSS}</style></head><body>", f"<h1>{_e(title)}</h1>",
             f"<p>cryothermal {__version__}; parameter set <code>{_e(p.case.name)}</code> "
             f"(<code>{_e(src)}</code>); computed {now}{_e(_resumed(res))}.</p>", _provenance_html(prov)]
    if res.interrupted:
        parts.append('<p class="warning" id="interrupted">The run was interrupted: the points not '
                     'computed are marked <code>interrupted</code> in the tables, and the claims and '
                     'figures below use only the points that were computed.</p>')
    if figures_interrupted:
        parts.append('<p class="warning" id="figures-interrupted">Drawing the figures was interrupted: '
                     'some figures are missing.</p>')
    cal_claims = res.claims_calibrated()
    both = f'<p id="headline-both"><b>{_e(headline_both(claims, cal_claims))}.</b></p>' if cal_claims else ""
    parts.append(f'<h2>Claims of the paper</h2>{both}<p id="headline"><b>{_e(headline(claims))}.</b></p>'
                 "<p>Each claim is judged against the paper's own words and numbers (the limits and the "
                 "sentences they come from are in <code>cryothermal/studies/claims.py</code>), over every "
                 "point it speaks of, the points below the mission's minimum power included. Each model "
                 "value is computed from the tables of this run. Verdicts: <i>holds</i>; <i>partly</i> "
                 "(the note says which part); <i>not reproduced</i>; <i>not evaluable</i> (the run cannot "
                 "decide it; not a failure). Kind: <i>emergent</i> (follows from the physics), "
                 "<i>calibrated</i> (a parameter was set so that the claim is met; see the calibration "
                 "table below) or <i>identity</i> (true by construction).</p>")
    parts.append(_claims_html(claims))
    if cal_claims:
        parts.append(_side_by_side_html(claims, cal_claims))
    parts.append(vle_section)
    parts.append('<h2 id="section-calibration">Calibration: the parameters set to meet a claim</h2>'
                 "<p>Values from the parameter set of this run; the plausible ranges are those the "
                 "robustness study (<code>cryothermal robustness</code>) samples. Also in "
                 "<code>calibration.csv</code>.</p>")
    parts.append(_calibration_html(p))
    g = res.grid
    f_txt = ", ".join(f"{v:.3g}" for v in g.get("f", []))
    n_txt = ", ".join(f"{v:g}" for v in g.get("speeds", []))
    lo = g.get("torque_min_fraction")
    parts.append(diagram_html(diagram_svg))
    parts.append(f"<h2>Studies</h2><p>f sweep at the minimum- and maximum-power design points, f = "
                 f"{_e(f_txt)}; operating map at n = {_e(n_txt)} rpm with {g.get('torque levels')} torque "
                 f"levels per speed" + (f" from {lo:g} C_max(n) (the engine map's lowest torque) to "
                                        f"C_max(n)" if lo else "")
                 + ". The points below the mission's minimum continuous power (2.5 kW useful, the paper's "
                 "Table 1) are computed, kept in the tables (column <code>below_min_power</code>) and drawn "
                 "as hollow rings.</p>")
    parts.append(_variant_html(res))
    diag = variant_diagnosis(res)
    if diag:
        parts.append(f'<p class="warning" id="variant-diagnosis">{_e(diag)}</p>')
    parts.append(_counts_html(res.tables, SUFFIXES[table_format]))
    sections = [("sweep_f_design", "Design case: f sweep (cf. the paper's Figs 6-8)"),
                ("map_design", "Design case: operating map (cf. the paper's Figs 9-19)"),
                ("sweep_f_variant", "Variant: f sweep"), ("map_variant", "Variant: operating map"),
                ("comparison", "Variant against the design case (R9)"),
                ("comparison_ours", "Our second variant (not the paper's) against the design case")]
    for key, head in sections:
        fs = [f for f in figures if f.section == key]
        if key in res.tables or key == "comparison" or (key == "comparison_ours"
                                                        and "map_variant_ours" in res.tables):
            parts.append(f'<h2 id="section-{key}">{_e(head)}</h2>')
            if fs:
                parts.append('<div class="figs">' + "".join(_fig_html(f) for f in fs) + "</div>")
            else:
                parts.append("<p>No figure: no point of this study solved.</p>")
    parts.append("<h2>Points that did not solve</h2>")
    parts.append(_failed_html(res.tables))
    parts.append(files_html(table_format, figures[0].fmt if figures else "png"))
    parts.append("</body></html>")
    return "\n".join(parts)


def _plain(df: pd.DataFrame | None) -> pd.DataFrame | None:
    """A copy of `df` for the figures and the claims: the same values, without ``attrs``, consolidated.

    pandas copies ``attrs`` deeply into every frame an operation returns; the
    units dictionary there is neither drawn nor judged, and copying it into
    each of the many selections cost about a tenth of the figures' time.  A
    table is built column by column (one block of memory per column); the
    copy holds one block per dtype, so that selecting rows takes a few
    blocks instead of every column (5 times faster).
    """
    if df is None:
        return None
    out = df.copy()  # a deep copy consolidates the blocks
    out.attrs = {}
    return out


def figure_items(res: StudyResults) -> list[tuple]:
    """Descriptions of every figure of the report (see :func:`figures.render_item`)."""
    return _items({k: _plain(df) for k, df in res.tables.items()})


def _items(tables: Mapping[str, pd.DataFrame | None]) -> list[tuple]:
    """The figure items of `tables` (copies by :func:`_plain`); those of a missing table are left out."""
    items = []
    for key, df in tables.items():
        if df is None or counts(df)["ok"] == 0 or key == "map_variant_ours" or key.endswith("_calibrated"):
            continue  # the calibrated set's claims are in the side-by-side table, its tables in CSV
        case = key.split("_")[-1]
        specs = figs.SWEEP_FIGURES if key.startswith("sweep") else figs.MAP_FIGURES
        items += [("draw", df, s.key, case, key) for s in specs]
    dm, vm = tables.get("map_design"), tables.get("map_variant")
    if dm is not None and vm is not None and counts(dm)["ok"] and counts(vm)["ok"]:
        items.append(("compare", dm, vm, "CLF", "comparison"))
    om = tables.get("map_variant_ours")
    if dm is not None and om is not None and counts(dm)["ok"] and counts(om)["ok"]:
        items.append(("compare", dm, om, "CLF", "comparison_ours"))
    return items


def _item_id(item: tuple) -> tuple:
    """What a figure item draws, without its tables: ``(kind, figure, case or symbol, section)``."""
    return (item[0], item[2], item[3], item[4]) if item[0] == "draw" else (item[0], item[3], item[4])


class FiguresAhead:
    """The figures of the tables already complete, drawn by a process of their own during the run.

    A point that takes long (one that loads the exact property path: seconds)
    leaves a worker with nothing to do at the end of the points, and the
    figures wait for the last point.  Passed as ``on_table`` to
    :func:`run_studies` (:meth:`on_table`), this object has one more process
    (forked from this one, like the workers) draw the figures of every table
    whose last point is in; :func:`write_report` (``ahead=``) takes those it
    has drawn or is drawing and has the executor draw the rest.  A figure is
    drawn from the same rows either way, so it is the same figure.  A figure
    whose drawing ahead failed is drawn again by :func:`write_report`, which
    reports the error.
    """

    def __init__(self, fmt: str = "png", dpi: int = figs.DPI):
        self.fmt, self.dpi = fmt, dpi
        self._tables: dict[str, pd.DataFrame] = {}
        self._futures: dict = {}
        self._pool = None
        self._closed = False

    def on_table(self, name: str, table: pd.DataFrame) -> None:
        """A table is complete: draw the figures that it (with the tables before it) makes possible."""
        if self._closed:
            return
        try:
            self._tables[name] = _plain(table)
            new = [it for it in _items(self._tables) if _item_id(it) not in self._futures]
            if not new:
                return
            if self._pool is None:
                from concurrent.futures import ProcessPoolExecutor

                from .executor import _worker_init
                self._pool = ProcessPoolExecutor(1, mp_context=mp.get_context("fork"),
                                                 initializer=_worker_init, initargs=(os.getpid(),))
            fn = functools.partial(_render_safely, fmt=self.fmt, dpi=self.dpi)
            for it in new:
                self._futures[_item_id(it)] = self._pool.submit(fn, it)
        except Exception:  # noqa: BLE001 (drawing ahead only saves time: write_report draws the figure)
            self.close()

    def close(self) -> None:
        """Start no further figure; the one being drawn is finished (see :meth:`drawn`)."""
        self._closed = True
        for f in self._futures.values():
            f.cancel()
        if self._pool is not None:
            # its process finishes the figure it is drawing, then exits
            self._pool.shutdown(wait=False, cancel_futures=True)
            self._pool = None

    def taken(self) -> set:
        """Ids (:func:`_item_id`) of the figures drawn or being drawn; call after :meth:`close`."""
        return {k for k, f in self._futures.items() if not f.cancelled()}

    def drawn(self) -> tuple[dict, bool]:
        """({id: figure} of every figure drawn, interrupted); waits for the one being drawn."""
        self.close()
        out, interrupted = {}, False
        try:
            for k, f in self._futures.items():
                if not f.cancelled():
                    try:
                        got = f.result()
                    except Exception:  # noqa: BLE001 (drawn again by write_report, which raises)
                        continue
                    if isinstance(got, figs.RenderedFigure):  # a failure is drawn again, and raised
                        out[k] = got
        except KeyboardInterrupt:
            interrupted = True
        return out, interrupted


@dataclass
class _Failed:
    """A figure that could not be drawn: its file stem, the error and where it was raised."""

    key: str
    error: BaseException
    trace: str = ""


class FigureError(RuntimeError):
    """Raised by :func:`render_figures` when a figure could not be drawn (its name in the message)."""


def _render_safely(item: tuple, fmt: str = "png", dpi: int = figs.DPI) -> figs.RenderedFigure | _Failed:
    """:func:`figures.render_item`, a failure returned (with the figure's name), not raised.

    An executor that runs its items in its own thread (the serial one) would
    stop at the first error and draw none of the figures after it.
    """
    try:
        return figs.render_item(item, fmt=fmt, dpi=dpi)
    except Exception as exc:  # noqa: BLE001 (handed back to write_report, which raises it)
        import traceback
        return _Failed(figs.item_key(item), exc, traceback.format_exc())


def _raise_failed(failed: Sequence[_Failed]) -> None:
    """Raise the error of the first figure of `failed`, its name (and the others') added as notes."""
    if not failed:
        return
    first = failed[0]
    names = ", ".join(f"'{f.key}'" for f in failed)
    exc = first.error
    if not isinstance(exc, BaseException):  # pragma: no cover (an error that did not come back)
        exc = FigureError(str(exc))
    exc.add_note(f"figure '{first.key}' could not be drawn"
                 + (f" (nor could {len(failed) - 1} more: {names})" if len(failed) > 1 else ""))
    if first.trace:
        exc.add_note(f"where it was raised (the process that drew it):\n{first.trace.rstrip()}")
    raise exc


def render_figures(res: StudyResults, executor: Executor | str | int | None = "serial",
                   fmt: str = "png", dpi: int = figs.DPI) -> tuple[list[figs.RenderedFigure], bool]:
    """Every figure of the report, in report order; (figures, interrupted).

    Each is rendered to PNG (embedded in the report) and to `fmt` at `dpi`.
    An interrupt keeps the figures drawn so far.  A figure that cannot be
    drawn does not stop the others; the first such error is then raised, the
    figure's name in its notes (``__notes__``).
    """
    got, interrupted, failed = _render(figure_items(res), executor, fmt, dpi)
    _raise_failed([failed[i] for i in sorted(failed)])
    return [got[i] for i in sorted(got)], interrupted


def _render(items: list[tuple], executor, fmt: str, dpi: int
            ) -> tuple[dict[int, figs.RenderedFigure], bool, dict[int, _Failed]]:
    """The figures of `items` (:func:`figure_items`) on `executor`.

    Returns ({position: figure}, interrupted, {position: failure}): every
    figure is attempted, whichever fails.
    """
    got: dict[int, figs.RenderedFigure] = {}
    failed: dict[int, _Failed] = {}
    own = not isinstance(executor, Executor)
    ex = make_executor(executor)
    interrupted = False
    try:
        for c in ex.imap_unordered(functools.partial(_render_safely, fmt=fmt, dpi=dpi), items):
            if c.error is not None:  # lost by the executor (a worker died, a result not picklable)
                failed[c.index] = _Failed(figs.item_key(items[c.index]), c.error)
            elif isinstance(c.result, _Failed):
                failed[c.index] = c.result
            else:
                got[c.index] = c.result
    except KeyboardInterrupt:
        interrupted = True
    finally:
        if own:
            ex.close()
    return got, interrupted, failed


def _render_with(items: list[tuple], executor, fmt: str, dpi: int, ahead: FiguresAhead | None
                 ) -> tuple[list[figs.RenderedFigure], bool, list[_Failed]]:
    """As :func:`_render` for `items`, in report order; those of `ahead` (drawn or being drawn)
    taken from it.  Returns (figures, interrupted, failures)."""
    if ahead is not None and (ahead.fmt, ahead.dpi) != (fmt, dpi):
        ahead.close()
        ahead = None
    if ahead is None:
        got, interrupted, failed = _render(items, executor, fmt, dpi)
        return [got[i] for i in sorted(got)], interrupted, [failed[i] for i in sorted(failed)]
    ahead.close()
    taken = ahead.taken()
    rest = [i for i, it in enumerate(items) if _item_id(it) not in taken]
    try:
        part, interrupted, part_failed = _render([items[i] for i in rest], executor, fmt, dpi)
    finally:
        before, stopped = ahead.drawn()
    interrupted = interrupted or stopped
    got = {rest[j]: f for j, f in part.items()}
    failed = {rest[j]: f for j, f in part_failed.items()}
    for i, it in enumerate(items):
        f = before.get(_item_id(it))
        if f is not None:
            got[i] = f
    missing = [i for i in range(len(items)) if i not in got and i not in failed]
    if missing and not interrupted:
        # a figure whose drawing ahead failed (or its process died): drawn again, which reports its error
        again, interrupted, again_failed = _render([items[i] for i in missing], executor, fmt, dpi)
        got.update({missing[j]: f for j, f in again.items()})
        failed.update({missing[j]: f for j, f in again_failed.items()})
    return [got[i] for i in sorted(got)], interrupted, [failed[i] for i in sorted(failed)]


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
