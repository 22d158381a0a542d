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


def verdict(parts: Sequence[tuple[str, bool | None]]) -> tuple[str, str]:
    """The verdict of a claim from its parts ``(label, True | False | None)``.

    None is a part the tables cannot decide.  All decided parts true: holds;
    all false: not reproduced; else partly.  Returns (verdict, which parts
    hold / fail / cannot be decided, as text).
    """
    good = [lab for lab, v in parts if v is True]
    bad = [lab for lab, v in parts if v is False]
    und = [lab for lab, v in parts if v is None]
    if not good and not bad:
        v = NOT_EVALUABLE
    elif not bad:
        v = HOLDS
    elif not good:
        v = NOT_REPRODUCED
    else:
        v = PARTLY
    bits = []
    if good:
        bits.append("holds: " + "; ".join(good))
    if bad:
        bits.append("not reproduced: " + "; ".join(bad))
    if und:
        bits.append("not evaluable: " + "; ".join(und))
    return v, ". ".join(bits)


__all__ = ["HOLDS", "NOT_EVALUABLE", "NOT_REPRODUCED", "PARTLY", "VERDICTS", "failures", "fmt", "has",
           "minimum", "shorten", "span", "speed_curves", "verdict"]
