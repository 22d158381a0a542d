"""Units: the one home of the model's conversions and of every symbol's unit.

The model computes in SI with speeds in rpm; conversions to angular speed and
to the display units of people (bar, degC, g/s, kW) live here and in the
nomenclature table (:mod:`cryothermal.nomenclature`), which this module reads.
"""

from __future__ import annotations

import math

#: angular speed [rad/s] of one rpm
RPM = 2.0 * math.pi / 60.0


def rpm_to_rad_s(n: float) -> float:
    """Angular speed [rad/s] of a speed `n` [rpm]."""
    return n * 2.0 * math.pi / 60.0


def rad_s_to_rpm(omega: float) -> float:
    """Speed [rpm] of an angular speed `omega` [rad/s]."""
    return omega / RPM


def shaft_rate(J: float, dC: float) -> float:
    """Speed rate [rpm/s] of a shaft of inertia `J` [kg m2] under a net torque `dC` [N m]
    (``J domega/dt = dC``)."""
    return 60.0 / (2.0 * math.pi * J) * dC


def unit_of(name: str, extra: dict | None = None) -> str:
    """SI unit of a symbol or table column ('' if unknown).

    Parameters
    ----------
    name : str
        Symbol (:data:`cryothermal.nomenclature.SYMBOLS`) or column name.
    extra : dict, optional
        ``{column: (unit, meaning)}`` of columns that are not model symbols;
        they take precedence.
    """
    from .nomenclature import SYMBOLS
    if extra and name in extra:
        return extra[name][0]
    s = SYMBOLS.get(name)
    return s.unit if s else ""


def meaning_of(name: str, extra: dict | None = None) -> str:
    """Meaning of a symbol or column ('' if unknown); `extra` as in :func:`unit_of`."""
    from .nomenclature import SYMBOLS
    if extra and name in extra:
        return extra[name][1]
    s = SYMBOLS.get(name)
    return s.meaning if s else ""


def to_display(name: str, value: float) -> tuple[float, str]:
    """`value` (SI) of symbol `name` in its display unit: (value, unit)."""
    from .nomenclature import SYMBOLS
    s = SYMBOLS.get(name)
    if s is None:
        return value, ""
    return s.to_display(value), s.display
