"""Writing a parameter set as TOML, and the comparisons :class:`~.paramset.Parameters` uses.

The comment beside each key of the set's file (its source or reasoning) is read
back and kept; a value changed from that file says so.
"""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import InputError
from .sections import _SECTION_TYPES

if TYPE_CHECKING:
    from .paramset import Parameters


def _unit_text(unit: str) -> str:
    return "K" if unit == "K diff" else unit


def _same(a, b) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return isinstance(a, str) == isinstance(b, str) and a == b


def _same_map(a, b) -> bool:
    for f in dataclasses.fields(a):
        if f.name == "source":
            continue
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
            if not (np.shape(x) == np.shape(y) and np.array_equal(x, y)):
                return False
        elif x != y:
            return False
    return True


_KEY_LINE = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)\s*=\s*(.*)$")


def _key_comments(source: str) -> dict[str, dict[str, str]]:
    """The comment written beside each key of a parameter file (with its continuation lines),
    by section; {} when there is no such file."""
    try:
        text = Path(source).read_text(encoding="utf-8") if source else ""
    except OSError:
        return {}
    out: dict[str, dict[str, str]] = {}
    sec, key = None, None
    for line in text.splitlines():
        st = line.strip()
        if st.startswith("[") and st.endswith("]"):
            sec, key = st.strip("[]").strip(), None
            continue
        if sec is None:
            continue
        m = _KEY_LINE.match(line)
        if m:
            key = m.group(1)
            rest = m.group(2)
            note = _comment_of(rest)
            out.setdefault(sec, {})[key] = note
        elif st.startswith("#") and key is not None and line[:1].isspace():
            more = st.lstrip("#").strip()
            cur = out[sec][key]
            out[sec][key] = f"{cur} {more}".strip() if cur else more
        elif st.startswith("#") or not st:
            key = None if st.startswith("#") else key
    return out


def _comment_of(rest: str) -> str:
    """The comment after a TOML value (outside its quotes)."""
    quote = None
    for i, ch in enumerate(rest):
        if quote:
            if ch == quote:
                quote = None
        elif ch in "\"'":
            quote = ch
        elif ch == "#":
            return rest[i + 1:].strip()
    return ""


def _toml_value(v) -> str:
    import json
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v)  # a TOML basic string (JSON escapes are TOML's)
    if isinstance(v, int):
        return str(v)
    v = float(v)
    if v != 0.0 and math.isfinite(v) and not 1e-3 <= abs(v) < 1e5:
        # 2.16e+09 rather than 2160000000.0: the shortest digits that read back to `v`
        text = np.format_float_scientific(v, unique=True, trim="-")
        mant, exp = text.split("e")
        return f"{mant}e{int(exp)}"
    return repr(v)  # the shortest text that reads back to the same float


def _changes_from_source(p: Parameters) -> dict[tuple[str, str], Any]:
    """``{(block, key): the value in p's file}`` of every value of `p` that differs from the
    file it was loaded from ({} when that file is gone or unreadable)."""
    if not p.source or not Path(p.source).is_file():
        return {}
    from .loading import load_parameters
    try:
        origin = load_parameters(p.source)
    except InputError:
        return {}
    return {(r.block, r.key): r.other for r in p.diff(origin).itertuples() if r.key != "(table)"}


def _changed_note(p: Parameters, block: str, key: str, old, note: str) -> str:
    """The note of a value changed from the file: its own reason when the set has one, and
    the value it replaced with that value's note."""
    why = p.notes.get((block, key), "")
    text = f"CHANGED from {_was(old)}" + (f": {why}" if why else "")
    return text + (f" (the note of {_was(old)}: {note})" if note else "")


def _was(v) -> str:
    return "unset" if v is None else _toml_value(v)


def _toml_text(p: Parameters, maps: dict[str, str]) -> str:
    """The text of a parameter file for `p` (see :meth:`Parameters.to_toml`)."""
    notes = _key_comments(p.source)
    changed = _changes_from_source(p)
    src_name = Path(p.source).name if p.source else "(no file)"
    lines = [f"# Parameter set {p.case.name!r}, written by cryothermal's Parameters.to_toml from "
             f"{src_name}.",
             "# SI units throughout.  Each value keeps the source or reasoning its file gave;"]
    if changed:
        lines.append(f"# changed from {src_name} (each marked CHANGED below):")
        lines += [f"#   [{b}] {k} = {_was(getattr(getattr(p, b), k))} (was {_was(w)})"
                  for (b, k), w in changed.items()]
    else:
        lines.append(f"# no value differs from {src_name}.")
    for sec in _SECTION_TYPES:
        obj = getattr(p, sec)
        lines += ["", f"[{sec}]"]
        for f in dataclasses.fields(obj):
            v = getattr(obj, f.name)
            if f.name == "map":
                v = maps[sec]
            if v is None:
                continue  # an optional key left out (its default applies)
            unit = _unit_text(f.metadata.get("unit", ""))
            note = notes.get(sec, {}).get(f.name, "")
            tag = re.match(r"^\[[^\]]*\]\s*", note)
            if tag:  # the unit the file wrote first ([m3/rev]) stays first
                tag_text, note = tag.group(0).strip(), note[tag.end():]
            else:
                tag_text = f"[{unit}]" if unit and unit != "-" else ""
            if (sec, f.name) in changed:
                note = _changed_note(p, sec, f.name, changed[(sec, f.name)], note)
            note = f"{tag_text} {note}".strip()
            entry = f"{f.name} = {_toml_value(v)}"
            lines += _wrapped(entry, note)
    return "\n".join(lines) + "\n"


def _wrapped(entry: str, note: str, width: int = 100) -> list[str]:
    """``key = value  # note`` with the note wrapped onto indented comment lines."""
    import textwrap
    if not note:
        return [entry]
    if len(entry) > 48:  # a long value (a name, a path): its note on the lines below it
        return [entry] + [f"{'':<26} #     {t}" for t in textwrap.wrap(note, width - 33)]
    pad = max(len(entry) + 2, 27)
    first_width = max(20, width - pad - 2)
    parts = textwrap.wrap(note, first_width) or [""]
    out = [f"{entry:<{pad - 1}} # {parts[0]}"]
    rest = textwrap.wrap(" ".join(parts[1:]), max(20, width - pad - 6))
    out += [f"{'':<{pad - 1}} #     {t}" for t in rest]
    return out
