"""Block 12-15 (part) - the LOX evaporator coil inside the CO2 vessel.

LOX flows from the LOX vessel through the on/off valve VLOX into the coil;
the vapour returns to the LOX vessel by natural circulation (thermosiphon).
With the valve open the coil is flooded with boiling O2 at T_so while CO2
condenses on its outside at T_sc; both coefficients are high and nearly
constant, so ``Q_ev = UA (T_sc - T_so)``.  With the valve closed the coil
drains and ``Q_ev = 0``.  At steady state the on/off valve is represented by
its time-average duty ``d`` in [0, 1].

Vapour produced in the LOX vessel system: ``m_ox_evap = (d Q_ev + Q_ox_s) / h_fg(p_so)``
(the coil returns saturated vapour; the hydrostatic subcooling of the coil's
inlet liquid is neglected, below 0.1 K for a 0.3 m head).
"""

from __future__ import annotations


def duty(UA: float, T_sc: float, T_so: float) -> float:
    """Heat drawn from the CO2 vessel [W] with VLOX open."""
    return UA * (T_sc - T_so)
