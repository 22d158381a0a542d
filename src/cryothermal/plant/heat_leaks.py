"""Heat leaks through the insulation of the cryogenic vessels.

``Q = UA_leak (T_amb - T)``: conduction through the insulation, whose
conductance ``UA_leak`` is constant over the small range of vessel
temperatures.  ``Q_ox_s`` (LOX vessel, at the controlled T_so) is therefore
constant; ``Q_cd_s`` (CO2 vessel) follows T_sc, as the paper states (R8).
"""

from __future__ import annotations


def heat_leak(UA: float, T_amb: float, T: float) -> float:
    """Heat flow [W] into a vessel at `T` [K] from surroundings at `T_amb` [K]."""
    return UA * (T_amb - T)
