"""Small helpers of the claims' evaluation: formatting, minima, the verdict of a claim's parts."""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np
import pandas as pd

from .tables import counts, ok

#: the four verdicts of a claim
HOLDS, NOT_REPRODUCED, PARTLY, NOT_EVALUABLE = "holds", "not reproduced", "partly", "not evaluable"
VERDICTS = (HOLDS, PARTLY, NOT_REPRODUCED, NOT_EVALUABLE)


def fmt(v: float, nd: int = 3) -> str:
    return "nan" if v is None or not np.isfinite(v) else f"{v:.{nd}g}"


def span(v: Iterable[float], nd: int = 3, scale: float = 1.0, offset: float = 0.0) -> str:
    """'lo to hi' of the finite values (one number if they are equal)."""
    a = np.asarray(list(v), float) * scale + offset
    a = a[np.isfinite(a)]
    if a.size == 0:
        return "nan"
    lo, hi = a.min(), a.max()
    return f"{lo:.{nd}g}" if np.isclose(lo, hi, rtol=1e-9, atol=0) else f"{lo:.{nd}g} to {hi:.{nd}g}"


def minimum(x, y) -> tuple[float, bool, float]:
    """Location of the minimum of y(x): (x_min, interior, y_min).

    The lowest sample, refined by the vertex of the parabola through it and
    its two neighbours when it is interior; at an end of the grid the end.
    """
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    m = np.isfinite(x) & np.isfinite(y)
    x, y = x[m], y[m]
    if x.size == 0:
        return math.nan, False, math.nan
    o = np.argsort(x)
    x, y = x[o], y[o]
    k = int(np.argmin(y))
    if 0 < k < x.size - 1:
        a, b, c = np.polyfit(x[k - 1:k + 2], y[k - 1:k + 2], 2)
        if a > 0:
            xv = -b / (2 * a)
            if x[k - 1] <= xv <= x[k + 1]:
                return float(xv), True, float(c - b * b / (4 * a))
        return float(x[k]), True, float(y[k])
    return float(x[k]), False, float(y[k])


def speed_curves(df: pd.DataFrame) -> list[tuple[float, pd.DataFrame]]:
    """The solved rows of a map, one curve per speed, sorted by torque."""
    good = ok(df)
    return [(float(n), g.sort_values("C_r")) for n, g in good.groupby("n", sort=True)]


def has(df: pd.DataFrame | None, *cols: str) -> bool:
    """Whether a table has solved rows and the columns named."""
    return df is not None and len(ok(df)) > 0 and all(c in df.columns for c in cols)


def shorten(text: str, limit: int = 160) -> str:
    """`text` cut at a word boundary to at most `limit` characters."""
    text = " ".join(str(text).split())
    if len(text) <= limit:
        return text
    cut = text[:limit - 3].rsplit(" ", 1)[0].rstrip(",;:( ")
    return cut + "..."


def failures(df: pd.DataFrame | None) -> str:
    """A short account of the failed points of a table ('' if none)."""
    if df is None or len(df) == 0:
        return ""
    c = counts(df)
    if c["failed"] + c["interrupted"] == 0:
        return ""
    bad = df[df["status"] != "ok"]
    reasons = bad["error"].value_counts()
    top = shorten(reasons.index[0]) if len(reasons) else ""
    txt = f"{c['failed']} failed and {c['interrupted']} not computed of {len(df)} points"
    return txt + (f" (most frequent reason: {top})" if top else "")


def verdict(parts: Sequence[tuple[str, bool | str | None]]) -> tuple[str, str]:
    """The verdict of a claim from its parts ``(label, True | False | "partly" | None)``.

    None is a part the tables cannot decide; ``"partly"`` a part reproduced in
    part (a range inside the paper's without spanning it, :func:`range_part`).
    All decided parts true: holds; all false: not reproduced; else partly.
    Returns (verdict, which parts hold / hold in part / fail / cannot be
    decided, as text).
    """
    good = [lab for lab, v in parts if v is True]
    half = [lab for lab, v in parts if isinstance(v, str) and v == PARTLY]
    bad = [lab for lab, v in parts if v is False]
    if not good and not bad and not half:
        v = NOT_EVALUABLE
    elif not bad and not half:
        v = HOLDS
    elif not good and not half:
        v = NOT_REPRODUCED
    else:
        v = PARTLY
    bits = [f"{mark}: " + "; ".join(labels) for mark, labels in part_groups(parts)]
    return v, ". ".join(bits)


def part_groups(parts: Sequence[tuple[str, bool | str | None]]) -> list[tuple[str, list[str]]]:
    """The parts of a claim grouped by outcome: ``[("holds", [labels]), ("partly", ...),
    ("not reproduced", ...), ("not evaluable", ...)]``, the empty groups left out."""
    groups = [("holds", [lab for lab, v in parts if v is True]),
              ("partly", [lab for lab, v in parts if isinstance(v, str) and v == PARTLY]),
              ("not reproduced", [lab for lab, v in parts if v is False]),
              ("not evaluable", [lab for lab, v in parts if v is None])]
    return [(mark, labels) for mark, labels in groups if labels]


# ----------------------------------------------------------------------------- the paper's rounding
def half_unit(written: float) -> float:
    """Half a unit of the last digit of a number as the paper writes it.

    The rule of every range claim, fixed from the paper's wording before any
    model value was compared: a number the paper writes with its last digit
    in the place 10^k (``13`` and ``32`` bar: units; ``3.2`` and ``3.7``:
    tenths) stands for every value that rounds to it, i.e. within half a unit
    of that place (0.5 bar; 0.05).  The number is taken as ``f"{v:g}"``
    prints it, the shortest form of what the paper wrote; an integer's last
    digit is its units (the paper's ranges are not written with trailing
    zeros).
    """
    text = f"{float(written):g}"
    if "e" in text:
        raise ValueError(f"half_unit: {written!r} is not a number as written in the paper")
    decimals = len(text.split(".")[1]) if "." in text else 0
    return 0.5 * 10.0 ** (-decimals)


def range_part(values, lo: float, hi: float, what: str, unit: str, nd: int = 3,
               scale: float = 1.0) -> tuple[str, bool | str | None]:
    """A range claim "between `lo` and `hi`" judged with the paper's rounding (:func:`half_unit`).

    With ``r_lo``, ``r_hi`` half a unit of the last digit of `lo` and `hi`:

    * **holds** (True): the model's range spans the paper's within its
      rounding: its lowest value rounds to `lo` and its highest to `hi`
      (``|min - lo| <= r_lo`` and ``|max - hi| <= r_hi``);
    * **partly**: the model's range overlaps the paper's rounded range
      ``[lo - r_lo, hi + r_hi]`` without spanning it: inside it but short of
      one or both ends, or reaching beyond an end (the points outside are
      counted);
    * **not reproduced** (False): no model value lies in the rounded range.

    `values` are in the paper's unit after multiplying by `scale`.  The label
    prints the model's span against the paper's range and says which case it is.
    """
    a = np.asarray(list(values), float) * scale
    a = a[np.isfinite(a)]
    if a.size == 0:
        return f"{what}: no value", None
    r_lo, r_hi = half_unit(lo), half_unit(hi)
    a_lo, a_hi = float(a.min()), float(a.max())
    L, H = lo - r_lo, hi + r_hi
    paper = f"paper {lo:g}-{hi:g} {unit}, ends within +-{r_lo:g}/{r_hi:g}"
    span_txt = f"{a_lo:.{nd}g} to {a_hi:.{nd}g} {unit}"
    out = int(((a < L - 1e-12) | (a > H + 1e-12)).sum())
    if abs(a_lo - lo) <= r_lo + 1e-12 and abs(a_hi - hi) <= r_hi + 1e-12:
        return f"{what} spans the range: {span_txt} ({paper})", True
    if a_hi < L or a_lo > H:
        return f"{what} outside the range: {span_txt} ({paper})", False
    short = [f"the {e} end ({x:.{nd}g} against {p:g})" for e, x, p, ok in
             (("low", a_lo, lo, abs(a_lo - lo) <= r_lo + 1e-12),
              ("high", a_hi, hi, abs(a_hi - hi) <= r_hi + 1e-12)) if not ok]
    how = ("inside the range but not spanning it" if out == 0
           else f"beyond the range at {out} of {a.size} values")
    return f"{what} {how}: {span_txt}, missing {' and '.join(short)} ({paper})", PARTLY


__all__ = ["HOLDS", "NOT_EVALUABLE", "NOT_REPRODUCED", "PARTLY", "VERDICTS", "failures", "fmt", "half_unit",
           "has", "minimum", "range_part", "shorten", "span", "speed_curves", "verdict"]
