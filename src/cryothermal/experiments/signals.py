"""Input signals of a scenario: piecewise-linear functions of time with jumps.

A :class:`Signal` is defined by knots ``(t_k, v_k^-, v_k^+)``: the value just
before and just after time ``t_k``; between two knots it is linear from
``v_k^+`` to ``v_{k+1}^-``, before the first knot constant at ``v_0^-``, after
the last constant at ``v_K^+``.  Steps, ramps and tables all map onto it:

* ``Signal.constant(v)``
* ``Signal.from_changes(v0, steps=[(t, v), ...], ramps=[(t0, t1, v1), ...])``:
  a step sets the value at ``t``; a ramp goes linearly from the value it finds
  at ``t0`` to ``v1`` at ``t1``.
* ``Signal.from_table([(t, v), ...], interpolation="linear" | "previous")``.

The knots are the breakpoints of the integration (no step straddles a jump
or a change of slope).
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class Signal:
    """A scalar function of time [s], piecewise linear with jumps.

    Attributes
    ----------
    knots : tuple of (float, float, float)
        ``(t, value before, value after)``, strictly increasing in ``t``.
    v0 : float
        Value before the first knot (and everywhere if there is none).
    """

    knots: tuple = ()
    v0: float = 0.0

    def __post_init__(self):
        ts = [k[0] for k in self.knots]
        if any(b <= a for a, b in zip(ts, ts[1:])):
            raise ValueError("signal knots must have strictly increasing times")
        object.__setattr__(self, "_ts", ts)

    # ---- constructors ----------------------------------------------------------------
    @classmethod
    def constant(cls, v: float) -> Signal:
        """A constant."""
        return cls((), float(v))

    @classmethod
    def from_changes(cls, v0: float, steps: Sequence = (), ramps: Sequence = ()) -> Signal:
        """Steps ``(t, v)`` and ramps ``(t_start, t_end, v_end)`` from the value `v0`.

        Raises
        ------
        ValueError
            Overlapping ramps, a step during a ramp, two changes at one time, a
            ramp that does not go forward in time.
        """
        events = [(float(t), 0, float(v), None) for t, v in steps]
        for t0, t1, v1 in ramps:
            if not float(t1) > float(t0):
                raise ValueError(f"ramp from t = {t0:g} s to t = {t1:g} s does not go forward in time")
            events.append((float(t0), 1, float(v1), float(t1)))
        events.sort(key=lambda e: e[0])
        knots: list = []
        cur = float(v0)
        busy_until = -math.inf
        for t, kind, v, t1 in events:
            if t < busy_until:
                raise ValueError(f"change at t = {t:g} s falls inside a ramp that ends at "
                                 f"t = {busy_until:g} s")
            if knots and knots[-1][0] == t:
                raise ValueError(f"two changes at t = {t:g} s")
            if kind == 0:
                knots.append((t, cur, v))
                cur = v
            else:
                knots.append((t, cur, cur))
                knots.append((t1, v, v))
                cur = v
                busy_until = t1
        return cls(tuple(knots), float(v0))

    @classmethod
    def from_table(cls, rows: Sequence, interpolation: str = "linear") -> Signal:
        """A table ``[(t, v), ...]``, linear between rows or held (``"previous"``)."""
        rows = [(float(t), float(v)) for t, v in rows]
        if not rows:
            raise ValueError("a table needs at least one row")
        if any(b[0] <= a[0] for a, b in zip(rows, rows[1:])):
            raise ValueError("table times must increase strictly")
        if interpolation == "linear":
            return cls(tuple((t, v, v) for t, v in rows), rows[0][1])
        if interpolation == "previous":
            knots = [(rows[0][0], rows[0][1], rows[0][1])]
            knots += [(t, rows[k][1], v) for k, (t, v) in enumerate(rows[1:])]
            return cls(tuple(knots), rows[0][1])
        raise ValueError(f"interpolation '{interpolation}': allowed 'linear', 'previous'")

    # ---- evaluation --------------------------------------------------------------------
    def _segment(self, t: float, left: bool) -> int:
        """Index k of the last knot at or before t (before it if `left`); -1 if none."""
        ts = self._ts
        return (bisect.bisect_left(ts, t) if left else bisect.bisect_right(ts, t)) - 1

    def value(self, t: float, left: bool = False) -> float:
        """Value at time `t` [s]; at a jump, the value before it if `left`."""
        if not self.knots:
            return self.v0
        k = self._segment(t, left)
        if k < 0:
            return self.knots[0][1]
        tk, _, vk = self.knots[k]
        if k == len(self.knots) - 1:
            return vk
        t1, v1, _ = self.knots[k + 1]
        return vk + (v1 - vk) * (t - tk) / (t1 - tk)

    def slope(self, t: float, left: bool = False) -> float:
        """Time derivative at `t` [1/s of the value's unit] (one-sided at knots)."""
        if not self.knots:
            return 0.0
        k = self._segment(t, left)
        if k < 0 or k == len(self.knots) - 1:
            return 0.0
        tk, _, vk = self.knots[k]
        t1, v1, _ = self.knots[k + 1]
        return (v1 - vk) / (t1 - tk)

    def breakpoints(self) -> list[float]:
        """Times [s] where the signal jumps or changes slope."""
        return list(self._ts)

    def values(self) -> list[float]:
        """Every value the signal takes at its knots (its extreme values are among them)."""
        if not self.knots:
            return [self.v0]
        return [self.v0] + [v for k in self.knots for v in k[1:]]

    def __call__(self, t: float) -> float:
        return self.value(t)


__all__ = ["Signal"]
