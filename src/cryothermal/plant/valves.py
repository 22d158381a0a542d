"""Blocks 12-15 (part) - the valves OCV, VI and VLOX.

OCV and VI are gas valves modelled as a compressible orifice of effective area
``A = x A_max`` (linear trim, opening ``x`` in [0, 1]), isentropic flow of an
ideal gas of the stream's R and gamma (ISO 5167 form without discharge
coefficient, which is folded into ``A_max``):

* subcritical, ``r = p_d / p_u > r* = (2/(gamma+1))^(gamma/(gamma-1))``:
  ``m = A p_u sqrt(2 gamma / ((gamma-1) R T_u) (r^(2/gamma) - r^((gamma+1)/gamma)))``
* choked: ``m = A p_u sqrt(gamma / (R T_u)) (2/(gamma+1))^((gamma+1)/(2(gamma-1)))``.

The ideal-gas form is a simplification: at the vent inlet (1.3-3 MPa, 220-235 K)
the gas compressibility factor is 0.90-0.95, which the calibrated ``A_max``
absorbs; at steady state the openings are outputs, so results do not depend
on it.  VLOX is an on/off liquid valve; its effect is the evaporator duty
(:mod:`cryothermal.plant.evaporator`).

:func:`mass_flux` and :func:`flow` have compiled twins with the same operations
(:func:`cryothermal.plant.co2_vessel_kernel.mass_flux`, ``.flow``), which the
compiled vent loop uses; these stay the reference.
"""

from __future__ import annotations

import math


def mass_flux(p_u: float, p_d: float, T_u: float, R: float, gamma: float) -> float:
    """Mass flow per unit effective area [kg/(m2 s)] of an orifice; 0 if p_d >= p_u."""
    if p_d >= p_u:
        return 0.0
    r = p_d / p_u
    r_crit = (2.0 / (gamma + 1.0)) ** (gamma / (gamma - 1.0))
    if r <= r_crit:
        return p_u * math.sqrt(gamma / (R * T_u)) * (2.0 / (gamma + 1.0)) ** (
            (gamma + 1.0) / (2.0 * (gamma - 1.0)))
    return p_u * math.sqrt(2.0 * gamma / ((gamma - 1.0) * R * T_u)
                           * (r ** (2.0 / gamma) - r ** ((gamma + 1.0) / gamma)))


def flow(x: float, A_max: float, p_u: float, p_d: float, T_u: float, R: float,
         gamma: float) -> float:
    """Mass flow [kg/s] through a valve at opening `x` (clipped to [0, 1])."""
    return min(max(x, 0.0), 1.0) * A_max * mass_flux(p_u, p_d, T_u, R, gamma)


def opening(m: float, A_max: float, p_u: float, p_d: float, T_u: float, R: float,
            gamma: float) -> float:
    """Opening [-] that passes `m` [kg/s]; may exceed 1 (valve too small) - the caller checks."""
    g = A_max * mass_flux(p_u, p_d, T_u, R, gamma)
    return math.inf if g <= 0.0 else m / g
