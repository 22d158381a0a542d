"""The parts of the report's HTML a reader sees as lists: a claim's note as bullets, the plant
diagram, the "Files" section (:mod:`cryothermal.studies.report` puts them together)."""

from __future__ import annotations

import html

from .claims import Claim


def _e(x) -> str:
    return html.escape(str(x), quote=True)


def note_html(c: Claim) -> str:
    """A claim's note as bullet lists: its parts under what became of them (holds, partly, not
    reproduced, not evaluable), then its remarks, one bullet each (the note's text if the claim
    carries no parts)."""
    if not c.groups and not c.remarks:
        note = _e(c.note)
        for mark in ("holds: ", "partly: ", "not reproduced: ", "not evaluable: "):
            note = note.replace(f". {mark}", f".<br><b>{mark}</b>")
            if note.startswith(mark):
                note = f"<b>{mark}</b>" + note[len(mark):]
        return note
    items = []
    lead = c.note.split(". ", 1)[0] if c.note.startswith("not evaluated:") else ""
    if lead:   # the run was interrupted before the claim's points were all computed
        items.append(f'<li class="warning">{_e(lead)}</li>')
    for mark, labels in c.groups:
        sub = "".join(f"<li>{_e(lab)}</li>" for lab in labels)
        items.append(f'<li><b class="mark">{_e(mark)}</b><ul>{sub}</ul></li>')
    for r in c.remarks:
        items += _remark_items(r)
    return '<ul class="note">' + "".join(items) + "</ul>"


#: a remark longer than this is cut into one bullet per clause (at its top-level semicolons)
_LONG_REMARK = 160


def _clauses(text: str) -> list[str]:
    """`text` cut at its semicolons outside parentheses."""
    out, depth, start = [], 0, 0
    for k, ch in enumerate(text):
        depth += (ch == "(") - (ch == ")")
        if ch == ";" and depth == 0:
            out.append(text[start:k].strip())
            start = k + 1
    out.append(text[start:].strip())
    return [t for t in out if t]


def _remark_items(remark: str) -> list[str]:
    """One remark of a claim's note as bullets: a list of readings "(a) ...; (b) ..." under its
    head, a long remark one bullet per clause."""
    import re
    text = remark.strip().rstrip(".")
    m = re.search(r"\(a\)\s", text)
    if m and re.search(r";\s*\(b\)\s", text[m.start():]):
        head = text[:m.start()].rstrip(" :;")
        readings = re.split(r";\s*(?=\([b-z]\)\s)", text[m.start():])
        sub = "".join(f"<li>{_e(t.strip())}</li>" for t in readings)
        return [f"<li>{_e(head)}:<ul>{sub}</ul></li>"]
    parts = _clauses(text) if len(text) > _LONG_REMARK else [text]
    return [f"<li>{_e(t[0].upper() + t[1:])}{'' if t.endswith('.') else '.'}</li>" for t in parts]


def diagram_html(svg: str | None = None) -> str:
    """The plant diagram (the paper's Fig. 1, drawn from the model's block list) as inline SVG;
    `svg` is :func:`cryothermal.diagram.svg_text` if already drawn."""
    from ..diagram import inline_svg
    return ('<h2 id="section-plant">The plant</h2><p>The blocks, streams and states of the model and '
            "its five control loops (the paper's Fig. 1, drawn from the model's own block, state and "
            "loop lists by <code>cryothermal.diagram</code>; also in "
            "<code>figures/plant_diagram.svg</code>).</p>"
            f'<div class="diagram">{inline_svg("Plant diagram of the Cryo-thermal plant", svg)}</div>')


#: what the study tables' files hold, by --format
_TABLE_FILES = {
    "csv": "The study tables are CSV files with one header row, the symbols, and numbers below it "
           "(a plain <code>pandas.read_csv</code> reads them); their SI units (speeds in rpm), display "
           "units and meanings are in <code>units.csv</code>",
    "parquet": "The study tables are Parquet files (<code>pandas.read_parquet</code>); each column's SI "
               "unit and meaning are in its field's metadata, all the units in the schema metadata "
               "<code>cryothermal.units</code>; <code>units.csv</code> lists them too",
    "netcdf": "The study tables are NetCDF-4 files (<code>xarray.open_dataset</code>) on the study's "
              "grid, with the CF attributes <code>units</code> and <code>long_name</code> on every "
              "variable; <code>units.csv</code> lists them too",
}


def files_html(table_format: str, figure_format: str) -> str:
    """The report's "Files" section: what each file holds."""
    items = [_TABLE_FILES[table_format],
             "<code>claims.csv</code> is the claims table above (<code>claims_calibrated.csv</code> "
             "with the paper-calibrated set), <code>calibration.csv</code> the calibration table, "
             "<code>co2_vle.csv</code> the CO2-O2 equilibrium at the design points, "
             "<code>design_points_both.csv</code> the design points of both sets",
             f"<code>figures/</code> holds every figure as {_e(figure_format.upper())}, and the plant "
             "diagram as <code>plant_diagram.svg</code>",
             "<code>provenance.json</code> records the versions, the parameter fingerprint, the "
             "command line and the time taken"]
    return '<h2 id="section-files">Files</h2><ul>' + "".join(f"<li>{i}.</li>" for i in items) + "</ul>"


__all__ = ["diagram_html", "files_html", "note_html"]
