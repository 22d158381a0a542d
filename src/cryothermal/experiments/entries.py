"""Checks of one entry of a scenario file (:mod:`cryothermal.experiments.scenario`): a number
in its range, a choice, rows of times and values, an input signal.

Each names the entry (file, key) and the allowed values in its
:class:`~cryothermal.errors.InputError`.
"""

from __future__ import annotations

import math

from ..errors import InputError
from ..text import suggest
from .signals import Signal


def _num(v, where: str, lo=None, hi=None, lo_open=False, unit="") -> float:
    from ..units import as_si, is_quantity
    if is_quantity(v):  # a pint Quantity given through the API (duration=Quantity(2, "h"))
        v = as_si(v, unit or "-", where)
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise InputError(f"{where} must be a number, got {v!r}")
    try:
        v = float(v)
    except OverflowError:
        raise InputError(f"{where} is a {len(str(abs(v)))}-digit integer, too large for any "
                         f"value of a scenario") from None
    ok = math.isfinite(v)
    if ok and lo is not None:
        ok = v > lo if lo_open else v >= lo
    if ok and hi is not None:
        ok = v <= hi
    if not ok:
        u = f" {unit}" if unit else ""
        left = "(" if lo_open else "["
        a = "-inf" if lo is None else format(lo, "g")
        b = "inf" if hi is None else format(hi, "g")
        rng = f"{left}{a}, {b}]"
        raise InputError(f"{where} = {v:g}{u} is out of range; allowed {rng}{u}")
    return v


def _choice(v, where: str, allowed) -> str:
    if not isinstance(v, str) or v not in allowed:
        raise InputError(f"{where} = {v!r} is not allowed; choose one of {', '.join(allowed)}"
                         + (suggest(v, allowed) if isinstance(v, str) else ""))
    return v


def _rows(v, where: str, width: int) -> list:
    if not isinstance(v, list) or not all(isinstance(r, list) and len(r) == width for r in v):
        shape = "[[t, value], ...]" if width == 2 else "[[t_start, t_end, value], ...]"
        raise InputError(f"{where} must be a list of rows {shape}, got {v!r}")
    out = []
    for k, r in enumerate(v):
        row = [_num(x, f"{where}[{k}][{j}]") for j, x in enumerate(r)]
        for j in range(width - 1):
            _num(row[j], f"{where}[{k}] time", lo=0.0, unit="s")
        out.append(row)
    return out


def _signal(name: str, v, where: str) -> Signal:
    w = f"{where}: [inputs] {name}"
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return Signal.constant(_num(v, w))
    if not isinstance(v, dict):
        raise InputError(f"{w} must be a number or a table (initial/steps/ramps or table), got {v!r}")
    keys = ("initial", "steps", "ramps", "table", "interpolation")
    for k in v:
        if k not in keys:
            raise InputError(f"{w}: unknown key '{k}'{suggest(k, keys)}; allowed {', '.join(keys)}")
    try:
        if "table" in v:
            if any(k in v for k in ("initial", "steps", "ramps")):
                raise InputError(f"{w}: 'table' cannot be combined with initial/steps/ramps")
            interp = _choice(v.get("interpolation", "linear"), f"{w}.interpolation",
                             ("linear", "previous"))
            return Signal.from_table(_rows(v["table"], f"{w}.table", 2), interp)
        if "interpolation" in v:
            raise InputError(f"{w}: 'interpolation' goes with 'table'")
        if "initial" not in v:
            raise InputError(f"{w}: 'initial' (the value at t = 0) is missing")
        return Signal.from_changes(_num(v["initial"], f"{w}.initial"),
                                   _rows(v.get("steps", []), f"{w}.steps", 2),
                                   _rows(v.get("ramps", []), f"{w}.ramps", 3))
    except ValueError as exc:
        if isinstance(exc, InputError):
            raise
        raise InputError(f"{w}: {exc}") from None
