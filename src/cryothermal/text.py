"""Text helpers of the error messages: "did you mean" and allowed ranges."""

from __future__ import annotations

import difflib
from collections.abc import Iterable


def suggest(name: str, choices: Iterable[str]) -> str:
    """`` (did you mean 'x'?)`` with the closest of `choices` to `name`, or ``""``."""
    close = difflib.get_close_matches(name, list(choices), n=1)
    return f" (did you mean '{close[0]}'?)" if close else ""


def range_text(lo: float | None, hi: float | None, lo_open: bool = False, hi_open: bool = False,
               unit: str = "") -> str:
    """An interval as text, ``[lo, hi]`` with ``(``/``)`` at open ends; None is -inf/inf.

    Examples
    --------
    >>> range_text(1.0, None, True, True)
    '(1, inf)'
    >>> range_text(0.0, 48.0, unit="V")
    '[0, 48] V'
    """
    a = "(" if lo_open else "["
    b = ")" if hi_open else "]"
    lo_t = "-inf" if lo is None else f"{lo:g}"
    hi_t = "inf" if hi is None else f"{hi:g}"
    return f"{a}{lo_t}, {hi_t}{b}" + (f" {unit}" if unit else "")


def tidy_numbers(obj, digits: int = 12):
    """`obj` with every float rounded to `digits` significant digits (``42.300000000000004`` -> 42.3).

    Parameters
    ----------
    obj : object
        Floats, and dicts, lists and tuples of them (other values are returned as they are).
    digits : int
        Significant digits kept.

    Returns
    -------
    object
        The same structure, for JSON output.
    """
    import math
    if isinstance(obj, float):
        return float(f"{obj:.{digits}g}") if math.isfinite(obj) else obj
    if isinstance(obj, dict):
        return {k: tidy_numbers(v, digits) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [tidy_numbers(v, digits) for v in obj]
    return obj
