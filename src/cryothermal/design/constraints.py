"""Constraints of a design over its whole mission: each a named signed margin in SI.

A constraint is a function of a design's evaluation (:func:`.evaluate.evaluate`)
returning ``value - limit`` for a lower limit, ``limit - value`` for an upper
one: positive holds, negative is violated by that much.  Every constraint has
its limit and the reasoning behind the limit next to it (:class:`Limits`); the
optimiser divides each margin by its ``scale`` so that the violations of
different units add up on a common footing.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

#: CO2 triple point [K]: 216.59 K (Span and Wagner, J. Phys. Chem. Ref. Data 25, 1996)
T_TRIPLE_CO2 = 216.592


@dataclass(frozen=True)
class Limits:
    """The limits of the constraints (SI), each with its reasoning.

    Attributes
    ----------
    dT_frost : float
        Least margin of T_sc and of the OSH and coil walls above the CO2 triple point [K]:
        2 K (assumed) for what the quasi-static points leave out: the ramps between legs and
        the on/off LOX valve's ripple, which the mission runs average.  The verification of the
        report gives the time-domain T_sc_min per design (for a best design of the shipped
        mission at 6000 m it came out 0.14 K above the quasi-static one).
    reserve : float
        LOX and fuel loaded above what the mission uses [-]: 5 % (the reserve the shipped
        design mission keeps is ~10 %; 5 % covers the quasi-static estimate's error, which
        the verification measures, plus an unusable heel).
    I_max : float
        Compressor motor current limit [A]: the design case motor's rated 50 A ([motor] R_a note).
    gm_db, pm_deg : float
        Least gain and phase margins of the five loops [dB], [deg]: the usual 6 dB / 30 deg
        (:data:`cryothermal.analysis.loops.GM_TARGET_DB`, ``PM_TARGET_DEG``).
    """

    dT_frost: float = 2.0
    reserve: float = 0.05
    I_max: float = 50.0
    gm_db: float = 6.0
    pm_deg: float = 30.0


@dataclass(frozen=True)
class Constraint:
    """A named constraint: ``margin(ev, limits)`` [unit], positive holds.

    Attributes
    ----------
    name, unit, meaning : str
    margin : callable
    scale : float
        Typical size of a margin [unit], for the optimiser's sum of violations.
    """

    name: str
    unit: str
    meaning: str
    margin: Callable = field(repr=False)
    scale: float = 1.0


def _legs(ev: dict) -> list:
    return ev.get("legs") or []


def _min_leg(ev: dict, key: str) -> float:
    vals = [leg[key] for leg in _legs(ev)]
    return min(vals) if vals else math.nan


def _max_leg(ev: dict, key: str) -> float:
    vals = [leg[key] for leg in _legs(ev)]
    return max(vals) if vals else math.nan


def _frost(key: str):
    return lambda ev, lim: _min_leg(ev, key) - (T_TRIPLE_CO2 + lim.dT_frost)


def _loop(ev: dict, key: str) -> float:
    lp = ev.get("loops")
    return math.nan if not lp else lp[key]


#: every constraint, in the order of the reports
CONSTRAINTS: tuple[Constraint, ...] = (
    Constraint("operating_points", "-", "every leg has a stationary point on the operating line "
               "(else: the failing leg's reason)", lambda ev, lim: -float(ev.get("n_failed", 0)), 1.0),
    Constraint("T_sc_frost", "K", "lowest T_sc above the CO2 triple point plus dT_frost",
               _frost("T_sc"), 1.0),
    Constraint("T_wall_osh_frost", "K", "lowest OSH hot-side wall above the triple point plus dT_frost",
               _frost("T_wall_min_osh"), 1.0),
    Constraint("T_wall_coil_frost", "K", "evaporator coil wall above the triple point plus dT_frost",
               _frost("T_wall_coil"), 1.0),
    Constraint("p_sc_rating", "Pa", "CO2 vessel design pressure above 1.1 x the highest p_sc",
               lambda ev, lim: ev["p_sc_design"] - 1.10 * _max_leg(ev, "p_sc"), 1e5),
    Constraint("lox_reserve", "kg", "LOX loaded above (1 + reserve) x LOX used",
               lambda ev, lim: ev["M_lox0"] - (1.0 + lim.reserve) * ev["M_lox_used"], 10.0),
    Constraint("fuel_reserve", "kg", "fuel loaded above (1 + reserve) x fuel burnt",
               lambda ev, lim: ev["M_fuel0"] - (1.0 + lim.reserve) * ev["M_fuel_used"], 3.0),
    Constraint("co2_volume", "m3", "CO2 vessel volume above the vapour space plus the final liquid at "
               "the warmest leg's T_sc", lambda ev, lim: ev["V_co2"] - ev["V_co2_needed"], 0.01),
    Constraint("separator_drains", "kg/s", "the water separator drains liquid at every leg: the "
               "combustion water exceeds the vapour its saturated outlet gas carries at T_ws "
               "(else all of it stays vapour, for the de-hydrating filter)",
               lambda ev, lim: _min_leg(ev, "m_H2O_liquid"), 1e-4),
    Constraint("n_c_max", "rpm", "compressor speed below its limit",
               lambda ev, lim: ev["n_c_max"] - _max_leg(ev, "n_c"), 100.0),
    Constraint("V_c_max", "V", "motor voltage below the supply bus",
               lambda ev, lim: ev["V_max"] - _max_leg(ev, "V_c"), 1.0),
    Constraint("I_c_max", "A", "motor current below its rating I_max",
               lambda ev, lim: lim.I_max - _max_leg(ev, "I_c"), 1.0),
    Constraint("gain_margin", "dB", "least gain margin of the five loops above gm_db (every leg's point)",
               lambda ev, lim: _loop(ev, "gm_db") - lim.gm_db, 1.0),
    Constraint("phase_margin", "deg", "least phase margin of the five loops above pm_deg (every leg's point)",
               lambda ev, lim: _loop(ev, "pm_deg") - lim.pm_deg, 5.0),
)


def by_name() -> dict[str, Constraint]:
    """The constraints by name."""
    return {c.name: c for c in CONSTRAINTS}


def margins(ev: dict, lim: Limits) -> dict[str, float]:
    """Every constraint's margin [its unit] (nan where it could not be computed)."""
    out = {}
    for c in CONSTRAINTS:
        try:
            out[c.name] = float(c.margin(ev, lim))
        except (KeyError, TypeError, ValueError):
            out[c.name] = math.nan
    return out


def violations(m: dict[str, float]) -> dict[str, float]:
    """The violated constraints ``{name: margin < 0}``."""
    return {k: v for k, v in m.items() if v < 0.0}


def scaled_violation(m: dict[str, float]) -> float:
    """Sum of the violations, each divided by its constraint's scale [-] (0: feasible)."""
    sc = {c.name: c.scale for c in CONSTRAINTS}
    return float(sum(-v / sc[k] for k, v in m.items() if v < 0.0))


def describe(m: dict[str, float]) -> str:
    """The violated constraints in one line, worst (scaled) first, each with its amount."""
    cs = by_name()
    bad = sorted(violations(m).items(), key=lambda kv: kv[1] / cs[kv[0]].scale)
    if not bad:
        return "every constraint holds"
    return "; ".join(f"{k} violated by {_amount(-v, cs[k].unit)} ({cs[k].meaning})" for k, v in bad)


def _amount(v: float, unit: str) -> str:
    if unit == "Pa":
        return f"{v / 1e5:.3g} bar"
    return f"{v:.3g} {unit}".rstrip() if unit != "-" else f"{v:.3g}"
