"""Sphinx directive ``nomenclature``: the package's symbol table as tables, one per plant group.

The content comes from :data:`cryothermal.nomenclature.SYMBOLS`, so the page
cannot drift from what the code reports.  Option ``:group: NAME`` limits the
output to one group; without it every group gets a section.
"""

from __future__ import annotations

from docutils import nodes
from docutils.parsers.rst import directives
from docutils.statemachine import StringList
from sphinx.util.docutils import SphinxDirective


def _cell(text: str) -> str:
    return text.replace("|", "\\|") if text else "\\-"


def _table_lines(symbols) -> list[str]:
    lines = [".. list-table::", "   :header-rows: 1", "   :widths: 14 56 10 10", "",
             "   * - symbol", "     - meaning", "     - SI unit (files)", "     - display unit"]
    for s in symbols:
        lines += [f"   * - ``{s.name}``", f"     - {_cell(s.meaning)}", f"     - {_cell(s.unit)}",
                  f"     - {_cell(s.display)}"]
    return lines + [""]


class NomenclatureDirective(SphinxDirective):
    """Render the symbols of :mod:`cryothermal.nomenclature`."""

    option_spec = {"group": directives.unchanged}

    def run(self) -> list[nodes.Node]:
        from cryothermal.nomenclature import SYMBOLS

        wanted = self.options.get("group")
        groups: dict[str, list] = {}
        for s in SYMBOLS.values():
            groups.setdefault(s.group or "other", []).append(s)
        lines: list[str] = []
        for group, symbols in groups.items():
            if wanted and group != wanted:
                continue
            if not wanted:
                lines += [group[0].upper() + group[1:], "-" * len(group), ""]
            lines += _table_lines(symbols)
        container = nodes.section() if not wanted else nodes.container()
        self.state.nested_parse(StringList(lines, source="cryothermal.nomenclature"), self.content_offset,
                                container, match_titles=not wanted)
        return container.children


def setup(app):
    app.add_directive("nomenclature", NomenclatureDirective)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
