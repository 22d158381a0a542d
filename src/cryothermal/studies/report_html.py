"""The report's HTML page (:func:`cryothermal.studies.report.write_report` writes it): its
style, the claims tables, the calibration and variant tables, the counts and failed points,
the provenance line, and :func:`_html`, which puts them together with the figures."""

from __future__ import annotations

import base64
import html
from collections.abc import Mapping, Sequence
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING

import pandas as pd

from .._version import __version__
from ..parameters import Parameters
from ..provenance import provenance, study_times
from . import figures as figs
from .calibration import calibration_table
from .claims import Claim, headline, headline_both
from .defaults import OUR_VARIANT_CHANGES, PAPER_VARIANT_CHANGES
from .report_parts import diagram_html, files_html, note_html
from .tables import counts

if TYPE_CHECKING:
    from .report import StudyResults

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
