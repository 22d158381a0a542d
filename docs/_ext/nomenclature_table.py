"""Sphinx directive ``nomenclature``: the package's symbol table, one table per plant group.

The content comes from :data:`cryothermal.nomenclature.SYMBOLS`, so the page
cannot drift from what the code reports.  The tables are built as docutils
nodes, so the directive works the same in reStructuredText and MyST pages.
Option ``:group: NAME`` limits the output to one group; without it every group
gets a section of its own.
"""

from __future__ import annotations

from docutils import nodes
from docutils.parsers.rst import directives
from sphinx.util.docutils import SphinxDirective

HEADER = ("symbol", "meaning", "SI unit (files)", "display unit")
WIDTHS = (14, 56, 15, 15)


def _entry(text: str, literal: bool = False) -> nodes.entry:
    para = nodes.paragraph()
    para += nodes.literal(text, text) if literal else nodes.Text(text or "–")
    return nodes.entry("", para)


def _row(cells, literal_first: bool = False) -> nodes.row:
    row = nodes.row()
    for i, text in enumerate(cells):
        row += _entry(text, literal=literal_first and i == 0)
    return row


def symbol_table(symbols) -> nodes.table:
    """A four-column table (symbol, meaning, SI unit, display unit) of `symbols`."""
    table = nodes.table(classes=["nomenclature"])
    group = nodes.tgroup(cols=len(HEADER))
    table += group
    for w in WIDTHS:
        group += nodes.colspec(colwidth=w)
    head = nodes.thead()
    head += _row(HEADER)
    group += head
    body = nodes.tbody()
    for s in symbols:
        body += _row((s.name, s.meaning, "–" if s.unit == "-" else s.unit,
                      "–" if s.display == "-" else s.display), literal_first=True)
    group += body
    return table


class NomenclatureDirective(SphinxDirective):
    """Render the symbols of :mod:`cryothermal.nomenclature`."""

    option_spec = {"group": directives.unchanged}

    def run(self) -> list[nodes.Node]:
        from cryothermal.nomenclature import SYMBOLS

        groups: dict[str, list] = {}
        for s in SYMBOLS.values():
            groups.setdefault(s.group or "other", []).append(s)
        wanted = self.options.get("group")
        if wanted:
            return [symbol_table(groups.get(wanted, []))]
        out = []
        for name, symbols in groups.items():
            section = nodes.section(ids=[nodes.make_id(f"nomenclature-{name}")])
            section += nodes.title(text=name[0].upper() + name[1:])
            section += symbol_table(symbols)
            out.append(section)
        return out


def setup(app):
    app.add_directive("nomenclature", NomenclatureDirective)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
