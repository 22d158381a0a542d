"""What a reader of the report and the notebooks sees: axis labels, the R9 small multiples,
claim notes as bullet lists, the plant diagram inline, the Files text, the notebooks' helpers."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from cryothermal.nomenclature import SYMBOLS
from cryothermal.studies.claims import Claim
from cryothermal.studies.figures import _LINKS, axis_label, compare_figure, label_words

NOTEBOOKS = Path(__file__).resolve().parents[1] / "docs" / "notebooks"


@pytest.mark.parametrize("symbol, label", [
    ("f", "compressor mass flow coefficient f [–]"),
    ("CLF", "compression loss factor CLF [%]"),
    ("p_c", "closed-loop pressure p_c [bar]"),          # an aside in parentheses is left out
    ("T_e", "cooling water temperature T_e [°C]"),
    ("m_de_min", "theoretical minimum of the compressor delivery m_de_min [g/s]"),
])
def test_axis_labels_read_as_written_by_hand(symbol, label):
    assert axis_label(symbol) == label


def test_no_axis_label_has_a_stray_symbol_or_aside():
    for name, s in SYMBOLS.items():
        words = label_words(s.meaning).split()
        assert words and "(" not in " ".join(words), (name, words)
        # a symbol inside the words belongs to the sentence ("... to p_c at T_ws"), never dangles
        for k, w in enumerate(words):
            if w in SYMBOLS or "_" in w:
                assert k > 0 and words[k - 1] in _LINKS | {"/"} | {"and"}, (name, words)


def _maps(speeds=(1500.0, 2000.0, 2500.0, 3000.0), offset=0.0):
    rows = [dict(case="c", study="map", point=f"n={n:g}", status="ok", n=n, C_r=c, f_set=1.3,
                 CLF=0.1 + 0.002 * c + offset, below_min_power=0.0)
            for n in speeds for c in np.linspace(10.0, 40.0, 4)]
    return pd.DataFrame(rows)


def test_r9_comparison_is_small_multiples_one_panel_per_speed():
    fig = compare_figure(_maps(), _maps(offset=-0.02), "CLF")
    shown = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title() for ax in shown] == [f"n = {n:g} rpm" for n in (1500, 2000, 2500, 3000)]
    for ax in shown:
        assert len(ax.get_lines()) == 2          # the design case and the variant, nothing more
        assert {ln.get_linestyle() for ln in ax.get_lines()} == {"-", "--"}
    assert len({ax.get_ylim() for ax in shown}) == 1 and len({ax.get_xlim() for ax in shown}) == 1
    assert all(ax.get_ylabel() == axis_label("CLF") for ax in shown if ax.get_subplotspec().is_first_col())


def test_claim_notes_are_bullet_lists():
    from cryothermal.studies.claims import _claim
    from cryothermal.studies.report_parts import note_html
    c = _claim("R3", "CLF 7 to 29 %", [("falls with torque", True), ("below 13 %", False),
                                       ("below 8 % at full load", True)], ["a remark on it"])
    assert c.verdict == "partly" and c.note.startswith("holds: falls with torque; below 8 % at full load.")
    html = note_html(c)
    assert html.startswith('<ul class="note">')
    assert re.findall(r'<b class="mark">([^<]+)</b>', html) == ["holds", "not reproduced"]
    assert "<li>falls with torque</li><li>below 8 % at full load</li>" in html
    assert "<li>A remark on it.</li>" in html
    # a claim made elsewhere (no parts kept) shows its note as it is
    assert note_html(Claim("R12", "s", "v", "holds", "holds: it does.")) == "<b>holds: </b>it does."


def test_report_files_text_and_diagram():
    from cryothermal.studies.report_parts import diagram_html, files_html
    text = files_html("csv", "png")
    assert "one header row" in text and "second" not in text and "units.csv" in text
    assert ".parquet" not in text and "Parquet" in files_html("parquet", "svg")
    d = diagram_html()
    assert "<?xml" not in d and d.count("<svg") == 1 and "OSH" in d and "LOX vessel" in d


def _cells(nb: Path) -> list[str]:
    return ["".join(c["source"]) for c in json.loads(nb.read_text())["cells"] if c["cell_type"] == "code"]


@pytest.mark.parametrize("nb", sorted(p.name for p in NOTEBOOKS.glob("*.ipynb")))
def test_notebooks_use_the_package_helpers(nb):
    code = "\n".join(_cells(NOTEBOOKS / nb))
    assert "def shown(" not in code and "def in_units(" not in code
    assert "SYMBOLS[" not in code            # display units come from ct.to_display
    # a claims table shows the verdict in words, not the column holds (False for "partly")
    assert not re.search(r'\[\[[^\]]*"holds"', code)
    if "claims_frame(" in code:
        assert re.search(r'\[\[[^\]]*"verdict"', code)


def test_to_display_heads_columns_with_units():
    import cryothermal as ct
    df = pd.DataFrame({"point": ["a"], "p_sc": [2e6], "T_sc": [230.0], "status": ["ok"]})
    out = ct.to_display(df, labels=True)
    assert list(out.columns) == ["point", "p_sc [bar]", "T_sc [degC]", "status"]
    assert out["p_sc [bar]"].iloc[0] == pytest.approx(20.0)
    assert out.attrs["units"]["p_sc"] == "bar"


def test_long_remarks_are_cut_into_bullets():
    from cryothermal.studies.report_parts import _remark_items
    readings = _remark_items("The quantity is not defined; its readings: (a) one thing (x; y); (b) another; "
                             "(c) a third, not evaluable.")
    assert len(readings) == 1 and readings[0].startswith("<li>The quantity is not defined; its readings:<ul>")
    assert readings[0].count("<li>") == 4 and "<li>(a) one thing (x; y)</li>" in readings[0]
    long = ("Outside at " + ", ".join(f"{n} rpm (x; y)" for n in range(1500, 3000, 100))
            + " ...; at low torque more")
    assert _remark_items(long)[1] == "<li>At low torque more.</li>"
    assert _remark_items(long)[0].endswith(" ...</li>")
    assert _remark_items("short; kept whole") == ["<li>Short; kept whole.</li>"]
