"""Reading one value of a parameter file: unit parsing and range checks.

A value is a plain number (SI) or a string ``"<number> <unit>"`` read by pint;
:func:`_build_section` checks every key, type and range of one section and
names file, key, value and allowed range in its error.
"""

from __future__ import annotations

import dataclasses
import math
import re

from ..errors import InputError
from ..text import range_text, suggest

#: examples of the units a value may be written in, as a string "<number> <unit>", per SI
#: unit of the field: any unit of the same dimension that pint knows is accepted (``"15.2 psi"``,
#: ``"59 degF"``, ``"23 percent"``); these are the ones an error message suggests.  A plain
#: number is SI.  Temperature differences ("K diff") take K (or delta_degC) only, so that a
#: difference is never shifted by 273.15 K.
UNITS: dict[str, tuple[str, ...]] = {
    "Pa": ("Pa", "kPa", "MPa", "bar", "mbar"),
    "K": ("K", "degC", "°C"),
    "K diff": ("K", "delta_degC"),
    "m": ("m", "cm", "mm"),
    "m2": ("m2", "cm2", "mm2"),
    "m3": ("m3", "L", "dm3", "cm3"),
    "W": ("W", "kW"),
    "J": ("J", "kJ", "MJ", "kWh"),
    "J/kg": ("J/kg", "kJ/kg", "MJ/kg"),
    "J/K": ("J/K", "kJ/K"),
    "kg": ("kg", "g"),
    "rpm": ("rpm",),
    "-": ("percent",),
}

_REGISTRY = None


def _units():
    """pint's unit registry, built on first use (importing pint costs about 0.4 s)."""
    global _REGISTRY
    if _REGISTRY is None:
        import pint
        _REGISTRY = pint.UnitRegistry()
    return _REGISTRY


def _pint_text(unit: str) -> str:
    """Our unit notation (``"W/(m2 K)"``, ``"kg m2"``) as pint reads it (``"W/(m**2 * K)"``)."""
    t = re.sub(r"(?<=[A-Za-z])(\d+)", r"**\1", unit.strip())
    return re.sub(r"(?<=[\w)])\s+(?=[\w(])", " * ", t)


def _parse_quantity(text: str, unit: str, where: str) -> float:
    """SI value of a string ``"<number> <unit>"`` for a field whose SI unit is `unit`.

    The unit is read by pint: any unit of the field's dimension is converted
    (offset temperatures included); one of another dimension, or one pint does
    not know, is refused naming the units allowed.
    """
    parts = text.strip().split(None, 1)
    try:
        number = float(parts[0])
    except (ValueError, IndexError):
        raise InputError(f"{where} must be a number or '<number> <unit>', got {text!r}") from None
    if len(parts) == 1:
        return number
    u = parts[1].strip()
    si = "-" if unit in ("", "-") else unit
    examples = UNITS.get(si, (si,))
    if si == "K diff":
        ok = u in examples
        allowed = f"{', '.join(examples)} (a temperature difference)"
    else:
        allowed = f"{', '.join(examples)} or another unit of the same kind"
        ok = True
    try:
        ureg = _units()
        q = ureg.Quantity(number, _pint_text(u))
        target = "dimensionless" if si == "-" else _pint_text("K" if si == "K diff" else si)
        value = float(q.to(target).magnitude)
    except Exception:  # noqa: BLE001 (pint's undefined-unit, dimensionality and parse errors alike)
        ok = False
    if not ok:
        raise InputError(f"{where} = {text!r} has unit '{u}', which is not allowed here; "
                         f"allowed units: {allowed}")
    return value


def _quantity_value(q, unit: str, where: str) -> float:
    """SI value of a pint Quantity for a field whose SI unit is `unit` (a temperature
    difference refuses an absolute temperature scale, so that 5 degC is never 278.15 K)."""
    from ..units import as_si
    if unit == "K diff" and str(q.units) in ("degree_Celsius", "degree_Fahrenheit"):
        raise InputError(f"{where} = {q:~P} is a temperature on a scale; this is a temperature "
                         f"difference: give it in K or delta_degC")
    return as_si(q, unit, where)


def _range_text(rng) -> str:
    lo, hi, kind = rng
    if kind == "eff":
        return "(0, 1]"
    return range_text(lo, hi, kind is True, kind is True)


def _finite_number(v: int | float, where: str, integer: bool) -> int | float:
    """`v` as a float (or an int when `integer`), refusing what no parameter can be.

    TOML integers are unbounded and floats may be ``inf``/``nan``; neither may
    reach ``int()`` or the range check unguarded.
    """
    try:
        x = float(v)
    except OverflowError:
        raise InputError(f"{where} is a {len(str(abs(v)))}-digit integer, too large for any "
                         f"value of this model") from None
    if integer:
        if not math.isfinite(x) or x != int(x):
            raise InputError(f"{where} must be an integer, got {v!r}")
        return int(x)
    return x


def _check_range(value: float, rng, where: str, unit: str) -> None:
    lo, hi, kind = rng
    ok = math.isfinite(value)
    if ok and kind == "eff":
        ok = 0.0 < value <= 1.0
    elif ok:
        ok = (value > lo) if kind is True else (value >= lo)
        if hi is not None:
            ok = ok and ((value < hi) if kind is True else (value <= hi))
    if not ok:
        shown = "K" if unit == "K diff" else unit
        u = f" {shown}" if shown and shown != "-" else ""
        raise InputError(f"{where} = {value:g}{u} is out of range; allowed {_range_text(rng)}{u}")


def _build_section(cls, sec: str, data: dict, src: str):
    fields = {f.name: f for f in dataclasses.fields(cls)}
    for key in data:
        if key not in fields:
            raise InputError(f"{src}: unknown key '{key}' in [{sec}]{suggest(key, fields)}")
    values = {}
    for name, fdef in fields.items():
        where = f"{src}: [{sec}] {name}"
        if (name not in data or data[name] is None) and fdef.default is not dataclasses.MISSING:
            values[name] = fdef.default  # an optional key
            continue
        if name not in data:
            raise InputError(f"{where} is missing")
        v = data[name]
        rng = fdef.metadata.get("range")
        if rng is None:
            if not isinstance(v, str):
                raise InputError(f"{where} must be a string, got {v!r}")
            choices = fdef.metadata.get("choices")
            if choices and v not in choices:
                raise InputError(f"{where} = {v!r} is not allowed; allowed {', '.join(choices)}")
            values[name] = v
            continue
        if isinstance(v, str):
            v = _parse_quantity(v, fdef.metadata.get("unit", ""), where)
        elif hasattr(v, "magnitude") and hasattr(v, "units"):  # a pint Quantity (replace)
            v = _quantity_value(v, fdef.metadata.get("unit", ""), where)
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise InputError(f"{where} must be a number, got {v!r}")
        v = _finite_number(v, where, integer=fdef.type in (int, "int"))
        _check_range(v, rng, where, fdef.metadata.get("unit", ""))
        values[name] = v
    return cls(**values)

