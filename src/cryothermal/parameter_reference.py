"""The parameter reference: every key of a parameter file with what the code knows of it.

Each row joins three sources, none typed again here:

* the value, loaded and checked by :func:`cryothermal.parameters.loading.load_parameters`;
* the SI unit and the allowed range, the metadata of the section's dataclass in
  :mod:`cryothermal.parameters` (what loading enforces);
* the meaning, the source and whether the value is calibrated, from the comment the
  parameter file keeps next to the value (``# [unit] text``, continued on the lines below);
* for the parameters of :data:`cryothermal.studies.calibration.PARAMETERS` (the report's
  calibration table and the robustness study's ranges), their plausible range and the claim
  they were calibrated for.

The documentation's parameter page is this table; :func:`check` finds a key without a
comment, or a comment whose ``[unit]`` is not the unit the code reads the value in.
"""

from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass
from pathlib import Path

_SECTION = re.compile(r"^\[(\w+)\]\s*(#.*)?$")
_KEY = re.compile(r"^(\w+)\s*=\s*(\"[^\"]*\"|[^#]*?)\s*(?:#\s?(.*))?$")
_MORE = re.compile(r"^\s+#\s?(.*)$")
_UNIT = re.compile(r"^\[([^\]]*)\]\s*")


@dataclass(frozen=True)
class ParameterRow:
    """One key of a parameter file."""

    section: str
    key: str
    value: object  # as loaded (SI; strings as written)
    unit: str  # SI unit the code reads the value in ("" for strings and pure numbers)
    allowed: str  # the range (or choices) loading enforces
    note: str  # the file's comment: meaning, source, reasoning
    source: str  # "paper ..." where the note cites the paper, else "ours (reasoned in the note)"
    calibrated: str  # "calibrated for R.." / "chosen for R.." or ""
    plausible: str  # the plausible range the note gives, or ""
    optional: bool  # the key may be left out (a default applies)

    @property
    def meaning(self) -> str:
        """The note's first clause (up to its first ``;`` or ``:``)."""
        return re.split(r"[;:]\s", self.note, maxsplit=1)[0].strip()


def file_comments(path: str | Path) -> dict[tuple[str, str], str]:
    """``{(section, key): comment}`` of a TOML parameter file, continuation lines joined."""
    notes: dict[tuple[str, str], list[str]] = {}
    section, current = "", None
    for line in Path(path).read_text().splitlines():
        m = _SECTION.match(line)
        if m:
            section, current = m.group(1), None
            continue
        m = _KEY.match(line)
        if m and section:
            current = (section, m.group(1))
            notes[current] = [m.group(3) or ""]
            continue
        m = _MORE.match(line)
        if m and current is not None:
            notes[current].append(m.group(1))
            continue
        current = None  # a comment at the margin (of the section) or a blank line
    return {k: re.sub(r"\s+", " ", " ".join(v)).strip() for k, v in notes.items()}


def _allowed_text(fdef) -> str:
    """The range or choices loading enforces for field `fdef`."""
    from . import parameters as prm

    meta = fdef.metadata
    if meta.get("choices"):
        return " or ".join(f'"{c}"' for c in meta["choices"])
    rng = meta.get("range")
    if rng is None:
        return "a text (file name or label)"
    text = prm._range_text(rng)
    if fdef.type in (int, "int"):
        text += ", an integer"
    return text


def _classify(note: str) -> tuple[str, str, str]:
    """Source, calibration and plausible range named in a note."""
    cited = re.findall(r"paper,? (?:Table|Tables|Fig\.|eq\.) \d+", note)
    if cited:
        source = ", ".join(dict.fromkeys(c.replace(",", "") for c in cited))
    elif re.search(r"the paper's value|\(paper\)", note) and "Not a paper value" not in note:
        source = "paper"
    else:
        source = "ours (reasoned in the note)"
    cal = ""
    m = re.search(r"(CALIBRATED|CHOSEN) (for [^;.(]+)", note)
    if m:
        cal = f"{m.group(1).lower()} {m.group(2).strip()}"
    m = re.search(r"plausible(?: range)? (-?\d.*?)(?:; |\. | \(|, |\)|$)", note)
    plausible = m.group(1).strip() if m else ""
    return source, cal, plausible


def field_comments(cls) -> dict[str, str]:
    """The ``#:`` comments above the fields of dataclass `cls` in its source."""
    import inspect

    out, pending = {}, []
    for line in inspect.getsource(cls).splitlines():
        t = line.strip()
        if t.startswith("#:"):
            pending.append(t[2:].strip())
            continue
        m = re.match(r"(\w+)\s*:", t)
        if m and pending:
            out[m.group(1)] = " ".join(pending)
        pending = []
    return out


def reference_rows(path: str | Path | None = None) -> list[ParameterRow]:
    """Every key of parameter file `path` (the design case when None), section by section in
    the order of :class:`cryothermal.parameters.paramset.Parameters`, with its optional keys."""
    from . import parameters as prm

    p = Path(path) if path is not None else prm.DESIGN_CASE
    params = prm.load_parameters(p)
    notes = file_comments(p)
    from .nomenclature import SYMBOLS
    from .studies.calibration import PARAMETERS as UNCERTAIN

    uncertain = {u.path: u for u in UNCERTAIN}
    rows = []
    for sec, cls in prm._SECTION_TYPES.items():
        values = getattr(params, sec)
        code_notes = field_comments(cls)
        for fdef in dataclasses.fields(cls):
            note = notes.get((sec, fdef.name), "") or code_notes.get(fdef.name, "")
            if not note and fdef.name in SYMBOLS and sec != "setpoints":
                note = SYMBOLS[fdef.name].meaning
            unit = fdef.metadata.get("unit", "")
            m = _UNIT.match(note)
            if m:
                note = note[m.end():]
            optional = fdef.default is not dataclasses.MISSING
            note = re.sub(r":\w+:`~?([^`]*)`", r"\1", note)  # reST roles of the code's comments
            if fdef.name not in [k for (sc, k) in notes if sc == sec] and optional:
                note = (note + "; " if note else "") + "optional key, absent from this file: " \
                    "its default applies"
            source, cal, plausible = _classify(note) if note else ("", "", "")
            u = uncertain.get(f"{sec}.{fdef.name}")
            if u is not None:  # the calibration table's range and claim
                plausible = f"{u.lo:g}-{u.hi:g} {u.unit}".replace(" -", "")
                if u.claim and not cal:
                    cal = f"calibrated for {u.claim}"
            rows.append(ParameterRow(sec, fdef.name, getattr(values, fdef.name), unit,
                                     _allowed_text(fdef), note, source, cal, plausible, optional))
    return rows


def check(path: str | Path | None = None) -> list[str]:
    """Problems of the comments of parameter file `path`: a key without one, a ``[unit]`` not
    the unit the code reads the key in.  Empty when every key is documented."""
    from . import parameters as prm

    p = Path(path) if path is not None else prm.DESIGN_CASE
    notes = file_comments(p)
    problems = []
    for sec, cls in prm._SECTION_TYPES.items():
        for fdef in dataclasses.fields(cls):
            note = notes.get((sec, fdef.name))
            if note is None:
                continue  # an optional key left out
            if not note.strip() and fdef.metadata.get("range") is not None:
                problems.append(f"[{sec}] {fdef.name} has no comment")
                continue
            m = _UNIT.match(note)
            unit = fdef.metadata.get("unit", "")
            if m and not _same_unit(m.group(1), unit):
                problems.append(f"[{sec}] {fdef.name}: the comment says [{m.group(1)}], "
                                f"the code reads {unit or '-'}")
    return problems


def _same_unit(written: str, si: str) -> bool:
    """Whether the ``[unit]`` of a comment is the SI unit `si` of the field."""
    w = written.strip()
    if si in ("", "-"):
        return w in ("-", "")
    if si == "K diff":
        return w == "K"
    return w == si or w.split("/")[0] == si  # "m3/rev" for "m3": a per-revolution volume


def _num(v: float) -> str:
    return f"{v:g}".replace("e+0", "e").replace("e-0", "e-").replace("e+", "e")


def format_value(row: ParameterRow) -> str:
    """The design value as written for people: SI with its unit, and in the engineering unit
    the reports use where that differs (degC for a temperature, bar for a pressure, kWh for
    an energy)."""
    v = row.value
    if v is None:
        return "(absent)"
    if isinstance(v, str):
        return f'"{v}"'
    u = "K" if row.unit == "K diff" else row.unit
    text = _num(v) + (f" {u}" if u and u != "-" else "")
    if row.unit == "K":
        text += f" ({_num(round(v - 273.15, 6))} °C)"
    elif row.unit == "Pa" and v >= 1e4:
        text += f" ({_num(v / 1e5)} bar)"
    elif row.unit == "J" and v >= 3.6e6:
        text += f" ({_num(v / 3.6e6)} kWh)"
    return text
