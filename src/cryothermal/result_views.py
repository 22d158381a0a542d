"""How a stationary point shows itself in a notebook: short text, an HTML table, a Series.

The values stay in SI inside the result; these views convert at the edge through
:data:`cryothermal.nomenclature.SYMBOLS` (display units, meanings, plant blocks).
"""

from __future__ import annotations

import html
import math

from .nomenclature import SYMBOLS

#: the few values the one-line representation shows, in this order
KEY_VALUES = ("P_engine", "P_useful", "CLF", "p_sc", "T_sc", "T_3", "m_ox")


def pretty_unit(unit: str) -> str:
    """A display unit as a reader writes it: ``degC`` -> ``°C``, ``N m`` -> ``N·m``, ``-`` -> ``–``."""
    return {"degC": "°C", "N m": "N·m", "-": "–", "kg m2": "kg·m²", "W/K": "W/K"}.get(unit, unit)


def _fmt(v: float) -> str:
    return f"{v:.4g}" if math.isfinite(v) else str(v)


def point_repr(values: dict) -> str:
    """One line: the operating point and a few key values in engineering units."""
    head = ", ".join(f"{k} = {_fmt(float(values[k]))} {pretty_unit(SYMBOLS[k].display)}"
                     for k in ("n", "C_r") if k in values)
    f = values.get("f")
    if f is not None:
        head += f", f = {_fmt(float(f))}"
    shown = [SYMBOLS[k] for k in KEY_VALUES if k in values]
    body = ", ".join(f"{s.name} = {_fmt(s.to_display(float(values[s.name])))} {pretty_unit(s.display)}"
                     for s in shown)
    return f"<StationaryResult {head}: {body}>"


def grouped(values: dict) -> dict[str, list]:
    """The reported symbols present in `values`, by plant block (internal ones left out)."""
    groups: dict[str, list] = {}
    for name, sym in SYMBOLS.items():
        if sym.group == "internal" or name not in values:
            continue
        groups.setdefault(sym.group, []).append(sym)
    return groups


def point_html(values: dict) -> str:
    """A compact HTML table of a point, one section per plant block, engineering units."""
    rows = []
    for g, syms in grouped(values).items():
        rows.append(f'<tr><th colspan="4" style="text-align:left">{html.escape(g)}</th></tr>')
        for s in syms:
            v = _fmt(s.to_display(float(values[s.name])))
            rows.append(f"<tr><td><code>{s.name}</code></td><td style='text-align:right'>{v}</td>"
                        f"<td>{html.escape(pretty_unit(s.display))}</td><td>{html.escape(s.meaning)}</td></tr>")
    caption = html.escape(point_repr(values).strip("<>"))
    return (f"<table><caption style='text-align:left'>{caption}</caption>"
            + "".join(rows) + "</table>")


def point_series(values: dict):
    """Every numeric value of a point as a pandas Series, SI units in ``attrs["units"]``."""
    import pandas as pd

    from .units import unit_of
    data = {k: float(v) for k, v in values.items() if isinstance(v, (int, float))}
    s = pd.Series(data, name="value", dtype=float)
    s.attrs["units"] = {k: unit_of(k) for k in data}
    return s
